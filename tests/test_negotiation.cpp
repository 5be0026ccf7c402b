/// Priority ranking and knot rescaling, and whole-swarm negotiation over the in-memory bus.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>

#include "swarm/agent/in_memory_bus.h"
#include "swarm/agent/vehicle.h"
#include "swarm/conflict/negotiation.h"
#include "swarm/core/random.h"
#include "swarm/spline/thesis_spline.h"
#include "swarm/spline/trajectory_fit.h"

namespace swarm {
namespace {

spline::BSpline fit(std::vector<Vec3> w) { return *spline::fitTimedSpline(w, {}); }

TEST(PairPriority, CloserToTheMeetingRegionPassesFirstAndIsSymmetric) {
  // Y merge: a joins the stem after 10 m, b after 4 m.
  const auto a = fit({{0, 10, 2}, {10, 0, 2}, {20, 0, 2}});
  const auto b = fit({{6, -4, 2}, {10, 0, 2}, {20, 0, 2}});
  const auto pa = conflict::samplePath(a), pb = conflict::samplePath(b);
  const auto ab = conflict::pairPriority(VehicleId(1), pa, VehicleId(2), pb, 1.0);
  const auto ba = conflict::pairPriority(VehicleId(2), pb, VehicleId(1), pa, 1.0);
  ASSERT_TRUE(ab.meets);
  EXPECT_FALSE(ab.a_first);
  EXPECT_TRUE(ba.a_first);
  EXPECT_LT(ab.b_arc_m, ab.a_arc_m);
  // Paths far apart never meet.
  const auto far = conflict::samplePath(fit({{0, 50, 2}, {20, 50, 2}}));
  EXPECT_FALSE(conflict::pairPriority(VehicleId(1), pa, VehicleId(3), far, 1.0).meets);
}

TEST(PairPriority, EqualDistanceFallsBackToLowerId) {
  const auto a = fit({{0, 5, 2}, {5, 0, 2}, {10, 0, 2}});
  const auto b = fit({{0, -5, 2}, {5, 0, 2}, {10, 0, 2}});
  const auto pa = conflict::samplePath(a), pb = conflict::samplePath(b);
  EXPECT_TRUE(conflict::pairPriority(VehicleId(1), pa, VehicleId(2), pb, 1.0).a_first);
  EXPECT_FALSE(conflict::pairPriority(VehicleId(2), pa, VehicleId(1), pb, 1.0).a_first);
}

TEST(Rank, IsIndependentOfInputOrderAndPutsTiersFirst) {
  const auto a = conflict::samplePath(fit({{0, 10, 2}, {10, 0, 2}, {20, 0, 2}}));
  const auto b = conflict::samplePath(fit({{6, -4, 2}, {10, 0, 2}, {20, 0, 2}}));
  const auto c = conflict::samplePath(fit({{2, 2, 2}, {10, 0.3, 2}, {20, 0.3, 2}}));
  using conflict::RankTier;
  std::vector<conflict::RankEntry> e = {{VehicleId(1), RankTier::kNegotiating, &a},
                                        {VehicleId(2), RankTier::kNegotiating, &b},
                                        {VehicleId(3), RankTier::kNegotiating, &c},
                                        {VehicleId(4), RankTier::kCommitted, &c}};
  const auto order = conflict::rankVehicles(e, 1.0);
  std::reverse(e.begin(), e.end());
  EXPECT_EQ(conflict::rankVehicles(e, 1.0), order);
  EXPECT_EQ(order.front(), VehicleId(4));  // flying: will not yield
  // Inside the negotiating tier the order obeys every pairwise rule (this example is acyclic).
  const std::map<VehicleId, const conflict::PathSamples*> paths = {
      {VehicleId(1), &a}, {VehicleId(2), &b}, {VehicleId(3), &c}};
  for (std::size_t i = 1; i < order.size(); ++i) {
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      const auto p =
          conflict::pairPriority(order[i], *paths.at(order[i]), order[j], *paths.at(order[j]), 1.0);
      if (p.meets) {
        EXPECT_TRUE(p.a_first) << order[i].value() << " before " << order[j].value();
      }
    }
  }
  e[1].tier = RankTier::kCannotYield;  // vehicle 3 lost: ranks first
  EXPECT_EQ(conflict::rankVehicles(e, 1.0).front(), VehicleId(3));
}

/// The cached ranking is the uncached one, round after round, also once a path changes: a
/// re-routed vehicle's new path has a new digest and its pairs are ranked afresh.
TEST(Rank, TheCacheGivesTheSameOrderAndFollowsAChangedPath) {
  SeededRng rng(8);
  std::vector<conflict::PathSamples> paths;
  for (int i = 0; i < 12; ++i) {
    auto rnd = [&] { return Vec3(rng.uniform(0, 12), rng.uniform(0, 12), 2.0); };
    paths.push_back(conflict::samplePath(fit({rnd(), rnd(), rnd()})));
  }
  std::vector<conflict::RankEntry> e;
  for (int i = 0; i < 12; ++i) {
    e.push_back({VehicleId(i + 1), conflict::RankTier::kNegotiating, &paths[i]});
  }
  conflict::PairPriorityCache cache;
  for (int round = 0; round < 3; ++round) {
    EXPECT_EQ(conflict::rankVehicles(e, 1.0, &cache), conflict::rankVehicles(e, 1.0)) << round;
  }
  EXPECT_LE(cache.size(), 12u * 11u / 2u);
  // Vehicle 1 re-routes: its start moves onto vehicle 2's path, so it now passes first of the
  // two (a start on the other's path goes first).
  const Vec3 on_path = paths[1].points[paths[1].points.size() / 2];
  const conflict::PathSamples rerouted =
      conflict::samplePath(fit({on_path, Vec3(on_path + Vec3(0, 0, 3)), Vec3(20, 20, 5)}));
  EXPECT_NE(rerouted.digest, paths[0].digest);
  e[0].path = &rerouted;
  const auto order = conflict::rankVehicles(e, 1.0, &cache);
  EXPECT_EQ(order, conflict::rankVehicles(e, 1.0));
  const conflict::PairPriority now = cache.get(VehicleId(1), rerouted, VehicleId(2), paths[1], 1.0);
  ASSERT_TRUE(now.meets);
  EXPECT_TRUE(now.a_first);
}

/// An obstruction seen from t0 on binds from t0 at the earliest. A peer's doubt-widened region on
/// its way in (3 m, binding until it surely arrived) went on binding for ever at its goal, where
/// at rest 1 m holds: a vehicle parked 2.6 m from that goal never resumed (swarm16 at 300 ms).
TEST(ClippedFrom, AWindowThatClosedBeforeTheClipNoLongerBinds) {
  const Vec3 goal(41, 16, 5.5);
  conflict::Obstruction widened =
      conflict::makeObstruction(VehicleId(13), spline::BSpline::constant(goal, 0.0, 1.0), 0.0, 3.0);
  widened.binds_until_sim_s = 50.0;
  // Parked 2.6 m from the goal, checked from t = 100 on.
  const spline::BSpline parked = spline::BSpline::constant(Vec3(42.3, 13.75, 5.5), 0.0, 1.0);
  const conflict::TimedCurve mine = conflict::makeTimedCurve(parked, 100.0);
  EXPECT_FALSE(conflict::firstConflict(mine, {conflict::clippedFrom(widened, 100.0)}));
  const conflict::Obstruction seen = conflict::clippedFrom(widened, 100.0);
  EXPECT_FALSE(conflict::checkAgainst(mine, seen).inConflict());
  // While its window is open the region binds, and a vehicle waiting before its start is held
  // at its first point there.
  const auto open = conflict::firstConflict(mine, {conflict::clippedFrom(widened, 40.0)});
  ASSERT_TRUE(open);
  EXPECT_GE(open->t_sim_s, 40.0);
  EXPECT_LE(open->t_sim_s, 50.0);
  // At rest (the bare 1 m) nothing binds at 2.6 m.
  conflict::Obstruction bare = widened;
  bare.required_m = 1.0;
  bare.binds_until_sim_s = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(conflict::firstConflict(mine, {conflict::clippedFrom(bare, 100.0)}));
}

TEST(Rescale, LowerPriorityStretchesUntilTheConflictIsGone) {
  const auto high = fit({{0, 5, 2}, {10, 5, 2}});
  const auto low = fit({{5, 0, 2}, {5, 10, 2}});
  const conflict::Obstruction o = conflict::makeObstruction(VehicleId(1), high, 0.0, 1.0);
  const auto r = conflict::rescaleToPassAfter(low, 0.0, {o});
  ASSERT_TRUE(r.resolved);
  EXPECT_TRUE(r.factor > 1.0 || r.delay_s > 0.0);
  const auto stretched = r.apply(low);
  EXPECT_FALSE(conflict::checkSeparation(conflict::makeTimedCurve(stretched, 0.0), o.timed(), 1.0)
                   .inConflict());
  // Same path: only the timing changed.
  EXPECT_EQ(stretched.controlPoints(), low.controlPoints());
}

TEST(Rescale, NoCrawlBeyondTheStretchLimitCountsAsAResolution) {
  // Hovering at the start cannot help (one vehicle comes by there at 35 s), and only a creep at an
  // eighth of the speed reaches the middle after the vehicle hovering there leaves at 40 s. Such a
  // creep would keep the vehicle in the shared space eight times as long, for others to wait on in
  // turn: beyond max_stretch it is no resolution, and the vehicle re-routes or relaunches.
  const auto low = fit({{5, 0, 2}, {5, 10, 2}});
  const conflict::Obstruction by_start = conflict::makeObstruction(
      VehicleId(1), fit({{0, 0, 2}, {10, 0, 2}}).scaledInTime(0.0, 6.2), 0.0, 1.0);
  const conflict::Obstruction in_middle =
      conflict::makeObstruction(VehicleId(2),
                                spline::BSpline::constant(Vec3(5, 5, 2), 0.0, 40.0)
                                    .joinedWith(fit({{5, 5, 2}, {15, 5, 2}}).shiftedInTime(40.0)),
                                0.0, 1.0);
  const conflict::RescaleResult r = conflict::rescaleToPassAfter(low, 0.0, {by_start, in_middle});
  EXPECT_FALSE(r.resolved);
  EXPECT_TRUE(r.blocker);
  conflict::RescaleOptions crawl;
  crawl.max_stretch = 100.0;
  const conflict::RescaleResult slow =
      conflict::rescaleToPassAfter(low, 0.0, {by_start, in_middle}, crawl);
  ASSERT_TRUE(slow.resolved);
  EXPECT_GT(slow.factor, conflict::RescaleOptions{}.max_stretch);
  EXPECT_DOUBLE_EQ(slow.delay_s, 0.0);
}

/// An L-shaped path and a path through the L's inner corner region: their whole boxes overlap,
/// their spans' hulls do not, so no timing of either meets the other (checked over random
/// shifts and stretches of both); a path that crosses the L does meet it.
TEST(Rescale, PathsWhoseSpanHullsAreApartNeverMeetWhateverTheTiming) {
  const auto l = fit({{0, 0, 2},
                      {5, 0, 2},
                      {10, 0, 2},
                      {15, 0, 2},
                      {20, 0, 2},
                      {20, 5, 2},
                      {20, 10, 2},
                      {20, 15, 2},
                      {20, 20, 2}});
  const auto inside = fit({{3, 17, 2}, {12, 8, 2}});
  const auto across = fit({{10, -5, 2}, {10, 5, 2}});
  ASSERT_FALSE(conflict::hullsApart(l, inside, 1.0));
  EXPECT_TRUE(conflict::neverMeet(l, inside, 1.0));
  EXPECT_FALSE(conflict::neverMeet(l, across, 1.0));
  SeededRng rng(3);
  for (int i = 0; i < 40; ++i) {
    const auto a = l.scaledInTime(0.0, rng.uniform(1.0, 3.0)).shiftedInTime(rng.uniform(-30, 30));
    const auto b = inside.withKnotsShiftedAfterStart(rng.uniform(0.0, 20.0));
    EXPECT_FALSE(conflict::checkSeparation(conflict::makeTimedCurve(a, 0.0),
                                           conflict::makeTimedCurve(b, rng.uniform(-20, 20)), 1.0)
                     .inConflict());
  }
  // Left out of the search: the rescaling against it is the identity, resolved at once.
  const auto r = conflict::rescaleToPassAfter(
      l, 0.0, {conflict::makeObstruction(VehicleId(2), inside, 0.0, 1.0)});
  EXPECT_TRUE(r.resolved);
  EXPECT_EQ(r.iterations, 0);
}

TEST(Rescale, ParkedOnThePathCannotBeFixedByWaiting) {
  const auto parked = fit({{5, 8, 2}, {5, 5, 2}});
  const auto low = fit({{0, 5, 2}, {10, 5, 2}});
  const conflict::Obstruction o = conflict::makeObstruction(VehicleId(1), parked, 0.0, 1.0);
  const auto r = conflict::rescaleToPassAfter(low, 0.0, {o});
  EXPECT_FALSE(r.resolved);
  ASSERT_TRUE(r.blocker);
  EXPECT_EQ(*r.blocker, VehicleId(1));
}

/// A 1 m separation check of `mine` launched at 0 against `o`.
bool inConflict(const spline::BSpline& mine, const conflict::Obstruction& o) {
  return conflict::checkSeparation(conflict::makeTimedCurve(mine, 0.0), o.timed(), o.required_m)
      .inConflict();
}

/// `base`'s knots after the leading p + 1 plus shift_s, built here rather than by the library.
spline::BSpline withShiftedKnots(const spline::BSpline& base, double shift_s) {
  std::vector<double> k = base.knots();
  for (std::size_t i = static_cast<std::size_t>(base.degree()) + 1; i < k.size(); ++i) {
    k[i] += shift_s;
  }
  return spline::BSpline(base.degree(), base.controlPoints(), std::move(k));
}

/// A vehicle that passes by this one's goal after it would have arrived: the conflict is at the
/// goal, where it parks, and arriving later passes it. One parked beside the goal for ever is
/// passed by no timing.
TEST(Rescale, PassingByTheGoalAfterTheArrivalIsPassedByArrivingLater) {
  const auto low = fit({{0, 5, 2}, {10, 5, 2}});
  const auto by = fit({{10.5, 0, 2}, {10.5, 10, 2}});
  const double passes_s = low.tEnd() + 5.0 - by.duration() / 2.0;
  const conflict::Obstruction o = conflict::makeObstruction(VehicleId(1), by, passes_s, 1.0);
  ASSERT_TRUE(
      conflict::checkSeparation(conflict::makeTimedCurve(low, 0.0), o.timed(), 1.0).inConflict());
  const auto r = conflict::rescaleToPassAfter(low, 0.0, {o});
  ASSERT_TRUE(r.resolved);
  const auto later = r.apply(low);
  EXPECT_FALSE(inConflict(later, o));
  EXPECT_GT(later.tEnd(), passes_s + by.duration() / 2.0) << "it arrives after the other passed";
  // Flies in after the arrival and parks beside the goal for ever: no timing passes it.
  const conflict::Obstruction parks = conflict::makeObstruction(
      VehicleId(2), fit({{10.5, 20, 2}, {10.5, 5.5, 2}}), low.tEnd() + 5.0, 1.0);
  const auto never = conflict::rescaleToPassAfter(low, 0.0, {parks});
  EXPECT_FALSE(never.resolved);
  ASSERT_TRUE(never.blocker);
  EXPECT_EQ(*never.blocker, VehicleId(2));
}

TEST(Rescale, ThesisModeShiftsTheKnotsByTheFewestHalfSecondsThatPass) {
  // Two six-waypoint thesis curves over [0, 10] that reach the crossing (5, 5) together.
  const auto high = spline::thesisSpline(
      {{0, 5, 2}, {2, 5.5, 2}, {4, 5, 2}, {6, 5, 2}, {8, 4.5, 2}, {10, 5, 2}}, 0.0, 10.0);
  const auto low = spline::thesisSpline(
      {{5, 0, 2}, {5.5, 2, 2}, {5, 4, 2}, {5, 6, 2}, {4.5, 8, 2}, {5, 10, 2}}, 0.0, 10.0);
  const conflict::Obstruction o = conflict::makeObstruction(VehicleId(1), high, 0.0, 1.0);
  ASSERT_TRUE(inConflict(low, o));
  int k_min = 1;
  while (inConflict(withShiftedKnots(low, 0.5 * k_min), o)) ++k_min;
  ASSERT_GE(k_min, 2) << "the example needs more than one step";
  conflict::RescaleOptions options;
  options.mode = config::RescalingMode::kThesis;
  std::vector<spline::BSpline> offered;
  options.admissible = [&](const spline::BSpline& c) {
    offered.push_back(c);
    return true;
  };
  const conflict::RescaleResult r = conflict::rescaleToPassAfter(low, 0.0, {o}, options);
  ASSERT_TRUE(r.resolved);
  EXPECT_DOUBLE_EQ(r.knot_shift_s, 0.5 * k_min);
  EXPECT_EQ(r.factor, 1.0);
  EXPECT_EQ(r.delay_s, 0.0);
  const spline::BSpline flown = r.apply(low);
  EXPECT_EQ(flown.controlPoints(), low.controlPoints());
  ASSERT_EQ(flown.knots().size(), low.knots().size());
  for (std::size_t i = 0; i < low.knots().size(); ++i) {
    EXPECT_DOUBLE_EQ(flown.knots()[i], low.knots()[i] + (i <= 3 ? 0.0 : 0.5 * k_min)) << i;
  }
  EXPECT_FALSE(inConflict(flown, o));
  // The limits and clearance check sees every candidate as it would be flown, shifted.
  ASSERT_EQ(offered.size(), static_cast<std::size_t>(k_min + 1));
  for (int k = 0; k <= k_min; ++k)
    EXPECT_EQ(offered[k].knots(), withShiftedKnots(low, 0.5 * k).knots());
  // A refused candidate is skipped: the next step is taken.
  options.admissible = [&](const spline::BSpline& c) {
    return c.knots() != withShiftedKnots(low, 0.5 * k_min).knots();
  };
  const conflict::RescaleResult skipped = conflict::rescaleToPassAfter(low, 0.0, {o}, options);
  ASSERT_TRUE(skipped.resolved);
  EXPECT_DOUBLE_EQ(skipped.knot_shift_s, 0.5 * (k_min + 1));
}

/// Straight rest-to-rest flights along x at y = 5 and along y at x = 5, crossing at (5, 5).
struct Crossing : ::testing::Test {
  const spline::BSpline east = fit({{0, 5, 2}, {10, 5, 2}});
  const spline::BSpline east_near = fit({{2, 5, 2}, {10, 5, 2}});  // 2 m closer to the crossing
  const spline::BSpline north = fit({{5, 0, 2}, {5, 10, 2}});
  const conflict::PathSamples p_east = conflict::samplePath(east);
  const conflict::PathSamples p_east_near = conflict::samplePath(east_near);
  const conflict::PathSamples p_north = conflict::samplePath(north);
  /// a before b, checked to be the mirror of b before a.
  std::optional<bool> first(VehicleId a, const conflict::PathSamples& pa, const spline::BSpline& ca,
                            double a_start_s, VehicleId b, const conflict::PathSamples& pb,
                            const spline::BSpline& cb, double b_start_s, double tie_s) const {
    const auto ta = conflict::makeTimedCurve(ca, a_start_s);
    const auto tb = conflict::makeTimedCurve(cb, b_start_s);
    const auto ab = conflict::passesFirstInFlight(a, pa, ta, b, pb, tb, 1.0, tie_s);
    const auto ba = conflict::passesFirstInFlight(b, pb, tb, a, pa, ta, 1.0, tie_s);
    EXPECT_EQ(ab.has_value(), ba.has_value());
    if (ab && ba) {
      EXPECT_NE(*ab, *ba) << "mirror";
    }
    return ab;
  }
};

TEST_F(Crossing, InFlightTheEarlierArrivalAtTheMeetingPassesFirst) {
  // North launched 3 s later: east reaches the crossing first, whatever the ids.
  EXPECT_EQ(first(VehicleId(2), p_east, east, 0.0, VehicleId(1), p_north, north, 3.0, 0.5), true);
  EXPECT_EQ(first(VehicleId(1), p_east, east, 3.0, VehicleId(2), p_north, north, 0.0, 0.5), false);
  // Time beats geometry: east_near is closer along its path but launched 4 s later.
  EXPECT_EQ(
      first(VehicleId(1), p_east_near, east_near, 4.0, VehicleId(2), p_north, north, 0.0, 0.5),
      false);
}

TEST_F(Crossing, InFlightATieIsDecidedByClosenessThenById) {
  // Within tie_s the thesis's rule decides: east_near is 2 m closer to the crossing.
  EXPECT_EQ(
      first(VehicleId(2), p_east_near, east_near, 0.0, VehicleId(1), p_north, north, 0.0, 100.0),
      true);
  // Mirror images arrive together at equal arc lengths: the lower id passes first.
  EXPECT_EQ(first(VehicleId(1), p_east, east, 0.0, VehicleId(2), p_north, north, 0.0, 0.5), true);
  EXPECT_EQ(first(VehicleId(2), p_east, east, 0.0, VehicleId(1), p_north, north, 0.0, 0.5), false);
}

TEST_F(Crossing, InFlightPathsThatNeverMeetHaveNoOrder) {
  const spline::BSpline far = fit({{0, 50, 2}, {10, 50, 2}});
  EXPECT_EQ(first(VehicleId(1), conflict::samplePath(far), far, 0.0, VehicleId(2), p_north, north,
                  0.0, 0.5),
            std::nullopt);
}

/// A swarm of Vehicle objects on one bus, stepped with a simulated wall clock.
struct Swarm {
  config::Scenario scenario;
  std::unique_ptr<plan::World> world;
  agent::InMemoryBus bus;
  std::vector<std::unique_ptr<agent::Vehicle>> vehicles;
  std::vector<std::string> errors;
  std::vector<std::string> warnings;

