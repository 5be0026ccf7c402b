/// core::fmt and core::fmtWallClock: the numbers log lines carry.

#include <gtest/gtest.h>

#include <cstdlib>
#include <ctime>
#include <limits>

#include "swarm/core/format.h"

namespace swarm::core {
namespace {

TEST(Format, NumbersKeepSixSignificantDigits) {
  EXPECT_EQ(fmt(1.5), "1.5");
  EXPECT_EQ(fmt(44.99071), "44.9907");
}

TEST(Format, AWallClockTimeReadsAsTheTimeOfDayOfTheLogLines) {
  ::setenv("TZ", "UTC", 1);
  ::tzset();
  EXPECT_EQ(fmtWallClock(1798127293.601), "15:48:13.601");
  EXPECT_EQ(fmtWallClock(1798127293.9999), "15:48:13.999") << "never rounded into the next second";
  EXPECT_EQ(fmtWallClock(std::numeric_limits<double>::infinity()), "inf");
}

}  // namespace
}  // namespace swarm::core
