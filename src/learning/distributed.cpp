#include "opapack/learning/distributed.hpp"

#include <torch/torch.h>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <glog/logging.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>

#include "opapack/core/error.hpp"

namespace opapack::learning {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr auto kBeatInterval = 1s;
// The watchdog, not Gloo, decides when a peer is gone; Gloo's own limit only has to outlast the
// longest wait of one rank for another (an unbalanced shard of a long evaluation).
constexpr auto kCollectiveLimit = std::chrono::hours(24 * 7);

std::string beat_key(std::size_t rank) { return "opapack/beat/" + std::to_string(rank); }
std::string done_key(std::size_t rank) { return "opapack/done/" + std::to_string(rank); }

// The interface this rank's Gloo pairs listen on: GLOO_SOCKET_IFNAME when set (as in PyTorch),
// loopback for a job on one machine, else the address this machine's host name resolves to.
std::shared_ptr<::gloo::transport::Device> gloo_device(const std::string& master_host) {
  if (const char* interface = std::getenv("GLOO_SOCKET_IFNAME"); interface != nullptr && *interface != '\0') {
    return c10d::ProcessGroupGloo::createDeviceForInterface(interface);
  }
  if (master_host == "localhost" || master_host.rfind("127.", 0) == 0) return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
  return c10d::ProcessGroupGloo::createDefaultDevice();
}

// c10d logs every failed bind or connect through glog before it throws, and the exception says
// the same: while a job is joined or left, glog keeps only FATAL, so that a failure is the one
// line this rank makes of the exception. Counted, because the ranks of a test share a process.
class QuietC10dLogs {
 public:
  QuietC10dLogs() {
    const std::lock_guard lock(mutex_);
    if (depth_++ == 0) {
      saved_level_ = FLAGS_minloglevel;
      FLAGS_minloglevel = google::GLOG_FATAL;
    }
  }
  ~QuietC10dLogs() {
    const std::lock_guard lock(mutex_);
    if (--depth_ == 0) FLAGS_minloglevel = saved_level_;
  }
  QuietC10dLogs(const QuietC10dLogs&) = delete;
  QuietC10dLogs& operator=(const QuietC10dLogs&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int depth_ = 0;
  static inline int saved_level_ = 0;
};

class GlooCommunicator final : public Communicator {
 public:
  explicit GlooCommunicator(const DistConfig& config) : config_(config), timeout_(to_duration(config.peer_timeout_s)) {
    const QuietC10dLogs quiet;
    try {
      c10d::TCPStoreOptions options;
      options.port = config.master_port;
      options.isServer = config.rank == 0;
      options.waitWorkers = false;  // wait_for_every_rank() does it, naming the ranks that are missing
      options.timeout = std::chrono::duration_cast<std::chrono::milliseconds>(timeout_);
      try {
        store_ = c10::make_intrusive<c10d::TCPStore>(config.master_host, options);
      } catch (const std::exception& e) {
        if (config.rank != 0) throw;
        // Only rank 0 listens: its failure is the port, not the other ranks.
        throw_unavailable(master(), "rank 0 of " + std::to_string(config.world) + " could not listen on port " +
                                        std::to_string(config.master_port) + " (" + bind_failure(e.what()) +
                                        "); give --dist-master a free port");
      }
      c10d::TCPStoreOptions watch = options;
      watch.isServer = false;
      watch_store_ = c10::make_intrusive<c10d::TCPStore>(config.master_host, watch);
      wait_for_every_rank();
      auto group_options = c10d::ProcessGroupGloo::Options::create();
      group_options->timeout = std::chrono::duration_cast<std::chrono::milliseconds>(kCollectiveLimit);
      group_options->devices.push_back(gloo_device(config.master_host));
      group_ = c10::make_intrusive<c10d::ProcessGroupGloo>(store_, static_cast<int>(config.rank), static_cast<int>(config.world),
                                                           group_options);
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw_unavailable(master(), "rank " + std::to_string(config.rank) + " of " + std::to_string(config.world) +
                                    " could not join the job within " + std::to_string(static_cast<int>(config.peer_timeout_s)) +
                                    " s: " + first_line(e.what()));
    }
    watchdog_ = std::thread([this] { watch(); });
  }

  ~GlooCommunicator() override {
    const QuietC10dLogs quiet;
    if (!failed()) {
      try {
        leave();
      } catch (const std::exception&) {
        // A peer that vanished while the job ended changes nothing for this rank's results.
      }
    }
    stop_watchdog();
    if (failed()) {
      // A collective may still be blocked on the dead peer inside Gloo's threads, and the
      // group's destructor would wait for it: this process is ending, so let the OS reclaim it.
      (void)group_.release();
    }
  }

  std::size_t rank() const override { return config_.rank; }
  std::size_t world() const override { return config_.world; }

