/// leaveWithin: a tool whose DDS teardown returns keeps its exit code; one whose teardown hangs
/// (Fast DDS 2.9's deadlock, eProsima/Fast-DDS#6502) still ends, with the same code.

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>

#include "swarm/cli/runtime.h"

namespace swarm::cli {
namespace {

TEST(LeaveWithin, ATeardownThatReturnsKeepsTheExitCode) {
  bool left = false;
  EXPECT_EQ(leaveWithin("t", 5.0, kExitFailure, [&] { left = true; }), kExitFailure);
  EXPECT_TRUE(left);
}

TEST(LeaveWithin, AnErrorInTheTeardownPropagates) {
  EXPECT_THROW(leaveWithin("t", 5.0, kExitOk, [] { throw std::runtime_error("refused"); }),
               std::runtime_error);
}

TEST(LeaveWithinDeathTest, AHungTeardownEndsTheProcessWithItsExitCode) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const auto hang = [] {
    std::mutex m;
    std::condition_variable never;
    std::unique_lock<std::mutex> lock(m);
    never.wait(lock, [] { return false; });
  };
  EXPECT_EXIT(leaveWithin("swarm_agent", 0.3, kExitPlanFailed, hang),
              testing::ExitedWithCode(kExitPlanFailed),
              "swarm_agent: leaving the DDS domain did not finish within 0.3 s");
}

}  // namespace
}  // namespace swarm::cli
