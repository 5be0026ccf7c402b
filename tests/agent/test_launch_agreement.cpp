/// LaunchAgreement: the proposal, adoption of later proposals outside the guard, and each
/// decision at launch time in the order the vehicle relies on.

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <vector>

#include "swarm/agent/launch_agreement.h"

namespace swarm::agent {
namespace {

constexpr double kBoot = 1000.0;

LaunchSituation ready() {
  LaunchSituation s;
  s.resolved = true;
  s.above_settled = true;
  return s;
}

TEST(LaunchAgreement, ProposesOneWindowAfterReadiness) {
  LaunchAgreement a({}, VehicleId(1), kBoot);
  a.planReady(kBoot + 2.0);
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 5.0);
  EXPECT_FALSE(a.frozen(kBoot + 3.9));
  EXPECT_TRUE(a.frozen(kBoot + 4.0));
}

TEST(LaunchAgreement, AdoptsLaterProposalsOnlyOutsideTheGuard) {
  LaunchAgreement a({}, VehicleId(1), kBoot);
  a.planReady(kBoot);
  EXPECT_FALSE(a.consider(kBoot + 2.0, 0.0, kBoot + 0.5));  // earlier: no
  EXPECT_TRUE(a.consider(kBoot + 3.5, 0.0, kBoot + 0.5));
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 3.5);
  // Within the deadband of a corrected clock: not later.
  EXPECT_FALSE(a.consider(kBoot + 3.9, 0.5, kBoot + 0.6));
  // Absurdly far ahead: ignored.
  EXPECT_FALSE(a.consider(kBoot + 100.0, 0.0, kBoot + 0.6));
  // Inside the guard the launch no longer moves.
  EXPECT_FALSE(a.consider(kBoot + 4.0, 0.0, kBoot + 2.6));
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 3.5);
}

TEST(LaunchAgreement, LaunchesWhenResolvedAndSettled) {
  LaunchAgreement a({}, VehicleId(1), kBoot);
  a.planReady(kBoot);
  LaunchSituation waiting = ready();
  waiting.above_settled = false;
  EXPECT_EQ(a.decide(kBoot + 2.9, waiting), LaunchDecision::kNotYet);
  EXPECT_EQ(a.decide(kBoot + 3.0, ready()), LaunchDecision::kLaunch);
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 3.0);
}

/// Inside the guard (from 2.0 s before a launch at 3.0 s) a resolved trajectory below settled
/// vehicles is final: it is committed at once, the launch time unchanged, so the vehicles below
/// settle on it a guard earlier. Before the guard, or while anything is open, it waits.
TEST(LaunchAgreement, CommitsInsideTheGuardOnceNothingCanChange) {
  LaunchAgreement a({}, VehicleId(1), kBoot);
  a.planReady(kBoot);
  EXPECT_EQ(a.decide(kBoot + 1.9, ready()), LaunchDecision::kNotYet);
  for (const auto& open : std::vector<std::function<void(LaunchSituation&)>>{
           [](LaunchSituation& s) { s.resolved = false; },
           [](LaunchSituation& s) { s.above_settled = false; },
           [](LaunchSituation& s) { s.roster_complete = false; },
           [](LaunchSituation& s) { s.unheard = std::make_pair(VehicleId(2), VehicleId(3)); }}) {
    LaunchSituation s = ready();
    open(s);
    EXPECT_EQ(a.decide(kBoot + 2.5, s), LaunchDecision::kNotYet);
  }
  EXPECT_EQ(a.decide(kBoot + 2.5, ready()), LaunchDecision::kLaunch);
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 3.0);
}

TEST(LaunchAgreement, WaitsForSilentVehiclesUntilThePeerWaitEnds) {
  LaunchAgreement a({}, VehicleId(1), kBoot);
  a.planReady(kBoot);
  LaunchSituation s = ready();
  s.roster_complete = false;
  EXPECT_EQ(a.decide(kBoot + 3.0, s), LaunchDecision::kWaitForSilent);
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 4.5);
  // After window + peer wait it launches without them, at a launch time still ahead.
  EXPECT_EQ(a.decide(kBoot + 8.0, s), LaunchDecision::kLate);
  EXPECT_GT(a.launch_wall_s(), kBoot + 8.0);
  EXPECT_EQ(a.decide(a.launch_wall_s(), s), LaunchDecision::kLaunch);
}