  explicit Swarm(config::Scenario s) : scenario(std::move(s)) {
    world = std::make_unique<plan::World>(scenario);
  }
  void add(const config::VehicleSpec& v, double boot) {
    vehicles.push_back(
        std::make_unique<agent::Vehicle>(scenario, v.id, *world, bus.connect(v.id), boot,
                                         [this](const std::string& level, const std::string& line) {
                                           if (level == "error") errors.push_back(line);
                                           if (level == "warn") warnings.push_back(line);
                                         }));
  }
  /// Steps every vehicle until all are finished or t_end; returns the time reached.
  double run(double t, double t_end, double dt) {
    for (; t < t_end; t += dt) {
      bool all = true;
      for (auto& v : vehicles) {
        v->step(t);
        all = all && v->finished();
      }
      if (all) break;
    }
    return t;
  }
};

config::Scenario corridor() {
  return config::loadScenario(std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/corridor5.yaml");
}

/// Minimum separation between the published final trajectories, over all pairs.
double minPairSeparation(const Swarm& s) {
  double best = 1e18;
  const double ts = s.scenario.runtime.time_scale;
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    for (std::size_t j = i + 1; j < s.vehicles.size(); ++j) {
      const auto& a = *s.vehicles[i]->published();
      const auto& b = *s.vehicles[j]->published();
      const spline::BSpline ca(3, a.control_points, a.knots), cb(3, b.control_points, b.knots);
      const auto r = conflict::checkSeparation(conflict::makeTimedCurve(ca, a.start_wall_s * ts),
                                               conflict::makeTimedCurve(cb, b.start_wall_s * ts),
                                               s.scenario.separation_m);
      best = std::min(best, r.min_separation_m);
    }
  }
  return best;
}

TEST(SwarmNegotiation, CorridorFiveAgreesRescalesAndArrives) {
  Swarm s(corridor());
  for (const auto& v : s.scenario.vehicles) s.add(v, 1000.0);
  s.run(1000.0, 1000.0 + s.scenario.runtime.timeout_wall_s, 0.05);
  int stretched = 0;
  for (const auto& v : s.vehicles) {
    EXPECT_EQ(v->phase(), msg::Phase::kArrived) << v->failureReason();
    stretched += v->summary().stretch_factor > 1.0 || v->summary().delay_s > 0.0;
    EXPECT_EQ(v->summary().mismatched_peers, 0u);
  }
  EXPECT_GE(stretched, 1) << "the corridor scenario must contain conflicts";
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3);
  EXPECT_TRUE(s.errors.empty()) << s.errors.front();
}

