#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <vector>

#include "opapack/core/distributed.hpp"
#include "opapack/core/error.hpp"

namespace opapack {
namespace {

RC_GTEST_PROP(Distributed, ShardsCoverEveryIndexExactlyOnceAndBalance, ()) {
  const auto count = *rc::gen::inRange<std::size_t>(0, 400);
  const auto world = *rc::gen::inRange<std::size_t>(1, 40);
  std::vector<int> taken(count, 0);
  std::size_t smallest = count, largest = 0;
  for (std::size_t rank = 0; rank < world; ++rank) {
    const auto mine = shard_indices(count, world, rank);
    RC_ASSERT(std::is_sorted(mine.begin(), mine.end()));
    smallest = std::min(smallest, mine.size());
    largest = std::max(largest, mine.size());
    for (const std::size_t i : mine) {
      RC_ASSERT(i < count);
      ++taken[i];
    }
  }
  RC_ASSERT(std::all_of(taken.begin(), taken.end(), [](int n) { return n == 1; }));
  RC_ASSERT(largest - smallest <= 1);
}

TEST(Distributed, ShardOfARankOutsideTheWorldIsAUsageError) {
  EXPECT_THROW(shard_indices(10, 0, 0), Error);
  EXPECT_THROW(shard_indices(10, 2, 2), Error);
}

TEST(Distributed, MasterIsHostColonPort) {
  DistConfig config;
  parse_master("10.0.0.7:29600", config);
  EXPECT_EQ(config.master_host, "10.0.0.7");
  EXPECT_EQ(config.master_port, 29600);
  parse_master("node-3.cluster:1", config);
  EXPECT_EQ(config.master_host, "node-3.cluster");
  EXPECT_EQ(config.master_port, 1);
  for (const char* bad : {"", "host", ":29500", "host:", "host:0", "host:65536", "host:12a", "host:1234567"}) {
    try {
      parse_master(bad, config);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      EXPECT_NE(std::string(e.what()).find("'" + std::string(bad) + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(Distributed, ConfigNamesTheValueOutOfRange) {
  const auto message = [](const DistConfig& c) {
    try {
      c.validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  DistConfig c;
  EXPECT_EQ(message(c), "");
  c.world = 2;
  c.rank = 2;
  EXPECT_NE(message(c).find("rank 2 must be in 0..1"), std::string::npos) << message(c);
  c.rank = 1;
  c.peer_timeout_s = 0.5;
  EXPECT_NE(message(c).find("timeout 0.5"), std::string::npos) << message(c);
  c.peer_timeout_s = 30;
  c.world = 0;
  EXPECT_NE(message(c).find("world 0"), std::string::npos) << message(c);
}

}  // namespace
}  // namespace opapack
