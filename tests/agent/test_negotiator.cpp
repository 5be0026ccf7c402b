/// Negotiator's re-route regions (issue 12 item 2, issue 15 item 1): what stands still on the base
/// path is kept out of, whoever it is — a vehicle, or a stranger parked on the path — while a
/// moving obstacle is left to timing and its predicted line is never taken for a path; and the
/// detour taken where waiting for a vehicle above would cost more than going around its path.

#include <gtest/gtest.h>

#include <vector>

#include "swarm/agent/membership.h"
#include "swarm/agent/negotiator.h"
#include "swarm/agent/obstacle_tracker.h"
#include "swarm/spline/trajectory_fit.h"

namespace swarm::agent {
namespace {

constexpr double kRequired = 2.0;

/// A straight 20 s flight from a to b (four collinear control points).
spline::BSpline line(const Vec3& a, const Vec3& b, double t0 = 0.0, double t1 = 20.0) {
  return spline::BSpline(3, {a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b},
                         {t0, t0, t0, t0, t1, t1, t1, t1});
}

struct Fixture : ::testing::Test {
  const Vec3 start{0, 0, 2};
  const Vec3 goal{20, 0, 2};
  Negotiator negotiator{NegotiatorOptions{}, VehicleId(1)};
  void SetUp() override { negotiator.setBase(line(start, goal), {start, goal}, {0.0, 20.0}); }
  const VehicleId stranger{kObstacleIdBit | kStrangerObstacleIdBit | 99u};
  /// An obstacle at p predicted at velocity v for 10 s, as ObstacleTracker predicts one.
  conflict::Obstruction obstacle(VehicleId id, const Vec3& p, const Vec3& v) const {
    return conflict::makeObstruction(id, spline::BSpline(1, {p, p + 10.0 * v}, {0, 0, 10, 10}), 0.0,
                                     kRequired);
  }
};

TEST_F(Fixture, AStrangerParkedOnThePathIsARegionToGoAround) {
  const std::vector<roadmap::KeepOut> k =
      negotiator.standingRegions({obstacle(stranger, Vec3(10, 0.3, 2), Vec3::Zero())}, goal);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_TRUE(k[0].centre_m.isApprox(Vec3(10, 0.3, 2)));
  EXPECT_DOUBLE_EQ(k[0].radius_m, kRequired * NegotiatorOptions{}.keep_out_margin);
}

TEST_F(Fixture, AMovingObstacleIsLeftToTiming) {
  EXPECT_TRUE(negotiator
                  .standingRegions(
                      {obstacle(stranger, Vec3(10, -5, 2), Vec3(0, 1, 0)),
                       obstacle(VehicleId(kObstacleIdBit | 4u), Vec3(12, 0, 2), Vec3(0.5, 0, 0))},
                      goal)
                  .empty());
}

TEST_F(Fixture, ParkedOnTheGoalIsNoRegion) {
  EXPECT_TRUE(negotiator.standingRegions({obstacle(stranger, Vec3(19.5, 0, 2), Vec3::Zero())}, goal)
                  .empty());
}

/// One parked off the base path is a region all the same (a route around one on the path must
/// not run into it), but only one on the base path makes a re-route worth trying.
TEST_F(Fixture, ParkedOffThePathIsARegionButNoReasonToReRoute) {
  const std::vector<roadmap::KeepOut> k =
      negotiator.standingRegions({obstacle(stranger, Vec3(10, 6, 2), Vec3::Zero()),
                                  obstacle(stranger, Vec3(10, 0.3, 2), Vec3::Zero())},
                                 goal);
  ASSERT_EQ(k.size(), 2u);
  const std::vector<roadmap::KeepOut> on = negotiator.onBasePath(k);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_TRUE(on[0].centre_m.isApprox(Vec3(10, 0.3, 2)));
}

/// A vehicle parked the separation below this one's start (its goal there) stays a region: the
/// route leaves it without going nearer (roadmap::entersKeepOut), where one left out let a route
/// dip past it at once, and timing can never pass a vehicle parked for ever
/// (forest_crossing12's vehicle 9 relaunched until its timeout).
TEST_F(Fixture, AVehicleParkedBesideTheStartIsARegionTheRouteLeaves) {
  const std::vector<roadmap::KeepOut> k = negotiator.standingRegions(
      {conflict::makeObstruction(VehicleId(2), line(Vec3(0, 10, 1), start - Vec3(0, 0, kRequired)),
                                 0.0, kRequired)},
      goal);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_TRUE(k[0].centre_m.isApprox(start - Vec3(0, 0, kRequired)));
  EXPECT_FALSE(roadmap::entersKeepOut(start, start + Vec3(1, 0, 0.5), k));
  EXPECT_TRUE(roadmap::entersKeepOut(start, start + Vec3(1, 0, -0.5), k));
}

TEST_F(Fixture, AnObstaclesPredictedLineIsNoPathToKeepOutOf) {
  // Head-on along the base path: a vehicle's path is kept out of, an obstacle's prediction not.
  const conflict::Obstruction head_on = obstacle(stranger, Vec3(18, 0, 2), Vec3(-1, 0, 0));
  EXPECT_TRUE(negotiator.pathRegions({head_on}, stranger, start, goal).empty());
  const conflict::Obstruction vehicle =
      conflict::makeObstruction(VehicleId(2), line(Vec3(20, 0, 2), Vec3(0, 0, 2)), 0.0, kRequired);
  EXPECT_FALSE(negotiator.pathRegions({vehicle}, VehicleId(2), start, goal).empty());
}

TEST_F(Fixture, OnlyAPathFlownTheOtherWayIsHeadOn) {
  const auto against = conflict::makeObstruction(
      VehicleId(2), line(Vec3(20, 0.5, 2), Vec3(0, 0.5, 2)), 0.0, kRequired);
  const auto along = conflict::makeObstruction(
      VehicleId(3), line(Vec3(0, 0.5, 2), Vec3(20, 0.5, 2)), 0.0, kRequired);
  const auto apart =
      conflict::makeObstruction(VehicleId(4), line(Vec3(20, 9, 2), Vec3(0, 9, 2)), 0.0, kRequired);
  EXPECT_TRUE(negotiator.meetsHeadOn({against, along, apart}, VehicleId(2)));
  EXPECT_FALSE(negotiator.meetsHeadOn({against, along, apart}, VehicleId(3)));
  EXPECT_FALSE(negotiator.meetsHeadOn({against, along, apart}, VehicleId(4)));
}

TEST_F(Fixture, AJitteredStandingPositionIsNotANewRegion) {
  const double r = kRequired * NegotiatorOptions{}.keep_out_margin;
  EXPECT_TRUE(negotiator.keepOutOf({{Vec3(10, 0, 2), r}}));
  EXPECT_FALSE(negotiator.keepOutOf({{Vec3(10.02, 0.01, 2), r}}));
  EXPECT_TRUE(negotiator.keepOutOf({{Vec3(11, 0, 2), r}}));
  EXPECT_TRUE(negotiator.keepOutOf({{Vec3(11, 0, 2), 2.0 * r}}));
  EXPECT_EQ(negotiator.keepOuts().size(), 3u);
}

/// Where others stand is kept out of only while they stand there (a peer lost for a moment and
/// heard again stands there no more); a region seen before is no reason to re-route again, and
/// one off the base path none at all.
TEST_F(Fixture, StandingRegionsAreKeptOutOfWhileTheyStandAndReRouteOnlyWhenNew) {
  const double r = kRequired * NegotiatorOptions{}.keep_out_margin;
  const roadmap::KeepOut on{Vec3(10, 0.5, 2), r};
  const roadmap::KeepOut off{Vec3(10, 6, 2), r};
  EXPECT_FALSE(negotiator.standIn({off})) << "off the base path";
  EXPECT_TRUE(negotiator.standIn({off, on}));
  EXPECT_EQ(negotiator.keepOuts().size(), 2u);
  EXPECT_TRUE(negotiator.mayRetryReroute());
  EXPECT_FALSE(negotiator.standIn({}));
  EXPECT_TRUE(negotiator.keepOuts().empty()) << "nobody stands there now";
  EXPECT_FALSE(negotiator.mayRetryReroute());
  EXPECT_FALSE(negotiator.standIn({on})) << "seen before";
  EXPECT_EQ(negotiator.keepOuts().size(), 1u);
  // A blocker's path stays kept out of, whoever stands where.
  EXPECT_TRUE(negotiator.keepOutOf({{Vec3(5, 0, 2), r}}));
  negotiator.standIn({});
  EXPECT_EQ(negotiator.keepOuts().size(), 1u);
}

/// A route kept out of regions is tried again, although none is new, while the base route still
/// enters one; a bounded number of times, so re-routes stay finite.
TEST_F(Fixture, AKnownRegionOnTheBasePathIsWorthRetryingABoundedNumberOfTimes) {
  EXPECT_FALSE(negotiator.mayRetryReroute()) << "no region kept out of";
  const double r = kRequired * NegotiatorOptions{}.keep_out_margin;
  negotiator.keepOutOf({{Vec3(10, 6, 2), r}});
  EXPECT_FALSE(negotiator.mayRetryReroute()) << "the base route keeps clear of it";
  negotiator.keepOutOf({{Vec3(10, 0.5, 2), r}});
  for (int i = 0; i < Negotiator::kMaxRetriedReroutes; ++i) {
    EXPECT_TRUE(negotiator.mayRetryReroute()) << i;
    negotiator.retriedRerouteAdopted();
  }
  EXPECT_FALSE(negotiator.mayRetryReroute()) << "the bound";
}
/// Vehicle 2, ranked above, crawls across the base path (0,0,2)–(20,0,2) at x = 10 (0.1 m/s,
/// within 2 m of the path from 10 s to 50 s); the base flies there at 10 s, so waiting costs
/// about 40 s.
conflict::Obstruction crawlerAcross() {
  return conflict::makeObstruction(VehicleId(2), line(Vec3(10, -3, 2), Vec3(10, 17, 2), 0.0, 200.0),
                                   0.0, kRequired);
}

void rescaleOnce(Negotiator& n, const conflict::Obstruction& o) {
  NegotiationRound round;
  round.inputs = {1.0};
  n.rescale({o}, 0.0, round);
}

TEST_F(Fixture, ALongWaitIsTradedForADetourThatArrivesEarlier) {
  const conflict::Obstruction crawler = crawlerAcross();
  rescaleOnce(negotiator, crawler);
  ASSERT_TRUE(negotiator.resolved());
  ASSERT_TRUE(negotiator.timing().blocker.has_value());
  EXPECT_EQ(*negotiator.timing().blocker, VehicleId(2));
  EXPECT_GT(negotiator.waitCost_s(), 30.0);
  EXPECT_TRUE(negotiator.waitsLongEnoughToDetour());
  const std::vector<roadmap::KeepOut> regions =
      negotiator.detourRegions({crawler}, VehicleId(2), start, goal);
  ASSERT_FALSE(regions.empty());
  EXPECT_TRUE(negotiator.detourRegions({crawler}, VehicleId(2), start, goal).empty());  // once
  spline::FitOptions fit;
  fit.v_max_mps = 1.0;
  fit.a_max_mps2 = 1.0;
  // Going round far to the south arrives later than waiting: refused, nothing changes.
  const std::vector<Vec3> far = {start, Vec3(5, -60, 2), Vec3(15, -60, 2), goal};
  const double wait_s = negotiator.waitCost_s();
  EXPECT_FALSE(negotiator.adoptIfEarlier(*spline::fitTimedSpline(far, fit), far, {}, {crawler}, 0.0,
                                         regions, negotiator.detourGain_s()));
  EXPECT_DOUBLE_EQ(negotiator.waitCost_s(), wait_s);
  EXPECT_TRUE(negotiator.keepOuts().empty());
  // Round the crawler's start, clear of it: adopted, arriving well before the wait would.
  const double waited_arrival_s = negotiator.rescaled().tEnd();
  const std::vector<Vec3> round_it = {start, Vec3(5, -7, 2), Vec3(15, -7, 2), goal};
  ASSERT_TRUE(negotiator.adoptIfEarlier(*spline::fitTimedSpline(round_it, fit), round_it, {},
                                        {crawler}, 0.0, regions, negotiator.detourGain_s()));
  EXPECT_TRUE(negotiator.resolved());
  EXPECT_LT(negotiator.rescaled().tEnd(), waited_arrival_s - negotiator.detourGain_s());
  EXPECT_EQ(negotiator.keepOuts().size(), regions.size());
  EXPECT_FALSE(
      conflict::firstConflict(conflict::makeTimedCurve(negotiator.rescaled(), 0.0), {crawler}));
}

TEST(NegotiatorDetour, TheThesisRescalingNeverDetours) {
  NegotiatorOptions o;
  o.rescaling = config::RescalingMode::kThesis;
  Negotiator thesis(o, VehicleId(1));
  const Vec3 a(0, 0, 2), b(20, 0, 2);
  thesis.setBase(line(a, b), {a, b}, {0.0, 20.0});
  rescaleOnce(thesis, crawlerAcross());
  ASSERT_TRUE(thesis.resolved());
  EXPECT_GT(thesis.waitCost_s(), 30.0);
  EXPECT_FALSE(thesis.waitsLongEnoughToDetour());
}

}  // namespace
}  // namespace swarm::agent