TEST(SwarmNegotiation, LateJoinerFitsInAfterTheOthers) {
  Swarm s(corridor());
  for (std::size_t i = 0; i + 1 < s.scenario.vehicles.size(); ++i)
    s.add(s.scenario.vehicles[i], 1000.0);
  double t = s.run(1000.0, 1010.0, 0.05);
  s.add(s.scenario.vehicles.back(), t);
  s.run(t, 1000.0 + s.scenario.runtime.timeout_wall_s, 0.05);
  for (const auto& v : s.vehicles)
    EXPECT_EQ(v->phase(), msg::Phase::kArrived) << v->failureReason();
  EXPECT_GT(s.vehicles.back()->summary().launch_time_s,
            s.vehicles.front()->summary().launch_time_s);
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3);
}

TEST(SwarmNegotiation, DifferentSeedIsDetectedAndStillFliesSafely) {
  config::Scenario other = corridor();
  other.roadmap.seed = 4242;
  plan::World other_world(other);
  Swarm s(corridor());
  for (std::size_t i = 0; i + 1 < s.scenario.vehicles.size(); ++i)
    s.add(s.scenario.vehicles[i], 1000.0);
  const VehicleId odd_id = s.scenario.vehicles.back().id;
  s.vehicles.push_back(
      std::make_unique<agent::Vehicle>(other, odd_id, other_world, s.bus.connect(odd_id), 1000.0,
                                       [](const std::string&, const std::string&) {}));
  s.run(1000.0, 1000.0 + s.scenario.runtime.timeout_wall_s, 0.05);
  for (std::size_t i = 0; i + 1 < s.vehicles.size(); ++i) {
    EXPECT_EQ(s.vehicles[i]->summary().mismatched_peers, 1u);
  }
  EXPECT_EQ(s.vehicles.back()->summary().mismatched_peers, 4u);
  ASSERT_FALSE(s.errors.empty());
  EXPECT_NE(s.errors.front().find("ROADMAP DIGEST MISMATCH"), std::string::npos);
  // Mutual distrust must not deadlock: everyone arrives, apart.
  for (const auto& v : s.vehicles) {
    EXPECT_EQ(v->phase(), msg::Phase::kArrived)
        << v->failureReason() << ", relaunches " << v->summary().relaunches;
  }
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3);
}

