#include <gtest/gtest.h>

#include <string>

#include "opapack/core/distributed.hpp"
#include "opapack/core/error.hpp"

namespace opapack {
namespace {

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
