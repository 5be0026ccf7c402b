#pragma once
/// The enumerated options of a scenario. Parsed once at the edge (the scenario loader, the
/// command line) from their snake_case names; the code after that compares enum values only.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::config {

/// Global planner that produces the waypoints fed to the spline.
enum class PlannerKind {
  kPrm,           ///< "prm": shared-seed probabilistic roadmap (the thesis)
  kAstar,         ///< "astar": A* on the occupancy grid
  kJps,           ///< "jps": 3D jump point search
  kDynamicJps,    ///< "dynamic_jps": JPS with the adaptive priority
  kTdcJps,        ///< "tdc_jps": JPS in the target-direction cone, then smoothed
  kRiskDijkstra,  ///< "risk_dijkstra": Dijkstra on the risk map
  kRiskAstar,     ///< "risk_astar": A* on the risk map
  kMcts,          ///< "mcts": Monte Carlo tree search on the risk map
};

/// How the trajectory's control polygon is built from the waypoints.
enum class SplineConstruction {
  kInterpolation,  ///< "interpolation": global interpolation, waypoint-timed knots, rest to rest
  kThesis,         ///< "thesis": §3.2 pseudo-control points (3n − 2), uniform clamped knots
};

/// How a lower-ranked vehicle retimes its trajectory to pass after the ones ranked above it.
enum class RescalingMode {
  kFastest,  ///< "fastest": a stretch of every knot or a hover at the start, the earlier arrival
  kThesis,   ///< "thesis": every knot after the leading p + 1 shifted by δ (Ch. 4, Table 4-1)
};

/// How vehicles learn of scripted obstacles.
enum class SensingMode {
  kBroadcast,  ///< "broadcast": the injector publishes every obstacle
  kSensed,     ///< "sensed": each vehicle sees obstacles within its range
};

/// Who may be a peer of the swarm's vehicles.
enum class MembershipMode {
  kClosed,  ///< "closed": only the scenario's vehicles; any other id is a stranger
  kOpen,    ///< "open": also vehicles the scenario does not list (never id 0)
};

/// How vehicles find each other on the network.
enum class DiscoveryMode {
  kMulticast,        ///< "multicast": SIMPLE discovery, multicast announcements
  kInitialPeers,     ///< "initial_peers": SIMPLE discovery to listed unicast peers
  kDiscoveryServer,  ///< "discovery_server": client of a Fast DDS discovery server
};

/// Which DDS transports carry the samples.
enum class TransportKind {
  kUdp,      ///< "udp": UDPv4 only (the default: docs/benchmarks.md, "Transports")
  kBuiltin,  ///< "builtin": Fast DDS's builtin transports, shared memory + UDPv4
};

/// Every planner, the one list (the scenario's and the grid's).
const std::vector<PlannerKind>& knownPlanners();
/// True for the planners that search the occupancy grid (all but prm).
bool isGridPlanner(PlannerKind p);

/// The snake_case name of a value, as written in scenario files, flags, logs and reports.
std::string_view toString(PlannerKind v);
/// See toString(PlannerKind).
std::string_view toString(SplineConstruction v);
/// See toString(PlannerKind).
std::string_view toString(RescalingMode v);
/// See toString(PlannerKind).
std::string_view toString(SensingMode v);
/// See toString(PlannerKind).
std::string_view toString(MembershipMode v);
/// See toString(PlannerKind).
std::string_view toString(DiscoveryMode v);
/// See toString(PlannerKind).
std::string_view toString(TransportKind v);

/// The value named `text` (exact snake_case name), or nullopt; the caller names the field in
/// its error. Defined for PlannerKind, SplineConstruction, RescalingMode,
/// SensingMode, MembershipMode, DiscoveryMode and
/// TransportKind.
template <typename E>
std::optional<E> parse(std::string_view text);

/// Every name of E for messages: "a, b or c".
template <typename E>
std::string choices();

}  // namespace swarm::config
