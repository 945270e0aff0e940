#pragma once
/// @file
/// A job of several processes ("ranks"), one or more per machine: how a rank finds the others,
/// how work is split between ranks, and the messages ranks exchange. The transport is PyTorch's
/// distributed runtime (c10d's TCPStore and Gloo), in the learning module
/// (learning/distributed.hpp: join_job); this header has no LibTorch in it, so every module can
/// take a Communicator.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace opapack {

/// Where a rank stands in its job. Rank 0 hosts the rendezvous store at master_host:master_port;
/// every rank is started with the same world, master and seed, and its own rank.
struct DistConfig {
  std::size_t world = 1;  ///< number of ranks; 1: a single process, no network
  std::size_t rank = 0;   ///< this process, in [0, world)
  std::string master_host = "127.0.0.1";
  std::uint16_t master_port = 29500;
  /// Seconds without a heartbeat after which a rank counts as dead and the job stops (also how
  /// long ranks wait for each other to join).
  double peer_timeout_s = 30;
  bool distributed() const { return world > 1; }
  /// @throws Error(kUsage) naming the value: world 0 or above 1024, rank outside [0, world),
  /// an empty host, port 0, a timeout outside [1, 3600] s.
  void validate() const;
};

/// Parses "HOST:PORT" (an IPv4 address or a host name, port 1..65535) into `config`.
/// @throws Error(kUsage) naming the text when it is not HOST:PORT.
void parse_master(const std::string& host_port, DistConfig& config);

/// A count shared by every rank of a job (Communicator::shared_counter), for handing out work:
/// each fetch_add() returns a value no other call of any rank got.
class SharedCounter {
 public:
  virtual ~SharedCounter() = default;
  /// Adds `delta` and returns the count before; thread-safe. @throws Error(kUnavailable) when
  /// the job's master is gone.
  virtual std::uint64_t fetch_add(std::uint64_t delta) = 0;
};

/// The messages of a job, between all of its ranks. Every rank calls the same collectives in the
/// same order. A rank that dies or stops answering ends the job: the collectives and check()
/// throw Error(kUnavailable) naming that rank, within DistConfig::peer_timeout_s.
class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual std::size_t rank() const = 0;
  virtual std::size_t world() const = 0;
  /// Every rank's `bytes`, in rank order, on every rank (sizes may differ between ranks).
  virtual std::vector<std::string> all_gather(const std::string& bytes) = 0;
  /// Root's `bytes` on every rank (replacing theirs).
  virtual void broadcast(std::string& bytes, std::size_t root) = 0;
  /// Element-wise sum of every rank's `values` (same length on every rank), in place on every
  /// rank. The summation order is fixed for a world size, so the result is reproducible.
  virtual void all_reduce_sum(float* values, std::size_t count) = 0;
  /// The same for counts, exactly.
  virtual void all_reduce_sum(std::int64_t* values, std::size_t count) = 0;
  /// Returns when every rank has called it.
  virtual void barrier() = 0;
  /// A new counter at 0, the same one on every rank: ranks create their counters in the same
  /// order, as they call collectives.
  virtual std::unique_ptr<SharedCounter> shared_counter() = 0;
  /// Cheap; callable from any thread between collectives. @throws Error(kUnavailable) naming
  /// the rank once one has been found dead.
  virtual void check() const = 0;
};

}  // namespace opapack
