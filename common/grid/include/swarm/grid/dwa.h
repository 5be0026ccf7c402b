#pragma once
/// Dynamic window approach (Fox, Burgard & Thrun 1997) as the MDP path-planning paper uses it
/// (§V.B, Eq. 6–10): the command (v, ω) of the dynamic window that minimises
/// G = α·cost_to_goal + β·clearance + γ·vel, in the horizontal plane.

#include <vector>

#include "swarm/core/types.h"
#include "swarm/grid/distance_field.h"
#include "swarm/grid/risk_map.h"

namespace swarm::grid {

/// Options of the DWA local planner; limits are the paper's Table I (its min and max speed
/// columns are swapped there: max 1.0 m/s, min −0.5 m/s). The control period dt_s is passed in,
/// not read from a clock.
struct DwaOptions {
  double v_min_mps = -0.5;        ///< min speed (reverse)
  double v_max_mps = 1.0;         ///< max speed
  double omega_max_radps = 0.7;   ///< max yaw rate
  double a_max_mps2 = 0.5;        ///< max acceleration, bounds the window in v
  double alpha_max_radps2 = 0.7;  ///< max yaw acceleration, bounds the window in ω (not given)
  double dt_s = 0.1;              ///< dt
  double horizon_s = 1.0;         ///< forward simulation of each (v, ω) (not given)
  int v_samples = 7;
  int omega_samples = 15;
  double alpha = 1.0;  ///< α, gain of cost_to_goal (the paper varies it 0..5)
  double beta = 1.0;   ///< β, gain of the clearance cost
  double gamma = 1.0;  ///< γ, gain of the velocity cost (1 "for the purpose of comparisons")
  double r_s_m = 1.0;  ///< r_s of the clearance cost (Eq. 9)
  double min_clearance_m = 0.5;  ///< trajectories closer (grid distance) collide: inadmissible
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// Planar unicycle state at a fixed altitude.
struct DwaState {
  Vec3 position_m = Vec3::Zero();
  double yaw_rad = 0.0;
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

/// The chosen command and its objective value.
struct DwaCommand {
  double v_mps = 0.0;
  double omega_radps = 0.0;
  double score = 0.0;       ///< G of the command (lower is better)
  bool admissible = false;  ///< false: no sampled (v, ω) was admissible; the command brakes
};

/// The terms of G for one simulated trajectory (Eq. 6–10).
struct DwaCost {
  double to_goal = 0.0;  ///< cost_g = √(dx² + dy²) from the trajectory's end to the goal (Eq. 8)
  double clearance = 0.0;  ///< largest cost_c (Eq. 9) along the trajectory
  double velocity = 0.0;   ///< cost_v = v_max − v (Eq. 10)
  double g = 0.0;          ///< G = α·to_goal + β·clearance + γ·velocity
};

/// G of a trajectory (its states after each dt) under command speed v.
/// Ambiguity: Eq. 6 is said to be maximised, but its terms are costs (Eq. 8–10) and the paper's
/// gains behave as costs (a larger α gives a shorter path); G is minimised. Eq. 10 reads
/// γ·(v_max − v_new) (garbled in the source): the cost of flying slower than the limit.
DwaCost dwaCost(const std::vector<DwaState>& trajectory, double v_mps, const Vec3& goal_m,
                const DistanceField& field, const RiskMap& risk, const DwaOptions& options);

/// One DWA decision: samples the dynamic window (v within a_max·dt of the current speed and in
/// [v_min, v_max], ω within alpha_max·dt and in [−ω_max, ω_max]), simulates each pair for
/// horizon_s, rejects those that reach a cell of P_c = 1 (blocked, or outside the grid, which
/// counts as blocked: the distance field's interpolation clamps to the grid and would let a
/// trajectory leave it), come closer than min_clearance_m or cannot stop before the nearest
/// obstacle (|v| ≤ √(2·d·a_max), Fox et al.'s admissible velocities) and keeps the lowest G.
DwaCommand dwaStep(const DwaState& state, const Vec3& goal_m, const DistanceField& field,
                   const RiskMap& risk, const DwaOptions& options);

/// The point `lookahead_m` further along the polyline than the path point closest to p (the
/// goal when that runs past the end): the moving sub-goal with which DWA, a local planner,
/// follows a global grid path instead of getting trapped in front of obstacles.
Vec3 lookaheadPoint(const std::vector<Vec3>& path_m, const Vec3& p_m, double lookahead_m);

/// The state after applying (v, ω) for dt_s: the circular arc of Eq. 4–5 integrating Eq. 1–2
/// (ẋ = v·cos θ, ẏ = v·sin θ, θ̇ = ω), Δx = (v/ω)·(sin(θ + ω·dt) − sin θ),
/// Δy = (v/ω)·(cos θ − cos(θ + ω·dt)), and Δx = v·cos θ·dt, Δy = v·sin θ·dt for ω = 0; θ (yaw)
/// += ω·dt, wrapped to (−π, π]; altitude unchanged.
/// Ambiguity: Eq. 5 as printed (after Fox et al.) reads (v/ω)·(sin θ − sin(θ + ω·t)), whose limit
/// for ω → 0 is −v·cos θ·t, the opposite of its own ω = 0 case and of Eq. 1; the integral of
/// Eq. 1, continuous in ω, is used.
DwaState dwaPropagate(const DwaState& state, double v_mps, double omega_radps, double dt_s);

}  // namespace swarm::grid
