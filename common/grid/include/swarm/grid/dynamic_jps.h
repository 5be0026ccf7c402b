#pragma once
/// Dynamic JPS (the dynamic-JPS paper): JPS with adaptive g/h weights, and the dynamic
/// evaluation Φ(v, ω) that picks the vehicle's next motion from its current state when it
/// replans.

#include <vector>

#include "swarm/core/types.h"
#include "swarm/grid/occupancy_grid.h"
#include "swarm/grid/search.h"

namespace swarm::grid {

/// Options of dynamic JPS. a0, b0, α, β, γ are the paper's; the hardware limits default to its
/// simulated quadrotor (10 m/s, 90°/s); accelerations, Δt and the horizon are the project's.
struct DynamicJpsOptions {
  double a0 = 1.5;                              ///< a0 of a(n) = a0^(1−h/D)
  double b0 = 2.0;                              ///< b0 of b(n) = b0^(h/D)
  double alpha = 0.5;                           ///< α, weight of the heading term P
  double beta = 0.3;                            ///< β, weight of the deviation term Q
  double gamma = 0.2;                           ///< γ, weight of the hardware-limit term V
  double v_min_mps = 0.0;                       ///< v_min
  double v_max_mps = 10.0;                      ///< v_max
  double omega_max_radps = 1.5707963267948966;  ///< ω_max (ω_min = −ω_max), pitch and yaw
  double a_v_max_mps2 = 3.0;                    ///< a_v^max
  double a_omega_max_radps2 = 3.0;              ///< a_ω^max
  double dt_s = 0.1;                            ///< Δt of the motion model
  int horizon_steps = 10;                       ///< steps of each candidate trajectory
  int v_samples = 5;                            ///< samples of v across the window
  int omega_samples = 5;                        ///< samples of ω_φ (yaw) across the window
  int omega_pitch_samples = 3;                  ///< samples of ω_θ (pitch) across the window
  double deviation_scale_m = 2.0;               ///< Q is the mean deviation over this
  JpsOptions jps;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// The adaptive priority f = a(n)·g + b(n)·h of the paper, D being the Euclidean start–target
/// distance (set by the search).
Priority adaptivePriority(const DynamicJpsOptions& options);

/// The vehicle's state at step k of the paper's motion model: position (x, y, z), speed v,
/// pitch θ, yaw φ and the angular velocities ω_θ, ω_φ.
struct MotionState {
  Vec3 position_m = Vec3::Zero();
  double v_mps = 0.0;
  double theta_rad = 0.0;  ///< θ, pitch (climb angle)
  double phi_rad = 0.0;    ///< φ, yaw
  double omega_theta_radps = 0.0;
  double omega_phi_radps = 0.0;
};

/// The state of a vehicle at p_m moving with velocity_mps (θ, φ from its direction; at rest
/// θ = φ = 0) and no angular velocity.
MotionState motionStateFrom(const Vec3& p_m, const Vec3& velocity_mps);

/// One step of the paper's discrete motion model under the command (v, ω_θ, ω_φ):
/// x += v·cosθ·cosφ·Δt, y += v·cosθ·sinφ·Δt, z += v·sinθ·Δt, θ += ω_θ·Δt, φ += ω_φ·Δt
/// (the position moves with the step's commanded v and the angles at step k).
MotionState propagateMotion(const MotionState& s, double v_mps, double omega_theta_radps,
                            double omega_phi_radps, double dt_s);

/// The window of commands reachable in one Δt: [v − a_v^max·Δt, v + a_v^max·Δt] and
/// [ω − a_ω^max·Δt, ω + a_ω^max·Δt] for each angular velocity (the paper's acceleration bounds).
struct VelocityWindow {
  double v_lo = 0.0, v_hi = 0.0;
  double omega_theta_lo = 0.0, omega_theta_hi = 0.0;
  double omega_phi_lo = 0.0, omega_phi_hi = 0.0;
};

/// The window around the state's (v, ω_θ, ω_φ).
VelocityWindow velocityWindow(const MotionState& s, const DynamicJpsOptions& options);

/// V(v, ω): how far a command exceeds v_min ≤ v ≤ v_max and |ω| ≤ ω_max, each excess over
/// the limit it breaks (v_max or ω_max), summed.
/// Ambiguity: the paper calls 𝒱(v, ω) the feasible set but also penalises violations with V;
/// here the window holds what the accelerations can reach and V penalises what the speed and
/// turn-rate limits forbid (within the window the acceleration bounds always hold).
double limitViolation(double v_mps, double omega_theta_radps, double omega_phi_radps,
                      const DynamicJpsOptions& options);

/// Terms of Φ(v, ω) = α·P + β·Q + γ·V for one candidate trajectory. The paper leaves P and Q
/// unscaled; here P is an angle over π and Q a distance over deviation_scale_m so that the
/// paper's weights combine terms of order one.
struct DynamicEvaluation {
  double heading_change = 0.0;  ///< P: angle of the final heading to the reference's direction / π
  double deviation = 0.0;       ///< Q: mean distance of the trajectory points to the reference
  double violation = 0.0;       ///< V: limitViolation of the command
  double score = 0.0;           ///< Φ
};

/// A command of the window, its trajectory (horizon_steps + 1 states) and evaluation.
struct DynamicCandidate {
  double v_mps = 0.0;
  double omega_theta_radps = 0.0;
  double omega_phi_radps = 0.0;
  std::vector<MotionState> trajectory;
  DynamicEvaluation evaluation;
  bool free = false;  ///< every segment of the trajectory lies in free space
};

/// Φ of a trajectory against the reference path (the previously planned path): P compares the
/// final heading with the reference's direction at the point nearest the trajectory's end,
/// Q averages the distances of the trajectory's points to the reference.
DynamicEvaluation evaluateCandidate(const std::vector<MotionState>& trajectory, double v_mps,
                                    double omega_theta_radps, double omega_phi_radps,
                                    const std::vector<Vec3>& reference_m,
                                    const DynamicJpsOptions& options);

/// Every command of the window (v_samples × omega_pitch_samples × omega_samples), simulated
/// with the motion model and evaluated against `reference_m`.
std::vector<DynamicCandidate> dynamicWindow(const OccupancyGrid& grid, const MotionState& state,
                                            const std::vector<Vec3>& reference_m,
                                            const DynamicJpsOptions& options);

/// A replanned path with the command that starts it.
struct DynamicReplan {
  SearchResult search;            ///< status; expansions of every search run
  std::vector<Vec3> waypoints_m;  ///< vehicle position, the chosen trajectory's end, JPS to goal
  DynamicCandidate chosen;        ///< the free candidate of lowest Φ (unset when none)
  bool command_found = false;     ///< false: no free candidate; waypoints are JPS's alone
};

/// Replanning from the current motion state (dynamic-JPS paper): JPS with the adaptive weights
/// from the vehicle's voxel to the goal, then the window's candidates evaluated against the
/// previous path (or, when there is none, the new JPS path); the free candidate of lowest Φ
/// leads the new path, which continues by adaptive JPS from its end. Statuses as planOnGrid's.
DynamicReplan replanDynamicJps(const OccupancyGrid& grid, const MotionState& state,
                               const Vec3& goal_m, const std::vector<Vec3>& previous_m,
                               const DynamicJpsOptions& options = {});

}  // namespace swarm::grid