/// A vehicle that holds at launch (a conflict still open) negotiates again: the next thing its
/// peers hear before its new launch is a negotiating trajectory, not the hold (a hold left
/// standing made two vehicles each take the other for parked and launch into each other).
TEST(SwarmNegotiation, AfterAHoldTheVehicleNegotiatesAgain) {
  config::Scenario sc = corridor();
  sc.vehicles.resize(2);
  const config::VehicleSpec me = sc.vehicles[0], other = sc.vehicles[1];
  plan::World world(sc);
  agent::InMemoryBus bus;
  std::vector<msg::TrajectoryStatus> mine;
  bus.setFilter([&](const msg::Trajectory& t, VehicleId receiver) {
    if (t.vehicle == me.id && receiver == other.id) mine.push_back(t.status);
    return true;
  });
  agent::Transport& fake = bus.connect(other.id);
  agent::Vehicle v(sc, me.id, world, bus.connect(me.id), 1000.0,
                   [](const std::string&, const std::string&) {});
  // The other vehicle holds at this one's goal for ever: no timing and no route can pass it.
  msg::Trajectory hold;
  hold.vehicle = other.id;
  hold.revision = 1;
  hold.launch_wall_s = hold.start_wall_s = 1000.0;
  hold.roadmap_digest = world.digest();
  hold.control_points = std::vector<Vec3>(4, me.goal_m);
  hold.knots = {0, 0, 0, 0, 1, 1, 1, 1};
  hold.time_scale = sc.runtime.time_scale;
  hold.status = msg::TrajectoryStatus::kHolding;
  fake.publishTrajectory(hold);
  for (double t = 1000.0; t < 1020.0; t += 0.05) {
    msg::VehicleState s;
    s.vehicle = other.id;
    s.sent_wall_s = t;
    s.position_m = me.goal_m;
    s.phase = msg::Phase::kNegotiating;
    s.heard = {me.id};
    fake.publishState(s);
    v.step(t);
    fake.poll();
  }
  EXPECT_GE(v.summary().relaunches, 2);
  std::size_t holds = 0;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    if (mine[i] != msg::TrajectoryStatus::kHolding) continue;
    ++holds;
    if (i + 1 < mine.size()) {
      EXPECT_EQ(mine[i + 1], msg::TrajectoryStatus::kNegotiating) << "publication " << i + 1;
    }
  }
  EXPECT_GE(holds, 2u);
  EXPECT_EQ(v.phase(), msg::Phase::kNegotiating);
}

