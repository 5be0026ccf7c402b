#pragma once
/// Domain types of everything the swarm exchanges. The DDS adapter converts its generated IDL
/// types to and from these in one place; nothing else sees the wire types.

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/core/types.h"

namespace swarm::msg {

/// What a published trajectory means to the others.
enum class TrajectoryStatus : std::uint8_t {
  kNegotiating = 0,  ///< may still change before launch
  kCommitted = 1,    ///< the vehicle flies it (launch time passed)
  kFailed = 2,       ///< the vehicle could not plan; treat its start as an obstacle
  kHolding = 3,      ///< could not pass at its launch: stays where it is until it relaunches
};

/// A vehicle's phase, as published in its state.
enum class Phase : std::uint8_t {
  kPlanning = 0,
  kNegotiating = 1,
  kFlying = 2,
  kHolding = 3,
  kArrived = 4,
  kFailed = 5,
};

/// Stable snake_case name of a phase, for logs and reports.
const char* toString(Phase p);

/// A vehicle's trajectory: only the spline's control points and knots describe the motion.
/// Knots are simulated seconds from `start_wall_s`; positions are world metres.
struct Trajectory {
  VehicleId vehicle;
  std::uint32_t revision = 0;
  /// Priority data: wall time (UNIX seconds) the vehicle's launch group starts (earlier groups
  /// pass first) and the geometric path length, shared so every vehicle ranks pairs alike.
  double launch_wall_s = 0.0;
  double path_length_m = 0.0;
  std::string roadmap_digest;
  std::uint8_t degree = 3;
  std::vector<Vec3> control_points;
  std::vector<double> knots;
  double start_wall_s = 0.0;  ///< wall time (UNIX seconds) at which knot time tBegin is flown
  double time_scale = 1.0;    ///< simulated seconds per wall second
  TrajectoryStatus status = TrajectoryStatus::kNegotiating;
};

/// A vehicle's flown state, published at ≥ 10 Hz.
struct VehicleState {
  VehicleId vehicle;
  double sent_wall_s = 0.0;   ///< sender's wall clock (UNIX seconds) when sampled
  double flight_sim_s = 0.0;  ///< simulated seconds since the vehicle's trajectory start
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps_wall = Vec3::Zero();  ///< metres per WALL second (sim velocity × time_scale)
  Phase phase = Phase::kPlanning;
  std::uint32_t revision = 0;  ///< trajectory revision being flown
  /// Vehicles whose trajectories the sender holds (not lost, arrived or failed), ascending: a
  /// peer missing from this list does not know the sender's trajectory, so cannot yield to it.
  std::vector<VehicleId> heard;
};

/// Kinds and shapes of obstacle reports (the obstacle issue).
enum class ObstacleKind : std::uint8_t { kStatic = 0, kDynamic = 1 };
enum class ObstacleShape : std::uint8_t { kSphere = 0, kBox = 1, kCylinder = 2 };

/// An observed obstacle, keyed by id.
struct Obstacle {
  std::uint32_t id = 0;
  ObstacleKind kind = ObstacleKind::kStatic;
  ObstacleShape shape = ObstacleShape::kSphere;
  Vec3 position_m = Vec3::Zero();    ///< sphere centre, box centre, or cylinder base centre
  Vec3 size_m = Vec3::Zero();        ///< sphere: (r,·,·); box: half extents; cylinder: (r,·,h)
  Vec3 velocity_mps = Vec3::Zero();  ///< metres per SIMULATED second
  double observed_wall_s = 0.0;      ///< wall time of the observation
  double lifetime_wall_s = 0.0;      ///< wall seconds from observed_wall_s; 0: until withdrawn
  bool withdrawn = false;            ///< the obstacle vanished
};

}  // namespace swarm::msg
