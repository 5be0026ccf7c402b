/// RejoinPolicy: the first side rejoins after the first delay, the other later, each further
/// attempt waits longer; heardOnlyByOthers finds a vehicle only others hear.

#include <gtest/gtest.h>

#include <stdexcept>

#include "swarm/agent/rejoin_policy.h"

namespace swarm::agent {
namespace {

/// Wall times at which rejoins fall due when `due` is polled every 10 ms from t = 0.
std::vector<double> dueTimes(RejoinPolicy& p, bool first, double until_s) {
  std::vector<double> out;
  for (int i = 0; i * 0.01 <= until_s; ++i) {
    if (p.due(i * 0.01, first)) out.push_back(i * 0.01);
  }
  return out;
}

TEST(RejoinPolicy, FirstSideWaitsFiveThenTenThenTwenty) {
  RejoinPolicy p;
  const std::vector<double> t = dueTimes(p, true, 40.0);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[0], 5.0, 0.011);
  EXPECT_NEAR(t[1], 15.0, 0.021);
  EXPECT_NEAR(t[2], 35.0, 0.031);
  EXPECT_NEAR(p.lastWait_s(), 20.0, 1e-9);
}

TEST(RejoinPolicy, SecondSideWaitsTwiceAsLong) {
  RejoinPolicy p;
  const std::vector<double> t = dueTimes(p, false, 12.0);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0], 10.0, 0.011);
}

TEST(RejoinPolicy, ResetStartsFromTheFirstDelay) {
  RejoinPolicy p;
  dueTimes(p, true, 16.0);
  p.reset();
  EXPECT_FALSE(p.due(100.0, true));
  EXPECT_FALSE(p.due(104.9, true));
  EXPECT_TRUE(p.due(105.0, true));
}

TEST(RejoinPolicy, OptionsAreValidated) {
  RejoinOptions o;
  o.backoff_factor = 0.5;
  EXPECT_THROW(RejoinPolicy{o}, std::invalid_argument);
  o = {};
  o.first_after_wall_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(HeardOnlyByOthers, NamesTheUnheardVehicleAndWhoHearsIt) {
  const std::vector<VehicleId> heard_by_2 = {VehicleId(1), VehicleId(3), VehicleId(9)};
  const std::vector<VehicleId> heard_by_3 = {VehicleId(1), VehicleId(2)};
  const std::set<VehicleId> roster = {VehicleId(1), VehicleId(2), VehicleId(3), VehicleId(4)};
  // Vehicle 1 knows 2 and 3; 9 is not in the scenario and is ignored.
  const auto none = heardOnlyByOthers({{VehicleId(2), &heard_by_2}, {VehicleId(3), &heard_by_3}},
                                      {VehicleId(2), VehicleId(3)}, roster, VehicleId(1));
  EXPECT_FALSE(none);
  // Vehicle 4 knows only 2: 3 is heard by 2 but not by 4.
  const auto missing =
      heardOnlyByOthers({{VehicleId(2), &heard_by_2}}, {VehicleId(2)}, roster, VehicleId(4));
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->second, VehicleId(2));
  EXPECT_EQ(missing->first, VehicleId(1));
  // The monitor (no id of its own) knows nobody: the first named vehicle is the one.
  const auto monitor =
      heardOnlyByOthers({{VehicleId(3), &heard_by_3}}, {VehicleId(3)}, roster, std::nullopt);
  ASSERT_TRUE(monitor);
  EXPECT_EQ(monitor->first, VehicleId(1));
}

}  // namespace
}  // namespace swarm::agent