/// Where time scaling cannot help (a vehicle parks at its goal on the other's way), the one that
/// yields plans a new path around it on the shared roadmap, and everyone arrives, apart.
TEST(SwarmNegotiation, ParkedVehiclesAreFlownAroundByReRouting) {
  for (const char* name : {"headon_open2", "parked_bypass5"}) {
    Swarm s(config::loadScenario(std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/" + name +
                                 ".yaml"));
    for (const auto& v : s.scenario.vehicles) s.add(v, 1000.0);
    s.run(1000.0, 1000.0 + s.scenario.runtime.timeout_wall_s, 0.05);
    int reroutes = 0;
    for (const auto& v : s.vehicles) {
      EXPECT_EQ(v->phase(), msg::Phase::kArrived) << name << ": " << v->failureReason();
      EXPECT_EQ(v->summary().relaunches, 0) << name;
      reroutes += v->summary().reroutes;
    }
    EXPECT_GE(reroutes, 1) << name;
    EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3) << name;
    EXPECT_TRUE(s.errors.empty()) << name << ": " << s.errors.front();
  }
}

/// Steps the swarm like Swarm::run and returns the closest any vehicle's body came to p.
double closestApproachTo(Swarm& s, const Vec3& p, double t, double t_end, double dt) {
  double closest = 1e18;
  for (; t < t_end; t += dt) {
    bool all = true;
    for (auto& v : s.vehicles) {
      v->step(t);
      closest = std::min(closest, (v->bodyPosition(t) - p).norm());
      all = all && v->finished();
    }
    if (all) break;
  }
  return closest;
}

bool anyContains(const std::vector<std::string>& lines, const std::string& text) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& l) { return l.find(text) != std::string::npos; });
}

/// Validation comes before membership: a stranger's malformed samples (20 a second for 10 s) are
/// rejected and counted by every vehicle, logged once per kind, and change nothing; the swarm
/// arrives.
TEST(SwarmNegotiation, MalformedSamplesAreRejectedByEveryVehicleWhateverIdTheyClaim) {
  Swarm s(corridor());
  for (const auto& v : s.scenario.vehicles) s.add(v, 1000.0);
  agent::Transport& hostile = s.bus.connect(VehicleId(77));
  msg::Trajectory bad;
  bad.vehicle = VehicleId(77);
  bad.degree = 0;
  bad.control_points = {Vec3(1, 1, 1)};
  bad.knots = {0, 1};
  msg::VehicleState nan_state;
  nan_state.vehicle = VehicleId(77);
  nan_state.position_m = Vec3(std::nan(""), 0, 0);
  int sent = 0;
  double t = 1000.0;
  for (; t < 1000.0 + s.scenario.runtime.timeout_wall_s; t += 0.05) {
    if (sent < 200) {
      nan_state.sent_wall_s = t;
      hostile.publishTrajectory(bad);
      hostile.publishState(nan_state);
      ++sent;
    }
    bool all = true;
    for (auto& v : s.vehicles) {
      v->step(t);
      all = all && v->finished();
    }
    if (all) break;
  }
  ASSERT_EQ(sent, 200) << "the swarm landed before the malformed stream ended";
  for (const auto& v : s.vehicles) {
    EXPECT_EQ(v->phase(), msg::Phase::kArrived) << v->failureReason();
    EXPECT_EQ(v->summary().counters.rejected, 2u * sent);
    EXPECT_EQ(v->summary().membership.unknown_vehicle, 0u) << "malformed is not a stranger";
  }
  const auto logged = [&](const std::string& what) {
    return std::count_if(s.warnings.begin(), s.warnings.end(), [&](const std::string& l) {
      return l.find("dropped " + what + " from vehicle 77") != std::string::npos;
    });
  };
  EXPECT_EQ(logged("trajectory"), static_cast<long>(s.vehicles.size())) << "once per vehicle";
  EXPECT_EQ(logged("state"), static_cast<long>(s.vehicles.size())) << "once per vehicle";
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3);
  EXPECT_TRUE(s.errors.empty()) << s.errors.front();
}

