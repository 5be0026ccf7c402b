#include "swarm/config/kinds.h"

#include <array>
#include <utility>

namespace swarm::config {
namespace {

/// Names of each enum's values, in declaration order: the one table per enum that both
/// toString and parse read.
template <typename E>
struct Names;

template <>
struct Names<PlannerKind> {
  static constexpr std::array<std::pair<PlannerKind, std::string_view>, 8> kAll{{
      {PlannerKind::kPrm, "prm"},
      {PlannerKind::kAstar, "astar"},
      {PlannerKind::kJps, "jps"},
      {PlannerKind::kDynamicJps, "dynamic_jps"},
      {PlannerKind::kTdcJps, "tdc_jps"},
      {PlannerKind::kRiskDijkstra, "risk_dijkstra"},
      {PlannerKind::kRiskAstar, "risk_astar"},
      {PlannerKind::kMcts, "mcts"},
  }};
};

template <>
struct Names<SplineConstruction> {
  static constexpr std::array<std::pair<SplineConstruction, std::string_view>, 2> kAll{{
      {SplineConstruction::kInterpolation, "interpolation"},
      {SplineConstruction::kThesis, "thesis"},
  }};
};

template <>
struct Names<RescalingMode> {
  static constexpr std::array<std::pair<RescalingMode, std::string_view>, 2> kAll{{
      {RescalingMode::kFastest, "fastest"},
      {RescalingMode::kThesis, "thesis"},
  }};
};

template <>
struct Names<SensingMode> {
  static constexpr std::array<std::pair<SensingMode, std::string_view>, 2> kAll{{
      {SensingMode::kBroadcast, "broadcast"},
      {SensingMode::kSensed, "sensed"},
  }};
};

template <>
struct Names<MembershipMode> {
  static constexpr std::array<std::pair<MembershipMode, std::string_view>, 2> kAll{{
      {MembershipMode::kClosed, "closed"},
      {MembershipMode::kOpen, "open"},
  }};
};

template <>
struct Names<DiscoveryMode> {
  static constexpr std::array<std::pair<DiscoveryMode, std::string_view>, 3> kAll{{
      {DiscoveryMode::kMulticast, "multicast"},
      {DiscoveryMode::kInitialPeers, "initial_peers"},
      {DiscoveryMode::kDiscoveryServer, "discovery_server"},
  }};
};

template <>
struct Names<TransportKind> {
  static constexpr std::array<std::pair<TransportKind, std::string_view>, 2> kAll{{
      {TransportKind::kUdp, "udp"},
      {TransportKind::kBuiltin, "builtin"},
  }};
};

template <typename E>
std::string_view nameOf(E v) {
  for (const auto& [value, name] : Names<E>::kAll) {
    if (value == v) return name;
  }
  return "?";
}

}  // namespace

template <typename E>
std::optional<E> parse(std::string_view text) {
  for (const auto& [value, name] : Names<E>::kAll) {
    if (name == text) return value;
  }
  return std::nullopt;
}

template <typename E>
std::string choices() {
  const auto& all = Names<E>::kAll;
  std::string out;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) out += i + 1 == all.size() ? " or " : ", ";
    out += all[i].second;
  }
  return out;
}

template std::optional<PlannerKind> parse<PlannerKind>(std::string_view);
template std::optional<SplineConstruction> parse<SplineConstruction>(std::string_view);
template std::optional<RescalingMode> parse<RescalingMode>(std::string_view);
template std::optional<SensingMode> parse<SensingMode>(std::string_view);
template std::optional<MembershipMode> parse<MembershipMode>(std::string_view);
template std::optional<DiscoveryMode> parse<DiscoveryMode>(std::string_view);
template std::optional<TransportKind> parse<TransportKind>(std::string_view);
template std::string choices<PlannerKind>();
template std::string choices<SplineConstruction>();
template std::string choices<RescalingMode>();
template std::string choices<SensingMode>();
template std::string choices<MembershipMode>();
template std::string choices<DiscoveryMode>();
template std::string choices<TransportKind>();

std::string_view toString(PlannerKind v) { return nameOf(v); }
std::string_view toString(SplineConstruction v) { return nameOf(v); }
std::string_view toString(RescalingMode v) { return nameOf(v); }
std::string_view toString(SensingMode v) { return nameOf(v); }
std::string_view toString(MembershipMode v) { return nameOf(v); }
std::string_view toString(DiscoveryMode v) { return nameOf(v); }
std::string_view toString(TransportKind v) { return nameOf(v); }

const std::vector<PlannerKind>& knownPlanners() {
  static const std::vector<PlannerKind> kPlanners = [] {
    std::vector<PlannerKind> all;
    for (const auto& entry : Names<PlannerKind>::kAll) all.push_back(entry.first);
    return all;
  }();
  return kPlanners;
}

bool isGridPlanner(PlannerKind p) { return p != PlannerKind::kPrm; }

}  // namespace swarm::config