  std::vector<std::string> all_gather(const std::string& bytes) override {
    std::vector<at::Tensor> size_in{torch::full({1}, static_cast<std::int64_t>(bytes.size()), torch::kInt64)};
    std::vector<std::vector<at::Tensor>> size_out(1);
    for (std::size_t r = 0; r < config_.world; ++r) size_out[0].push_back(torch::empty({1}, torch::kInt64));
    complete(group_->allgather(size_out, size_in));
    std::int64_t longest = 0;
    for (const auto& s : size_out[0]) longest = std::max(longest, s.item<std::int64_t>());
    // Gloo gathers tensors of one size: each rank's bytes are padded to the longest.
    at::Tensor padded = torch::zeros({std::max<std::int64_t>(longest, 1)}, torch::kUInt8);
    std::memcpy(padded.data_ptr(), bytes.data(), bytes.size());
    std::vector<at::Tensor> in{padded};
    std::vector<std::vector<at::Tensor>> out(1);
    for (std::size_t r = 0; r < config_.world; ++r) out[0].push_back(torch::empty({padded.numel()}, torch::kUInt8));
    complete(group_->allgather(out, in));
    std::vector<std::string> gathered;
    for (std::size_t r = 0; r < config_.world; ++r) {
      const auto* data = static_cast<const char*>(out[0][r].data_ptr());
      gathered.emplace_back(data, static_cast<std::size_t>(size_out[0][r].item<std::int64_t>()));
    }
    return gathered;
  }

  void broadcast(std::string& bytes, std::size_t root) override {
    if (root >= config_.world) throw_usage("broadcast root " + std::to_string(root) + " is not a rank of " + std::to_string(config_.world));
    c10d::BroadcastOptions options;
    options.rootRank = static_cast<int>(root);
    std::vector<at::Tensor> size{torch::full({1}, static_cast<std::int64_t>(bytes.size()), torch::kInt64)};
    complete(group_->broadcast(size, options));
    const auto length = static_cast<std::size_t>(size[0].item<std::int64_t>());
    at::Tensor data = torch::zeros({static_cast<std::int64_t>(std::max<std::size_t>(length, 1))}, torch::kUInt8);
    if (config_.rank == root) std::memcpy(data.data_ptr(), bytes.data(), length);
    std::vector<at::Tensor> payload{data};
    complete(group_->broadcast(payload, options));
    bytes.assign(static_cast<const char*>(data.data_ptr()), length);
  }

  void all_reduce_sum(float* values, std::size_t count) override { sum_in_place(values, count, torch::kFloat32); }
  void all_reduce_sum(std::int64_t* values, std::size_t count) override { sum_in_place(values, count, torch::kInt64); }

  void barrier() override { complete(group_->barrier()); }

  std::unique_ptr<SharedCounter> shared_counter() override {
    return std::make_unique<StoreCounter>(*this, "opapack/counter/" + std::to_string(counters_++));
  }

  void check() const override {
    const long dead = dead_rank_.load();
    if (dead >= 0) throw_unavailable(master(), lost_message(static_cast<std::size_t>(dead)));
  }

 private:
  // A key of the store, added to under a lock: the workers of a rank share its connection.
  class StoreCounter final : public SharedCounter {
   public:
    StoreCounter(GlooCommunicator& job, std::string key) : job_(job), key_(std::move(key)) {}
    std::uint64_t fetch_add(std::uint64_t delta) override {
      job_.check();
      std::lock_guard lock(job_.store_mutex_);
      try {
        return static_cast<std::uint64_t>(job_.store_->add(key_, static_cast<std::int64_t>(delta))) - delta;
      } catch (const std::exception& e) {
        throw_unavailable(job_.master(), "rank " + std::to_string(job_.config_.rank) + " lost the job's store: " + first_line(e.what()));
      }
    }

   private:
    GlooCommunicator& job_;
    std::string key_;
  };

  static Clock::duration to_duration(double seconds) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }

  static std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

  // c10d's bind failure names the system's reason inside "(errno: 98 - Address already in use)".
  static std::string bind_failure(const std::string& text) {
    const std::size_t errno_at = text.find("(errno: ");
    const std::size_t reason = errno_at == std::string::npos ? std::string::npos : text.find(" - ", errno_at);
    const std::size_t end = reason == std::string::npos ? std::string::npos : text.find(')', reason);
    if (end == std::string::npos) return first_line(text);
    return text.substr(reason + 3, end - reason - 3);
  }

  std::string master() const { return config_.master_host + ":" + std::to_string(config_.master_port); }

  std::string lost_message(std::size_t dead) const {
    const std::string who = "rank " + std::to_string(dead) + " of " + std::to_string(config_.world);
    if (dead == 0) return who + " (the master) is gone; rank " + std::to_string(config_.rank) + " stops";
    return who + " sent no heartbeat for " + std::to_string(static_cast<int>(config_.peer_timeout_s)) +
           " s (killed, crashed or hung); rank " + std::to_string(config_.rank) + " stops";
  }

  bool failed() const { return dead_rank_.load() >= 0; }

  void sum_in_place(void* values, std::size_t count, torch::Dtype type) {
    if (count == 0) return;
    std::vector<at::Tensor> tensors{torch::from_blob(values, {static_cast<std::int64_t>(count)}, type)};
    c10d::AllreduceOptions options;
    options.reduceOp = c10d::ReduceOp::SUM;
    complete(group_->allreduce(tensors, options));
  }