/// From the moment a vehicle launches, its heartbeat announces it flying its committed curve,
/// even while the rest of that step (the in-flight checks) is still running.
TEST(SwarmNegotiation, TheHeartbeatFliesTheCommittedCurveFromTheLaunchOn) {
  Swarm s(corridor());
  agent::Transport& ear = s.bus.connect(VehicleId(99));
  double t = 1000.0;
  std::optional<msg::VehicleState> at_launch;
  agent::Vehicle* vehicle = nullptr;
  const config::VehicleSpec& spec = s.scenario.vehicles.front();
  agent::Vehicle v(s.scenario, spec.id, *s.world, s.bus.connect(spec.id), t,
                   [&](const std::string&, const std::string& line) {
                     if (line.rfind("launching:", 0) != 0 || vehicle == nullptr) return;
                     // The heartbeat thread's tick, due a state period later.
                     vehicle->heartbeat(t + 1.0, 0.0);
                     for (const msg::VehicleState& st : ear.poll().states) {
                       if (st.vehicle == spec.id) at_launch = st;
                     }
                   });
  vehicle = &v;
  for (; t < 1000.0 + s.scenario.runtime.timeout_wall_s && !at_launch; t += 0.05) v.step(t);
  ASSERT_TRUE(at_launch) << "vehicle " << spec.id.value() << " never launched";
  EXPECT_EQ(at_launch->phase, msg::Phase::kFlying);
  ASSERT_TRUE(v.published());
  EXPECT_EQ(at_launch->revision, v.published()->revision);
}

/// A scenario vehicle that never starts (or is never discovered) may be sitting at its start:
/// the others launch without it after the peer wait, but keep clear of that point.
TEST(SwarmNegotiation, NeverHeardVehicleIsAvoidedAtItsStart) {
  Swarm s(corridor());
  const config::VehicleSpec silent = s.scenario.vehicles.back();
  for (std::size_t i = 0; i + 1 < s.scenario.vehicles.size(); ++i)
    s.add(s.scenario.vehicles[i], 1000.0);
  const double closest = closestApproachTo(s, silent.start_m, 1000.0,
                                           1000.0 + s.scenario.runtime.timeout_wall_s, 0.05);
  for (const auto& v : s.vehicles)
    EXPECT_EQ(v->phase(), msg::Phase::kArrived) << v->failureReason();
  EXPECT_GE(closest, s.scenario.separation_m);
  EXPECT_TRUE(anyContains(s.warnings, "vehicle 5 never heard"));
}

/// Steps the swarm while `deaf(receiver, sender)` drops trajectories until `heal_s` after t0,
/// when the handshakes complete (every latest trajectory is delivered again, as on a DDS match);
/// runs until all are finished or just past the scenario's timeout.
void runWithDeafness(Swarm& s, double t0, std::function<bool(VehicleId, VehicleId)> deaf,
                     double heal_s = std::numeric_limits<double>::infinity()) {
  s.bus.setFilter(
      [&](const msg::Trajectory& t, VehicleId receiver) { return !deaf(receiver, t.vehicle); });
  for (const auto& v : s.scenario.vehicles) s.add(v, t0);
  bool healed = false;
  for (double now = t0; now < t0 + s.scenario.runtime.timeout_wall_s + 1.0; now += 0.05) {
    if (!healed && now - t0 >= heal_s) {
      healed = true;
      s.bus.setFilter({});
      s.bus.replayLatest();
    }
    bool all = true;
    for (auto& v : s.vehicles) {
      v->step(now);
      all = all && v->finished();
    }
    if (all) break;
  }
  s.bus.setFilter({});
}

void expectAllArrivedApart(const Swarm& s, const std::string& what) {
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    EXPECT_EQ(s.vehicles[i]->phase(), msg::Phase::kArrived)
        << what << ": vehicle " << s.scenario.vehicles[i].id.value() << " "
        << s.vehicles[i]->failureReason();
  }
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3) << what;
}

/// A late one-way handshake: for the first 12 s (longer than the launch window plus the peer
/// wait) `deaf` receives nothing from `unheard`, which hears `deaf`. Every ordered pair of
/// corridor5: the states' heard lists tell `unheard` that `deaf` cannot yield to it, and tell
/// `deaf` that `unheard` is alive, so nobody flies blind; all arrive apart.
TEST(SwarmNegotiation, LateOneWayHandshakeStaysApartForEveryPair) {
  const config::Scenario base = corridor();
  for (const config::VehicleSpec& deaf : base.vehicles) {
    for (const config::VehicleSpec& unheard : base.vehicles) {
      if (deaf.id == unheard.id) continue;
      Swarm s(base);
      runWithDeafness(
          s, 1000.0,
          [&](VehicleId receiver, VehicleId sender) {
            return receiver == deaf.id && sender == unheard.id;
          },
          12.0);
      expectAllArrivedApart(s, "vehicle " + std::to_string(deaf.id.value()) + " deaf to vehicle " +
                                   std::to_string(unheard.id.value()));
    }
  }
}

/// A late mutual handshake (seen with DDS Security: in one secured run vehicles 2 and 4 came
/// within 0.809 m): a pair hears nothing of each other for the first 12 s while everyone else
/// hears everyone. Neither may launch blind into the other; every pair of corridor5.
TEST(SwarmNegotiation, LateMutualHandshakeStaysApartForEveryPair) {
  const config::Scenario base = corridor();
  for (std::size_t i = 0; i < base.vehicles.size(); ++i) {
    for (std::size_t j = i + 1; j < base.vehicles.size(); ++j) {
      const VehicleId a = base.vehicles[i].id, b = base.vehicles[j].id;
      Swarm s(base);
      runWithDeafness(
          s, 1000.0,
          [&](VehicleId receiver, VehicleId sender) {
            return (receiver == a && sender == b) || (receiver == b && sender == a);
          },
          12.0);
      expectAllArrivedApart(s, "vehicles " + std::to_string(a.value()) + " and " +
                                   std::to_string(b.value()) + " deaf to each other");
    }
  }
}

