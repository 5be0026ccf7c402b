#pragma once
/// How the peers appear to this vehicle as obstructions on its simulated clock: a peer's
/// published trajectory (clock-corrected, at the separation its health calls for), a waiting
/// peer standing at its start, the region a lost peer may be anywhere in, and the starts of
/// scenario vehicles never heard of.

#include <set>
#include <vector>

#include "swarm/agent/peer_health.h"
#include "swarm/agent/peer_table.h"
#include "swarm/config/scenario.h"
#include "swarm/conflict/negotiation.h"
#include "swarm/core/sim_clock.h"
#include "swarm/roadmap/query.h"

namespace swarm::agent {

/// Options of the lost-peer region.
struct PeerObstructionOptions {
  /// How much earlier (simulated seconds) than its plan a lost peer is taken to reach each point
  /// of its path: the clock correction's error and a splice it could not announce.
  double lost_early_sim_s = 1.0;
  /// Spacing of the lost path's samples, metres (well inside the separation, so no gap lets
  /// anyone through).
  double lost_sample_spacing_m = 0.3;
  /// How long (simulated seconds) after a lost peer's trajectory ended its path stays blocked.
  double lost_grace_sim_s = 10.0;
  /// How long (wall seconds) a lower-priority flying peer may take to hear a new plan of this
  /// vehicle and splice its own around it: a new curve of this vehicle must keep clear of the
  /// peer's published plan over that long, after which the peer gives way (it treats this
  /// vehicle as binding); its parked end binds for ever. VehicleOptions::fromScenario sets it
  /// to twice the check period plus the replan delay.
  double give_way_wall_s = 1.2;
  /// Two vehicles in flight that reach where their paths meet within this many simulated
  /// seconds of each other are ordered by the geometric rule instead (passesFirstInFlight).
  double in_flight_tie_sim_s = 1.0;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// Builds obstructions from the peer table. Holds references: the table, health and scenario
/// must outlive it. Not thread-safe.
class PeerObstructions {
 public:
  PeerObstructions(PeerObstructionOptions options, const config::Scenario& scenario,
                   const PeerHealth& health, VehicleId self);

  /// The peer's published trajectory on this vehicle's simulated clock.
  conflict::Obstruction trajectoryOf(const Peer& peer) const;
  /// A lost peer (crashed or cut off): its last position, blocked at all times, and every point
  /// of its path beyond where it was last heard of, each blocked from when its plan reaches it
  /// (less lost_early_sim_s) on: it may have stopped anywhere behind its plan, never ahead of
  /// it. Until its trajectory ended a grace period ago (then only its last position).
  std::vector<conflict::Obstruction> lostRegion(const Peer& peer, double now_wall_s) const;
  /// The peer's trajectory, and its lost region when it is lost.
  std::vector<conflict::Obstruction> of(const Peer& peer, double now_wall_s) const;
  /// Who looks at a waiting peer, and so for how long its start and its published plan bind.
  enum class Viewer {
    /// A vehicle still free to retime its launch: the start binds until the peer's launch time
    /// (a vehicle whose goal it is, in a swap, arrives later) and a launching peer's plan binds
    /// whole. Giving way to a plan that no longer changes costs this vehicle a retiming; the
    /// peer's relaunch would cost it a hold that every vehicle near its start has to yield to.
    kPlanning,
    /// A vehicle inside its launch guard, about to commit: the start binds until the peer's
    /// launch time and a launching peer's plan over the reaction time only (as in flight).
    kLaunching,
    /// A vehicle in flight: the start binds until the peer leaves (its launch time may still
    /// move) and a launching peer's plan over the reaction time only.
    kFlying,
  };
  /// A negotiating peer standing at its start, and flying what it published (holding at its
  /// start until it leaves) once its launch time is within give_way_wall_s (its commit may be on
  /// the way, and it no longer changes) or when it cannot hear this vehicle. A peer that hears
  /// this vehicle ranks below it once this one has committed, so its plan binds a committing
  /// viewer only until give_way_wall_s past its launch time (or now, if later): having heard the
  /// commit it relaunches rather than fly into it, and should it commit without having heard it,
  /// the flight checks see that commit within the reaction time. Binding it whole made a vehicle
  /// that had just launched slow 3x for a lower-ranked one's plan, made against its previous
  /// revision, which pushed it into the frozen plans of others, who relaunched (swarm64: dozens
  /// of relaunches in a row). Empty for a peer that is not negotiating or is lost.
  std::vector<conflict::Obstruction> waiting(const Peer& peer, double now_wall_s,
                                             Viewer viewer) const;
  /// The peer's launch time is within give_way_wall_s of now (on this vehicle's clock).
  bool launching(const Peer& peer, double now_wall_s) const;
  /// Scenario vehicles never heard of may sit at their scenario start (not started, or not yet
  /// discovered): each start blocked, at the distrust separation.
  std::vector<conflict::Obstruction> unheardStarts(const PeerTable& peers, double now_wall_s) const;
  /// The committed peers in flight that pass before this vehicle where their paths meet
  /// (conflict::passesFirstInFlight): this vehicle gives way to them. `curve` is this vehicle's
  /// committed curve, launched at launch_wall_s, and `path` its samples.
  std::set<VehicleId> aheadInFlight(const PeerTable& peers, const spline::BSpline& curve,
                                    const conflict::PathSamples& path, double launch_wall_s) const;
  /// What a flying vehicle keeps clear of: every peer (`all`, to validate a new curve; one it
  /// does not give way to only over give_way_wall_s and from where it parks) or the ones it
  /// gives way to — those `ahead` and those that cannot yield; waiting peers stand at their
  /// start (and fly what they published if they cannot hear this vehicle); unheard starts.
  std::vector<conflict::Obstruction> inFlight(const PeerTable& peers, double now_wall_s, bool all,
                                              const std::set<VehicleId>& ahead) const;
  /// Where the peers still have to pass, as regions of their required distance × margin along
  /// their paths: a negotiating peer's whole published path (it launches on it), a flying one's
  /// from where it is at now on, each with its goal (the path's end). Lost, holding, arrived and
  /// failed peers stand where they are (an obstruction already) and need no way.
  std::vector<roadmap::KeepOut> stillNeeded(const PeerTable& peers, double now_wall_s,
                                            double margin) const;
  /// The vehicle's simulated clock.
  const SimClock& clock() const { return clock_; }

 private:
  /// v_max in metres per wall second: what a vehicle covers in a wall second of clock doubt.
  double topSpeed_m_per_wall_s() const { return scenario_.limits.v_max_mps * clock_.scale(); }
  /// `moving` (the peer's trajectory) as pieces: the clock's uncertainty widens the separation
  /// only where the peer moves, since it may be anywhere the uncertain time puts it on its curve.
  /// Until it has surely left (its start less the uncertainty) it stands at its first point, and
  /// once it has surely arrived (its end plus the uncertainty) at its last, whatever the clock,
  /// so the bare distance binds there. Each piece binds inside `moving`'s own window; empty
  /// pieces are left out. Unsplit for a lost peer (its region is widened throughout) and where
  /// nothing widens. Without this, two vehicles waiting 1.4 m apart at their starts under 300 ms
  /// of delivery delay kept each other 2 m apart, and neither could launch (the delay sweep).
  std::vector<conflict::Obstruction> certainAtRest(conflict::Obstruction moving,
                                                   const Peer& peer) const;

  PeerObstructionOptions options_;
  const config::Scenario& scenario_;
  const PeerHealth& health_;
  VehicleId self_;
  SimClock clock_;
};

}  // namespace swarm::agent
