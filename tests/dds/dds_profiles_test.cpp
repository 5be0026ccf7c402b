/// Every XML profile in configs/dds loads in Fast DDS 2.9 and agrees with the code's QoS.

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "swarm/process/child_process.h"

namespace swarm::dds {
namespace {

using namespace std::chrono_literals;

class DdsProfiles : public ::testing::TestWithParam<std::string> {};

TEST_P(DdsProfiles, LoadsAndAgreesWithCode) {
  const std::string file = std::string(SWARM_SOURCE_DIR) + "/configs/dds/" + GetParam();
  process::ChildProcess check({std::string(SWARM_BIN_DIR) + "/dds_xml_check", file});
  const auto code = check.waitExit(30s);
  std::string output;
  for (const auto& line : check.lines()) {
    output += line + "\n";
  }
  ASSERT_TRUE(code.has_value()) << "dds_xml_check did not finish";
  EXPECT_EQ(*code, 0) << output;
}

INSTANTIATE_TEST_SUITE_P(AllFiles, DdsProfiles,
                         ::testing::Values("default.xml", "udp.xml", "initial_peers.xml",
                                           "discovery_server.xml"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace swarm::dds