/// A handshake that never completes (seen with Fast DDS 2.9 Security: one pair of a secured
/// corridor5 run never authenticated): vehicles 2 and 3 never hear each other. Each learns from
/// the others' heard lists that the other is alive, so neither flies blind: both hold at their
/// starts until they time out, saying why, while the other three fly around them and arrive.
TEST(SwarmNegotiation, NeverCompletedHandshakeHoldsThePairAndTheOthersArrive) {
  config::Scenario scenario = corridor();
  scenario.runtime.timeout_wall_s = 60.0;
  Swarm s(std::move(scenario));
  runWithDeafness(s, 1000.0, [](VehicleId receiver, VehicleId sender) {
    return (receiver == VehicleId(2) && sender == VehicleId(3)) ||
           (receiver == VehicleId(3) && sender == VehicleId(2));
  });
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    const VehicleId id = s.scenario.vehicles[i].id;
    const bool pair = id == VehicleId(2) || id == VehicleId(3);
    EXPECT_EQ(s.vehicles[i]->phase(), pair ? msg::Phase::kFailed : msg::Phase::kArrived)
        << "vehicle " << id.value() << " " << s.vehicles[i]->failureReason();
    if (pair) {
      EXPECT_NE(s.vehicles[i]->failureReason().find("timed out"), std::string::npos);
      EXPECT_LT(
          (s.vehicles[i]->bodyPosition(1000.0 + 60.0) - s.scenario.vehicles[i].start_m).norm(),
          1e-9)
          << "vehicle " << id.value() << " must not have moved";
    }
  }
  EXPECT_TRUE(anyContains(s.warnings, "vehicle 3 is heard by vehicle"));
  EXPECT_TRUE(anyContains(s.warnings, "vehicle 2 is heard by vehicle"));
  // The higher id of the pair rejoins after 5 s, the lower after 10 s, each wait then doubling
  // (the bus replays, but here the deafness lasts): 3 and 2 times within the 60 s.
  EXPECT_EQ(s.vehicles[2]->summary().rejoins, 3);
  EXPECT_EQ(s.vehicles[1]->summary().rejoins, 2);
  EXPECT_TRUE(anyContains(s.warnings, "still unheard after"));
  EXPECT_FALSE(anyContains(s.warnings, "lost liveliness")) << "holding, the pair keeps beating";
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3);
}

/// A vehicle that arrived and left (its process exits, and its DDS history with it) can never be
/// heard by one that joins later: the heard lists leave finished vehicles out, so the late
/// joiner does not hold for it.
TEST(SwarmNegotiation, LateJoinerDoesNotWaitForAVehicleThatArrivedAndLeft) {
  Swarm s(corridor());
  const double t0 = 1000.0;
  for (std::size_t i = 0; i + 1 < s.scenario.vehicles.size(); ++i)
    s.add(s.scenario.vehicles[i], t0);
  std::optional<std::size_t> gone;  // the first to finish leaves; the late joiner comes then
  bool others_flying = false;
  for (double now = t0; now < t0 + s.scenario.runtime.timeout_wall_s + 1.0; now += 0.05) {
    for (std::size_t i = 0; !gone && i < s.vehicles.size(); ++i) {
      if (!s.vehicles[i]->finished()) continue;
      gone = i;
      others_flying = std::any_of(s.vehicles.begin(), s.vehicles.end(),
                                  [](const auto& v) { return !v->finished(); });
      s.bus.leave(s.scenario.vehicles[i].id);
      s.add(s.scenario.vehicles.back(), now);
    }
    bool all = true;
    for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
      if (gone && i == *gone) continue;
      s.vehicles[i]->step(now);
      all = all && s.vehicles[i]->finished();
    }
    if (gone && all) break;
  }
  ASSERT_TRUE(gone);
  ASSERT_TRUE(others_flying) << "someone must still be flying when it left";
  EXPECT_EQ(s.vehicles.back()->phase(), msg::Phase::kArrived) << s.vehicles.back()->failureReason();
  const VehicleId left = s.scenario.vehicles[*gone].id;
  EXPECT_FALSE(anyContains(s.warnings, "vehicle " + std::to_string(left.value()) + " is heard"));
}

/// The silent vehicle's start lies in the only passage: nobody flies through it; the vehicle
/// that must pass there holds until it times out, and says why.
TEST(SwarmNegotiation, NeverHeardVehicleInThePassageBlocksIt) {
  config::Scenario scenario =
      config::loadScenario(std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/headon2.yaml");
  scenario.runtime.timeout_wall_s = 40.0;
  const config::VehicleSpec silent{VehicleId(3), Vec3(15.0, 6.0, 2.5), Vec3(27.0, 6.0, 2.5), {}};
  scenario.vehicles.push_back(silent);
  Swarm s(std::move(scenario));
  s.add(s.scenario.vehicles[0], 1000.0);
  const double closest = closestApproachTo(s, silent.start_m, 1000.0,
                                           1000.0 + s.scenario.runtime.timeout_wall_s + 5.0, 0.05);
  EXPECT_GE(closest, s.scenario.separation_m);
  EXPECT_EQ(s.vehicles[0]->phase(), msg::Phase::kFailed);
  EXPECT_NE(s.vehicles[0]->failureReason().find("timed out"), std::string::npos)
      << s.vehicles[0]->failureReason();
  EXPECT_TRUE(anyContains(s.warnings, "vehicle 3 never heard"));
  EXPECT_TRUE(anyContains(s.warnings, "vehicle 2 never heard"));
}

}  // namespace
}  // namespace swarm

