#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "loopback_job.hpp"
#include "opapack/core/error.hpp"
#include "opapack/learning/distributed.hpp"

namespace opapack::learning {
namespace {

TEST(Distributed, ThreeRanksGatherBroadcastAndSumOnLoopback) {
  constexpr std::size_t kWorld = 3;
  std::vector<std::vector<std::string>> gathered(kWorld);
  std::vector<std::string> broadcast(kWorld);
  std::vector<std::vector<float>> sums(kWorld);
  test::run_loopback_job(kWorld, 20, [&](std::size_t rank, Communicator& job) {
    EXPECT_EQ(job.rank(), rank);
    EXPECT_EQ(job.world(), kWorld);
    // Different sizes per rank, one of them empty, and bytes that are not text.
    std::string mine(rank * 5, static_cast<char>('a' + rank));
    if (rank == 2) mine += std::string("\0\xff", 2);
    gathered[rank] = job.all_gather(mine);
    broadcast[rank] = rank == 1 ? std::string(100000, 'b') : "replaced";
    job.broadcast(broadcast[rank], 1);
    sums[rank] = {0.5f * static_cast<float>(rank), 1.0f, -2.0f};
    job.all_reduce_sum(sums[rank].data(), sums[rank].size());
    job.barrier();
    job.check();
  });
  for (std::size_t r = 0; r < kWorld; ++r) {
    ASSERT_EQ(gathered[r].size(), kWorld);
    EXPECT_EQ(gathered[r][0], "");
    EXPECT_EQ(gathered[r][1], "bbbbb");
    EXPECT_EQ(gathered[r][2], std::string(10, 'c') + std::string("\0\xff", 2));
    EXPECT_EQ(broadcast[r], std::string(100000, 'b'));
    EXPECT_EQ(sums[r], (std::vector<float>{1.5f, 3.0f, -6.0f}));
  }
}

// Work handed out from a shared counter by every worker of every rank: each item once, none lost,
// for any world size and any number of workers.
TEST(Distributed, ASharedCounterHandsOutEveryItemExactlyOnce) {
  for (const std::size_t world : {std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
    constexpr std::uint64_t kItems = 500;
    std::mutex taken_mutex;
    std::vector<int> taken(kItems, 0);
    test::run_loopback_job(world, 20, [&](std::size_t rank, Communicator& job) {
      const auto counter = job.shared_counter();
      const auto other = job.shared_counter();  // a second counter starts at 0 of its own
      EXPECT_EQ(other->fetch_add(0), 0u);
      std::vector<std::thread> workers;
      for (std::size_t w = 0; w < rank + 1; ++w) {
        workers.emplace_back([&] {
          for (std::uint64_t k; (k = counter->fetch_add(1)) < kItems;) {
            std::lock_guard lock(taken_mutex);
            ++taken[k];
          }
        });
      }
      for (auto& t : workers) t.join();
      job.barrier();
    });
    for (std::uint64_t k = 0; k < kItems; ++k) EXPECT_EQ(taken[k], 1) << "item " << k << ", world " << world;
  }
}

TEST(Distributed, ARankThatNeverJoinsIsNamedWithinTheTimeout) {
  DistConfig config;
  config.world = 2;
  config.master_port = test::free_tcp_port();
  config.peer_timeout_s = 2;
  try {
    join_job(config);
    FAIL() << "rank 1 never started";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUnavailable);
    EXPECT_NE(std::string(e.what()).find("rank(s) 1 did not join within 2 s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace opapack::learning