TEST(LaunchAgreement, HoldsForAnUnheardVehicleAndRejoinsWithBackoff) {
  LaunchAgreement a({}, VehicleId(5), kBoot);
  a.planReady(kBoot);
  LaunchSituation s = ready();
  s.unheard = std::make_pair(VehicleId(2), VehicleId(3));  // 2 < 5: this side goes first
  EXPECT_EQ(a.decide(kBoot + 3.0, s), LaunchDecision::kStartHold);
  EXPECT_TRUE(a.holdingForUnheard());
  EXPECT_EQ(a.decide(kBoot + 7.9, s), LaunchDecision::kHold);
  EXPECT_EQ(a.decide(kBoot + 8.0, s), LaunchDecision::kHoldAndRejoin);
  EXPECT_EQ(a.decide(kBoot + 17.9, s), LaunchDecision::kHold);
  EXPECT_EQ(a.decide(kBoot + 18.0, s), LaunchDecision::kHoldAndRejoin);
  s.unheard.reset();
  EXPECT_EQ(a.decide(kBoot + 19.0, s), LaunchDecision::kHoldEnded);
  EXPECT_FALSE(a.holdingForUnheard());
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 22.0);
}

TEST(LaunchAgreement, RelaunchesAnOpenConflictAndWaitsForThoseAbove) {
  LaunchAgreement a({}, VehicleId(1), kBoot);
  a.planReady(kBoot);
  LaunchSituation s = ready();
  s.resolved = false;
  EXPECT_EQ(a.decide(kBoot + 3.0, s), LaunchDecision::kRelaunch);
  EXPECT_EQ(a.relaunches(), 1);
  // The guard (1 s) and two wait steps (0.5 s) later, not a whole window (3 s) later.
  EXPECT_DOUBLE_EQ(LaunchOptions{}.relaunchStep_wall_s(), 2.0);
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 5.0);
  s.resolved = true;
  s.above_settled = false;
  EXPECT_EQ(a.decide(kBoot + 5.05, s), LaunchDecision::kWaitForAbove);
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 5.0);  // within the late-launch margin
  EXPECT_EQ(a.decide(kBoot + 5.2, s), LaunchDecision::kWaitForAbove);
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 6.7);
}

/// A conflict with someone above who still negotiates is waited out (they may change back, and
/// the moved launch lets this one negotiate again); once they settle, or when one of them passes
/// where this one waits (it may be waiting for this one), it is relaunched.
TEST(LaunchAgreement, AConflictWaitsForThoseAboveWhileTheyStillNegotiate) {
  LaunchAgreement a({}, VehicleId(1), kBoot);
  a.planReady(kBoot);
  LaunchSituation s;
  s.resolved = false;
  s.above_settled = false;
  EXPECT_EQ(a.decide(kBoot + 3.05, s), LaunchDecision::kWaitForAbove);
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 3.0);  // within the late-launch margin
  EXPECT_EQ(a.decide(kBoot + 3.2, s), LaunchDecision::kWaitForAbove);
  EXPECT_DOUBLE_EQ(a.launch_wall_s(), kBoot + 4.7);  // out of the guard: negotiates again
  EXPECT_EQ(a.relaunches(), 0);
  s.blocks_above = true;
  EXPECT_EQ(a.decide(kBoot + 4.7, s), LaunchDecision::kRelaunch);
  EXPECT_EQ(a.relaunches(), 1);
  s.blocks_above = false;
  s.above_settled = true;
  EXPECT_EQ(a.decide(a.launch_wall_s(), s), LaunchDecision::kRelaunch);
  EXPECT_EQ(a.relaunches(), 2);
}

TEST(LaunchAgreement, NeverLaunchesAPlanTimedFromALaunchAlreadyPast) {
  LaunchAgreement a({}, VehicleId(1), kBoot);
  a.planReady(kBoot);
  const double launch = a.launch_wall_s();
  EXPECT_EQ(a.decide(launch + 0.05, ready()), LaunchDecision::kLaunch);
  LaunchAgreement late({}, VehicleId(1), kBoot);
  late.planReady(kBoot);
  EXPECT_EQ(late.decide(launch + 20.0, ready()), LaunchDecision::kLate);
  EXPECT_GT(late.launch_wall_s(), launch + 20.0);
  EXPECT_EQ(late.decide(late.launch_wall_s(), ready()), LaunchDecision::kLaunch);
}

TEST(LaunchAgreement, OptionsAreValidated) {
  LaunchOptions o;
  o.launch_guard_wall_s = -1.0;
  EXPECT_THROW(LaunchAgreement(o, VehicleId(1), kBoot), std::invalid_argument);
  LaunchOptions tight;
  tight.late_start_limit_wall_s = tight.late_launch_wall_s / 2.0;
  EXPECT_THROW(LaunchAgreement(tight, VehicleId(1), kBoot), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::agent