namespace swarm {
namespace {

TEST(SwarmNegotiation, HeadOnInANarrowTunnelOneWaits) {
  Swarm s(config::loadScenario(std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/headon2.yaml"));
  // Started 0.1 s apart, as processes are: the launch agreement must still line them up.
  // Real UNIX times: the simulated clock (wall × time_scale) is then near 1e10 s.
  const double t0 = 1797131682.8;
  s.add(s.scenario.vehicles[0], t0);
  s.add(s.scenario.vehicles[1], t0 + 0.1);
  s.run(t0, t0 + s.scenario.runtime.timeout_wall_s, 0.05);
  int rescaled = 0;
  for (const auto& v : s.vehicles) {
    EXPECT_EQ(v->phase(), msg::Phase::kArrived) << v->failureReason();
    rescaled += v->summary().stretch_factor > 1.0 || v->summary().delay_s > 0.0;
  }
  EXPECT_EQ(rescaled, 1);
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3);
}

}  // namespace
}  // namespace swarm

namespace swarm {
namespace {

/// The thesis's first experiment: its construction, uniform [0, 10] knots and its knot shift end
/// with exactly Table 4-1's knot vectors, the vehicles apart and home.
TEST(SwarmNegotiation, ThesisTable41KnotVectorsAreReproduced) {
  Swarm s(config::loadScenario(std::string(SWARM_SOURCE_DIR) +
                               "/configs/scenarios/thesis_table41.yaml"));
  ASSERT_EQ(s.scenario.reference.knots.size(), 5u);
  for (const auto& v : s.scenario.vehicles) s.add(v, 1000.0);
  s.run(1000.0, 1000.0 + s.scenario.runtime.timeout_wall_s, 0.02);
  for (const auto& v : s.vehicles) {
    EXPECT_EQ(v->phase(), msg::Phase::kArrived) << v->failureReason();
    const msg::Trajectory& t = *v->published();
    EXPECT_EQ(t.control_points.size(), 16u);
    EXPECT_TRUE(s.scenario.reference.matches(t.vehicle, t.knots))
        << "vehicle " << t.vehicle.value() << ": first interior knot " << t.knots[4] << ", last "
        << t.knots.back();
    EXPECT_EQ(v->summary().stretch_factor, 1.0);
    EXPECT_EQ(v->summary().delay_s, 0.0);
  }
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3);
  EXPECT_TRUE(s.errors.empty()) << s.errors.front();
}

/// The real-process race that swapped vehicles 4 and 5 of Table 4-1 (report_reference_table):
/// vehicle 5 hears 4's trajectory only after both have rescaled, so for a while 4 sees 5 deaf
/// to it (cannot yield: ranked above) and shifts after it. Once 5 lists 4 the ranking is the
/// geometric one again and both must negotiate anew: the table's knots still come out.
TEST(SwarmNegotiation, ThesisTable41KnotsSurviveALateOneWayHearing) {
  Swarm s(config::loadScenario(std::string(SWARM_SOURCE_DIR) +
                               "/configs/scenarios/thesis_table41.yaml"));
  bool cut = true;
  s.bus.setFilter([&cut](const msg::Trajectory& t, VehicleId receiver) {
    return !(cut && t.vehicle == VehicleId(4) && receiver == VehicleId(5));
  });
  for (const auto& v : s.scenario.vehicles) s.add(v, 1000.0);
  double t = s.run(1000.0, 1000.4, 0.02);
  const msg::Trajectory& four = *s.vehicles[3]->published();
  ASSERT_EQ(four.vehicle, VehicleId(4));
  EXPECT_DOUBLE_EQ(four.knots.back(), 11.5) << "4 passes after 5 while 5 is deaf to it";
  cut = false;
  s.bus.replayLatest();
  s.run(t, 1000.0 + s.scenario.runtime.timeout_wall_s, 0.02);
  for (const auto& v : s.vehicles) {
    EXPECT_EQ(v->phase(), msg::Phase::kArrived) << v->failureReason();
    const msg::Trajectory& tr = *v->published();
    EXPECT_TRUE(s.scenario.reference.matches(tr.vehicle, tr.knots))
        << "vehicle " << tr.vehicle.value() << ": last knot " << tr.knots.back();
  }
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3);
}

/// The comparison cuts as the thesis prints: 10/13 is 0.769, not 0.770, and a knot off by a
/// step (0.5) or a count off by one never matches.
TEST(ReferenceKnots, CutToThePrintedDecimals) {
  config::ReferenceKnots ref;
  ref.decimals = 3;
  ref.knots = {{VehicleId(1), {0, 0.769, 1.538, 10}}};
  EXPECT_TRUE(ref.matches(VehicleId(1), {0, 10.0 / 13, 20.0 / 13, 10}));
  EXPECT_FALSE(ref.matches(VehicleId(1), {0, 10.0 / 13 + 0.5, 20.0 / 13, 10}));
  EXPECT_FALSE(ref.matches(VehicleId(1), {0, 10.0 / 13, 20.0 / 13}));
  EXPECT_FALSE(ref.matches(VehicleId(2), {0, 10.0 / 13, 20.0 / 13, 10}));
  EXPECT_FALSE(ref.matches(VehicleId(1), {0, 0.7705, 20.0 / 13, 10})) << "0.7705 prints 0.770";
}

TEST(SwarmNegotiation, ThirtyTwoVehiclesTerminateAndStayApart) {
  Swarm s(config::loadScenario(std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/swarm32.yaml"));
  for (const auto& v : s.scenario.vehicles) s.add(v, 1000.0);
  s.run(1000.0, 1000.0 + s.scenario.runtime.timeout_wall_s, 0.05);
  std::uint32_t revisions = 0;
  for (const auto& v : s.vehicles) {
    EXPECT_EQ(v->phase(), msg::Phase::kArrived) << v->failureReason();
    EXPECT_EQ(v->summary().relaunches, 0);
    revisions += v->summary().revisions;
  }
  // Termination: the rank argument bounds the rounds; each vehicle republishes a handful of times.
  EXPECT_LE(revisions, 32u * 12u);
  EXPECT_GE(minPairSeparation(s), s.scenario.separation_m - 1e-3);
}

/// With a latency, each sample reaches the other endpoints that long after it was published, in
/// publishing order, and a state's arrival is stamped when it arrives; a latency without a clock
/// or a negative one is refused.
TEST(InMemoryBus, ALatencyDelaysEverySampleInOrder) {
  double now = 100.0;
  agent::InMemoryBus bus;
  EXPECT_THROW(bus.setLatency(0.3), std::invalid_argument) << "no clock";
  bus.setClock([&now] { return now; });
  EXPECT_THROW(bus.setLatency(-0.1), std::invalid_argument);
  bus.setLatency(0.3);
  agent::Transport& a = bus.connect(VehicleId(1));
  agent::Transport& b = bus.connect(VehicleId(2));
  msg::Trajectory t;
  t.vehicle = VehicleId(1);
  for (std::uint32_t r = 1; r <= 2; ++r) {
    t.revision = r;
    a.publishTrajectory(t);
    now += 0.1;
  }
  msg::VehicleState st;
  st.vehicle = VehicleId(1);
  a.publishState(st);
  EXPECT_TRUE(b.poll().trajectories.empty()) << "0.1 s after the first";
  now = 100.3;
  agent::Inbox in = b.poll();
  ASSERT_EQ(in.trajectories.size(), 1u);
  EXPECT_EQ(in.trajectories[0].revision, 1u);
  now = 100.5;
  in = b.poll();
  ASSERT_EQ(in.trajectories.size(), 1u);
  EXPECT_EQ(in.trajectories[0].revision, 2u);
  ASSERT_EQ(in.states.size(), 1u) << "published at 100.2, due at 100.5";
  EXPECT_NEAR(in.stateReceivedWall_s(0, now), 100.5, 1e-9);
  EXPECT_TRUE(a.poll().trajectories.empty()) << "nothing comes back to its sender";
}

}  // namespace
}  // namespace swarm