  // Gloo's rendezvous would wait for a missing rank as long as its collectives may take (days):
  // the ranks meet in the store first, within the peer timeout.
  void wait_for_every_rank() {
    store_->set("opapack/joined/" + std::to_string(config_.rank), std::vector<std::uint8_t>{1});
    const auto until = Clock::now() + timeout_;
    for (;;) {
      std::string missing;
      for (std::size_t r = 0; r < config_.world; ++r) {
        if (!store_->check({"opapack/joined/" + std::to_string(r)})) missing += (missing.empty() ? "" : ", ") + std::to_string(r);
      }
      if (missing.empty()) return;
      if (Clock::now() > until) {
        throw_unavailable(master(), "rank " + std::to_string(config_.rank) + " of " + std::to_string(config_.world) +
                                        ": rank(s) " + missing + " did not join within " +
                                        std::to_string(static_cast<int>(config_.peer_timeout_s)) + " s");
      }
      std::this_thread::sleep_for(20ms);
    }
  }

  // Waits for a collective while watching for a dead peer. The pause between looks doubles from
  // 50 us to 2 ms: a gradient all-reduce ends within a few milliseconds (a fixed 2 ms pause
  // made it take 8.7 ms instead of about 2, bench_learning), and a long wait for a slow rank
  // costs next to nothing. When Gloo fails first (a peer's socket closed), the watchdog gets
  // the peer timeout to say which rank it was.
  void complete(const c10::intrusive_ptr<c10d::Work>& work) {
    for (auto pause = std::chrono::microseconds(50); !work->isCompleted(); pause = std::min<std::chrono::microseconds>(2 * pause, 2ms)) {
      check();
      std::this_thread::sleep_for(pause);
    }
    try {
      work->wait();
    } catch (const std::exception& e) {
      const auto until = Clock::now() + timeout_ + 2 * kBeatInterval;
      while (!failed() && Clock::now() < until) std::this_thread::sleep_for(50ms);
      check();
      throw_unavailable(master(), "a collective of rank " + std::to_string(config_.rank) + " failed: " + first_line(e.what()));
    }
  }

  // Beats once a second and watches the others' beats; a rank that has said it is done is not
  // watched any more.
  void watch() {
    std::vector<std::int64_t> seen(config_.world, -1);
    std::vector<Clock::time_point> moved(config_.world, Clock::now());
    std::unique_lock lock(watch_mutex_);
    while (!stopping_) {
      try {
        watch_store_->add(beat_key(config_.rank), 1);
        for (std::size_t r = 0; r < config_.world; ++r) {
          if (r == config_.rank || watch_store_->check({done_key(r)})) continue;
          const std::int64_t beats = watch_store_->add(beat_key(r), 0);
          if (beats != seen[r]) {
            seen[r] = beats;
            moved[r] = Clock::now();
          } else if (Clock::now() - moved[r] > timeout_) {
            dead_rank_ = static_cast<long>(r);
            return;
          }
        }
      } catch (const std::exception&) {
        if (!stopping_) dead_rank_ = 0;  // the store lives in rank 0: it is gone
        return;
      }
      watch_wake_.wait_for(lock, kBeatInterval, [this] { return stopping_; });
    }
  }

  void stop_watchdog() {
    {
      std::lock_guard lock(watch_mutex_);
      stopping_ = true;
    }
    watch_wake_.notify_all();
    if (watchdog_.joinable()) watchdog_.join();
  }

  // Every rank says it is done and waits for the others; then the others tell rank 0 that they
  // no longer need its store, and rank 0 waits for that before it takes the store down.
  void leave() {
    store_->set(done_key(config_.rank), std::vector<std::uint8_t>{1});
    store_->add("opapack/ended", 1);
    const auto until = Clock::now() + timeout_;
    while (store_->add("opapack/ended", 0) < static_cast<std::int64_t>(config_.world) && Clock::now() < until && !failed()) {
      std::this_thread::sleep_for(10ms);
    }
    stop_watchdog();
    if (config_.rank != 0) {
      store_->add("opapack/left", 1);
      return;
    }
    while (store_->add("opapack/left", 0) < static_cast<std::int64_t>(config_.world - 1) && Clock::now() < until) {
      std::this_thread::sleep_for(10ms);
    }
  }

  DistConfig config_;
  Clock::duration timeout_;
  c10::intrusive_ptr<c10d::TCPStore> store_, watch_store_;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group_;
  std::mutex store_mutex_;  ///< store_ after the join: shared counters, then leave()
  std::size_t counters_ = 0;
  std::atomic<long> dead_rank_{-1};
  std::mutex watch_mutex_;
  std::condition_variable watch_wake_;
  bool stopping_ = false;
  std::thread watchdog_;
};

}  // namespace

std::unique_ptr<Communicator> join_job(const DistConfig& config) {
  config.validate();
  return std::make_unique<GlooCommunicator>(config);
}

}  // namespace opapack::learning
