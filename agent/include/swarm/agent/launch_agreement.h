#pragma once
/// The launch agreement: when this vehicle launches, with no coordinator. Owns the proposed
/// launch time and the rules that move it; decides at launch time whether to fly, wait, hold or
/// relaunch. Publishes nothing and reads no clock: the vehicle acts on its decisions.
///
/// Every vehicle proposes a launch at the time its plan is ready plus the negotiation window and
/// adopts any later proposal it is offered while its own launch is more than launch_guard_wall_s
/// away (the vehicle offers those of peers whose paths meet its own); so vehicles started within
/// a window of each other whose paths meet launch together, at the latest proposal. A
/// vehicle that hears of a launch only inside the guard, or after it, launches later in its own
/// group and yields to the earlier one. Launch times are wall-clock UNIX seconds.

#include <algorithm>
#include <optional>
#include <utility>

#include "swarm/agent/rejoin_policy.h"
#include "swarm/core/types.h"

namespace swarm::agent {

/// Options of the launch agreement, wall seconds.
struct LaunchOptions {
  double negotiation_window_wall_s = 3.0;  ///< from readiness to the proposed launch
  double launch_guard_wall_s = 1.0;        ///< a launch this close is no longer moved later
  double peer_wait_wall_s = 5.0;           ///< extra time to wait for silent scenario vehicles
  /// How far a launch moves while a scenario vehicle is still silent or someone ranked above
  /// has not committed (beyond the guard, so peers still negotiating adopt it).
  double wait_step_wall_s = 0.5;
  /// How long past its launch time a vehicle may wait for those ranked above before its launch
  /// moves later.
  double late_launch_wall_s = 0.1;
  /// A vehicle ready this long after its launch time does not launch: its plan, timed from that
  /// launch, would start mid-way (a stalled loop, a long re-route round); it negotiates for a
  /// new launch instead (LaunchDecision::kLate). Below it, a start at rest is ½·a·(δ·scale)²
  /// ahead of where it stands, as any loop period late. At least late_launch_wall_s.
  double late_start_limit_wall_s = 0.5;
  RejoinOptions rejoin;
  /// How far a relaunch moves the launch: past the guard with two wait steps for one more round
  /// (the holding announcement, the re-ranked trajectories), at most the negotiation window. A
  /// full window per relaunch, which every negotiating peer adopts, cost a crossing swarm at
  /// time scale 10 fifty simulated seconds each time.
  double relaunchStep_wall_s() const {
    return std::min(negotiation_window_wall_s, launch_guard_wall_s + 2.0 * wait_step_wall_s);
  }
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// What the vehicle should do now.
enum class LaunchDecision {
  kNotYet,         ///< before the launch time (and not yet final inside the guard)
  kWaitForSilent,  ///< a scenario vehicle is still silent: the launch moved a little later
  kStartHold,      ///< a vehicle others hear is unheard here: start holding (announce it)
  kHold,           ///< still holding for it
  kHoldAndRejoin,  ///< still holding, and a DDS rejoin is due
  kHoldEnded,      ///< it is heard now: negotiate again for a later launch
  /// A conflict is still open and nobody above whose path meets this one still negotiates
  /// without passing where this one stands: hold (announce it) and relaunch later.
  kRelaunch,
  /// Someone ranked above has not committed yet (whether or not a conflict is open): the launch
  /// moves a little later once it is late, and the vehicle negotiates again.
  kWaitForAbove,
  /// Ready only after the launch time had passed (a long negotiation round, a stalled loop):
  /// the plan was timed from a launch already gone, so flying it would start it mid-way. The
  /// launch moved a little later; negotiate for it.
  kLate,
  /// Commit the negotiated trajectory now and fly it from the launch time: at the launch time,
  /// or inside the guard once it is resolved and everyone ranked above has settled.
  kLaunch,
};

/// What the decision depends on.
struct LaunchSituation {
  bool roster_complete = true;  ///< every scenario vehicle has been heard of
  /// A vehicle others hear but this one does not, and who hears it.
  std::optional<std::pair<VehicleId, VehicleId>> unheard;
  bool resolved = false;       ///< the negotiated trajectory passes everyone ranked above
  bool above_settled = false;  ///< everyone ranked above it has committed or cannot yield
  /// A vehicle ranked above that still negotiates passes where this one stands: it may be
  /// waiting for this one to leave (a swap), which only this one's relaunch can end.
  bool blocks_above = false;
};

/// The agreement of one vehicle. Not thread-safe: owned by the vehicle loop.
class LaunchAgreement {
 public:
  LaunchAgreement(LaunchOptions options, VehicleId self, double boot_wall_s);

  /// The plan is ready: propose a launch one negotiation window from now. The window counts
  /// from readiness, not start-up: building the world can take long when many vehicles share a
  /// machine, and the others must still be waited for.
  void planReady(double now_wall_s);
  /// A peer's proposal, read on this clock; adopted when later than this vehicle's by more than
  /// deadband_s, while this launch is outside the guard and the proposal is within one window
  /// and guard of now. Returns true when adopted.
  bool consider(double proposed_wall_s, double deadband_s, double now_wall_s);
  /// The decision at now; moves the launch time where the decision says so.
  LaunchDecision decide(double now_wall_s, const LaunchSituation& situation);

  double launch_wall_s() const { return launch_wall_s_; }
  double ready_wall_s() const { return ready_wall_s_; }
  /// Inside the guard the published trajectory stands: others may already rely on it.
  bool frozen(double now_wall_s) const {
    return now_wall_s >= launch_wall_s_ - options_.launch_guard_wall_s;
  }
  /// Holding until a vehicle others hear is heard here.
  bool holdingForUnheard() const { return holding_; }
  /// Launches moved because a conflict was still open.
  int relaunches() const { return relaunches_; }
  /// The wait before the last rejoin that was due, wall seconds.
  double lastRejoinWait_s() const { return rejoin_.lastWait_s(); }
  const LaunchOptions& options() const { return options_; }

 private:
  LaunchOptions options_;
  VehicleId self_;
  double ready_wall_s_;
  double launch_wall_s_;
  bool holding_ = false;
  RejoinPolicy rejoin_;
  int relaunches_ = 0;
};

}  // namespace swarm::agent
