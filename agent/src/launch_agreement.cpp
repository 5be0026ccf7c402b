#include "swarm/agent/launch_agreement.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "swarm/core/format.h"

namespace swarm::agent {

void LaunchOptions::validate() const {
  const auto check = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("launch: ") + name +
                                  " must be finite and not negative (" + core::fmt(v) + ")");
    }
  };
  check(negotiation_window_wall_s, "negotiation_window_wall_s");
  check(launch_guard_wall_s, "launch_guard_wall_s");
  check(peer_wait_wall_s, "peer_wait_wall_s");
  check(wait_step_wall_s, "wait_step_wall_s");
  check(late_launch_wall_s, "late_launch_wall_s");
  check(late_start_limit_wall_s, "late_start_limit_wall_s");
  if (late_start_limit_wall_s < late_launch_wall_s) {
    throw std::invalid_argument(
        "launch: late_start_limit_wall_s (" + core::fmt(late_start_limit_wall_s) +
        ") must be at least late_launch_wall_s (" + core::fmt(late_launch_wall_s) + ")");
  }
  rejoin.validate();
}

LaunchAgreement::LaunchAgreement(LaunchOptions options, VehicleId self, double boot_wall_s)
    : options_(options),
      self_(self),
      ready_wall_s_(boot_wall_s),
      launch_wall_s_(boot_wall_s + options.negotiation_window_wall_s),
      rejoin_(options.rejoin) {
  options_.validate();
}

void LaunchAgreement::planReady(double now_wall_s) {
  ready_wall_s_ = now_wall_s;
  launch_wall_s_ = now_wall_s + options_.negotiation_window_wall_s;
}

bool LaunchAgreement::consider(double proposed_wall_s, double deadband_s, double now_wall_s) {
  if (proposed_wall_s > launch_wall_s_ + deadband_s &&
      now_wall_s < launch_wall_s_ - options_.launch_guard_wall_s &&
      proposed_wall_s - now_wall_s <=
          options_.negotiation_window_wall_s + options_.launch_guard_wall_s) {
    launch_wall_s_ = proposed_wall_s;
    return true;
  }
  return false;
}

LaunchDecision LaunchAgreement::decide(double now_wall_s, const LaunchSituation& s) {
  if (now_wall_s < launch_wall_s_) {
    // Inside the guard a resolved trajectory below settled vehicles can no longer change: commit
    // it now, so those ranked below settle on it a guard earlier (a chain of vehicles waiting
    // each for the one above commits within one guard, not one guard and more per link). The
    // body still hovers at its start until the launch time.
    const bool final = frozen(now_wall_s) && s.roster_complete && !s.unheard && !holding_ &&
                       s.resolved && s.above_settled;
    return final ? LaunchDecision::kLaunch : LaunchDecision::kNotYet;
  }
  const double wait_until =
      ready_wall_s_ + options_.negotiation_window_wall_s + options_.peer_wait_wall_s;
  if (!s.roster_complete && now_wall_s < wait_until) {
    // Someone of the scenario is still silent: a plan made without it may be unsafe.
    launch_wall_s_ = now_wall_s + options_.launch_guard_wall_s + options_.wait_step_wall_s;
    return LaunchDecision::kWaitForSilent;
  }
  if (s.unheard) {
    // Alive (a peer holds its trajectory) but unheard here: its plan is unknown and it cannot
    // yield to this vehicle, so flying now would be blind. Of a pair that cannot hear each other
    // the higher id rejoins first.
    if (!holding_) {
      holding_ = true;
      rejoin_.due(now_wall_s, s.unheard->first < self_);
      return LaunchDecision::kStartHold;
    }
    return rejoin_.due(now_wall_s, s.unheard->first < self_) ? LaunchDecision::kHoldAndRejoin
                                                             : LaunchDecision::kHold;
  }
  if (holding_) {
    holding_ = false;
    rejoin_.reset();
    launch_wall_s_ = now_wall_s + options_.negotiation_window_wall_s;
    return LaunchDecision::kHoldEnded;
  }
  // A conflict with those above still negotiating is waited out: they may change back, and
  // once the launch moves on this one negotiates again around what they settle on. A relaunch
  // announces a hold, which ranks first and stands at the start for ever to everyone, and the
  // frozen plans below met it in turn (swarm64, real processes: 176 relaunches a run). Only when
  // one of them passes where this one stands may it be waiting for this one (each goal the
  // other's start): the hold, ranking first, is what breaks that tie.
  if (!s.resolved && (s.above_settled || s.blocks_above)) {
    ++relaunches_;
    launch_wall_s_ = now_wall_s + options_.relaunchStep_wall_s();
    return LaunchDecision::kRelaunch;
  }
  if (!s.above_settled) {
    // Never fly on a plan that may still change.
    if (now_wall_s - launch_wall_s_ > options_.late_launch_wall_s) {
      launch_wall_s_ = now_wall_s + options_.launch_guard_wall_s + options_.wait_step_wall_s;
    }
    return LaunchDecision::kWaitForAbove;
  }
  if (now_wall_s - launch_wall_s_ > options_.late_start_limit_wall_s) {
    launch_wall_s_ = now_wall_s + options_.launch_guard_wall_s + options_.wait_step_wall_s;
    return LaunchDecision::kLate;
  }
  return LaunchDecision::kLaunch;
}

}  // namespace swarm::agent
