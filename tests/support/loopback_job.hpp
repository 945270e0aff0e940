#pragma once
// A distributed job's ranks as threads of one test, on loopback.

#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

#include "opapack/learning/distributed.hpp"
#include "test_support.hpp"

namespace opapack::test {

/// Calls body(rank, communicator) for every rank of a `world`-rank job on 127.0.0.1 (a free
/// port), one thread per rank, and rethrows the first failure once every rank has ended.
template <typename Body>
void run_loopback_job(std::size_t world, double peer_timeout_s, Body body) {
  DistConfig config;
  config.world = world;
  config.master_port = free_tcp_port();
  config.peer_timeout_s = peer_timeout_s;
  std::vector<std::exception_ptr> errors(world);
  std::vector<std::thread> ranks;
  for (std::size_t r = 0; r < world; ++r) {
    ranks.emplace_back([&, r] {
      try {
        DistConfig mine = config;
        mine.rank = r;
        const auto job = learning::join_job(mine);
        body(r, *job);
      } catch (...) {
        errors[r] = std::current_exception();
      }
    });
  }
  for (auto& t : ranks) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace opapack::test
