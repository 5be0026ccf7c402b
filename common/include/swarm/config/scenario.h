#pragma once
/// A scenario: the world, the vehicles and every tunable of a run, loaded once from YAML.

#include <stdexcept>
#include <string>
#include <vector>

#include "swarm/config/kinds.h"
#include "swarm/core/types.h"
#include "swarm/env/obstacles.h"
#include "swarm/env/safety.h"
#include "swarm/roadmap/roadmap.h"

namespace swarm::config {

/// A scenario file or value is wrong; the message names the file, the field and the value.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One vehicle of the swarm.
struct VehicleSpec {
  VehicleId id;
  Vec3 start_m = Vec3::Zero();
  Vec3 goal_m = Vec3::Zero();
  /// Waypoints to fly through between start and goal, in order (an operator's route): when
  /// given, the vehicle flies start → via → goal instead of querying the roadmap.
  std::vector<Vec3> via_m;
};

/// How trajectories are built and retimed.
struct TrajectoryOptions {
  SplineConstruction spline = SplineConstruction::kInterpolation;
  /// Thesis spline only: uniform knots over [0, duration_s] (the thesis's [0, 10]) instead of the
  /// shortest duration within the limits; 0: the shortest.
  double duration_s = 0.0;
  RescalingMode rescaling = RescalingMode::kFastest;
  /// The thesis rescaling's step δ, simulated seconds (Ch. 4: 0.5).
  double rescale_step_s = 0.5;
};

/// Knot vectors published elsewhere for this scenario (a paper's table), shown beside the
/// swarm's own in the report.
struct ReferenceKnots {
  std::string source;  ///< where they are printed, e.g. "thesis Table 4-1"
  /// Decimals the source prints (it cuts, not rounds, e.g. 0.769 for 10/13).
  int decimals = 3;
  std::vector<std::pair<VehicleId, std::vector<double>>> knots;
  /// `value` as the source prints it: cut (not rounded) to `decimals`.
  double cut(double value) const;
  /// The vehicle's reference knots, or nullptr.
  const std::vector<double>* of(VehicleId id) const;
  /// `knots` print as the reference of vehicle `id`: same count, each cut to `decimals` equal to
  /// the printed value. False without a reference for it.
  bool matches(VehicleId id, const std::vector<double>& knots) const;
};

/// Occupancy-grid parameters for the grid planners.
struct GridOptions {
  double voxel_size_m = 0.5;
};

/// How vehicles find each other on the network.
struct NetworkOptions {
  DiscoveryMode discovery = DiscoveryMode::kMulticast;
  std::vector<std::string> initial_peers;            ///< "ip" or "ip:port", for initial_peers
  std::string discovery_server = "127.0.0.1:11811";  ///< for discovery_server
  int domain_id = 0;
  TransportKind transport = TransportKind::kUdp;
};

/// Parameters of the decentralized runtime.
struct RuntimeOptions {
  double time_scale = 1.0;                 ///< simulated seconds per wall second
  double negotiation_window_wall_s = 3.0;  ///< wall time from start-up to the proposed launch
  double launch_guard_wall_s = 1.0;        ///< a launch this close is no longer moved later
  double peer_wait_wall_s = 5.0;           ///< extra wall time to wait for silent scenario vehicles
  double state_rate_hz = 20.0;             ///< VehicleState publication rate, wall clock
  double max_delay_sim_s = 120.0;          ///< largest delay (simulated seconds) a vehicle accepts
  double timeout_wall_s = 120.0;           ///< wall time after which a vehicle gives up
  /// An in-flight change takes effect this long (wall) after it is decided and published, so
  /// peers hear of it before it matters (the splice lies this far ahead of the vehicle).
  double replan_delay_wall_s = 0.4;
  /// Period of the in-flight check against predicted obstacles and peers, wall seconds.
  double check_period_wall_s = 0.2;
  /// A peer whose states stop this long (wall) without saying it ended is lost: its last
  /// trajectory and its last position become obstacles. States are the heartbeat; the DDS
  /// writers' liveliness lease is the same (Fast DDS 2.9 can miss a lapse with several writers
  /// per participant). At most kMaxPeerSilence_s.
  double peer_silence_wall_s = 1.0;
};

/// The longest runtime.peer_silence_s: half the DDS participant lease (120 s).
constexpr double kMaxPeerSilence_s = 60.0;

/// An obstacle the scenario scripts: it appears, may move, and may vanish (replayable runs).
struct ScriptedObstacle {
  std::uint32_t id = 0;
  env::Shape shape;      ///< box, sphere or cylinder at its position when it appears
  bool dynamic = false;  ///< dynamic obstacles move; static ones are new map content
  Vec3 velocity_mps = Vec3::Zero();
  double appear_at_sim_s = 0.0;  ///< simulated seconds after the swarm's launch
  double vanish_at_sim_s = 0.0;  ///< simulated seconds after the swarm's launch; 0: never
};

/// How vehicles learn of scripted obstacles.
struct SensingOptions {
  SensingMode mode = SensingMode::kBroadcast;
  double range_m = 6.0;
};

/// Everything a run needs. validate() checks ranges and cross-field consistency.
struct Scenario {
  std::string name;
  std::string source_path;  ///< file it was loaded from, for messages
  Bounds bounds;
  std::vector<env::Shape> obstacles;
  double obstacle_point_spacing_m = 0.2;
  env::VehicleLimits limits;
  roadmap::RoadmapOptions roadmap;
  std::vector<VehicleSpec> vehicles;
  double separation_m = 1.0;                ///< required distance between vehicle centres
  PlannerKind planner = PlannerKind::kPrm;  ///< global planner that feeds the spline
  GridOptions grid;
  TrajectoryOptions trajectory;
  ReferenceKnots reference;
  NetworkOptions network;
  RuntimeOptions runtime;
  std::vector<ScriptedObstacle> scripted_obstacles;
  SensingOptions sensing;
  /// Closed (default): a sample for an id outside `vehicles` never makes a peer (docs/security.md).
  MembershipMode membership = MembershipMode::kClosed;

  /// Throws ScenarioError naming the first bad field and its value. Does not check obstacles
  /// against starts and goals (that needs the clearance map: see validateAgainstObstacles).
  void validate() const;
  /// The vehicle with this id, or nullptr.
  const VehicleSpec* vehicle(VehicleId id) const;
  /// The rate every vehicle announces its state at: runtime.state_rate_hz, lowered in a swarm
  /// so large that each vehicle would receive more than kStateReceptionBudgetHz states a
  /// second, never below three periods per runtime.peer_silence_s (the silence still tells a
  /// lost peer).
  double stateRateHz() const;
};

/// States per second one vehicle receives from the whole swarm at most (stateRateHz). Their
/// traffic grows with the square of the swarm: 64 vehicles at 20 Hz on one 2-core machine
/// delivered 80 000 states a second and spent most of their CPU in Fast DDS doing it.
inline constexpr double kStateReceptionBudgetHz = 320.0;

/// Reads and validates a scenario file: unknown keys, missing fields, wrong types and bad
/// values all raise ScenarioError with "<file>: <field>: <problem> (<value>)".
Scenario loadScenario(const std::string& path);
/// Same, from YAML text; `origin` names the source in messages.
Scenario parseScenario(const std::string& yaml_text, const std::string& origin);

}  // namespace swarm::config
