#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "swarm/config/scenario.h"

namespace swarm::config {
namespace {

const char* kGood = R"(name: unit
bounds: {min: [0, 0, 0], max: [20, 10, 5]}
obstacles:
  - box: {min: [8, 0, 0], max: [10, 4, 5]}
  - sphere: {center: [15, 5, 2], radius_m: 1.0}
  - cylinder: {base: [4, 8, 0], radius_m: 0.5, height_m: 5}
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 1, samples: 100, k_neighbours: 8, max_edge_length_m: 4}
separation_m: 1.0
vehicles:
  - {id: 1, start: [1, 1, 2], goal: [19, 9, 2]}
  - {id: 2, start: [1, 3, 2], goal: [19, 7, 2]}
)";

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(Scenario, GoodFileLoadsWithDefaults) {
  const Scenario s = parseScenario(kGood, "unit.yaml");
  EXPECT_EQ(s.name, "unit");
  EXPECT_EQ(s.obstacles.size(), 3u);
  EXPECT_EQ(s.vehicles.size(), 2u);
  EXPECT_EQ(s.planner, config::PlannerKind::kPrm);
  EXPECT_DOUBLE_EQ(s.runtime.time_scale, 1.0);
  ASSERT_NE(s.vehicle(VehicleId(2)), nullptr);
  EXPECT_EQ(s.vehicle(VehicleId(3)), nullptr);
}

TEST(Scenario, EnumeratedOptionsAreParsedOnceIntoTheirEnums) {
  const Scenario s = parseScenario(
      replaced(
          "separation_m: 1.0",
          "separation_m: 1.0\nplanner: tdc_jps\nsensing: {mode: sensed}\n"
          "network: {discovery: initial_peers, initial_peers: [10.0.0.1], transport: builtin}"),
      "unit.yaml");
  EXPECT_EQ(s.planner, PlannerKind::kTdcJps);
  EXPECT_EQ(s.sensing.mode, SensingMode::kSensed);
  EXPECT_EQ(s.network.discovery, DiscoveryMode::kInitialPeers);
  EXPECT_EQ(s.network.transport, TransportKind::kBuiltin);
  const Scenario d = parseScenario(kGood, "unit.yaml");
  EXPECT_EQ(d.sensing.mode, SensingMode::kBroadcast);
  EXPECT_EQ(d.network.discovery, DiscoveryMode::kMulticast);
  EXPECT_EQ(d.network.transport, TransportKind::kUdp);
  EXPECT_EQ(d.membership, MembershipMode::kClosed);
  const Scenario open =
      parseScenario(replaced("separation_m: 1.0", "separation_m: 1.0\nmembership: open"), "u.yaml");
  EXPECT_EQ(open.membership, MembershipMode::kOpen);
}

TEST(Kinds, EveryNameRoundTripsAndUnknownNamesAreRejected) {
  ASSERT_EQ(knownPlanners().size(), 8u);
  for (PlannerKind p : knownPlanners()) EXPECT_EQ(parse<PlannerKind>(toString(p)), p);
  EXPECT_EQ(toString(PlannerKind::kRiskDijkstra), "risk_dijkstra");
  EXPECT_FALSE(isGridPlanner(PlannerKind::kPrm));
  EXPECT_TRUE(isGridPlanner(PlannerKind::kMcts));
  for (SensingMode m : {SensingMode::kBroadcast, SensingMode::kSensed}) {
    EXPECT_EQ(parse<SensingMode>(toString(m)), m);
  }
  for (DiscoveryMode m :
       {DiscoveryMode::kMulticast, DiscoveryMode::kInitialPeers, DiscoveryMode::kDiscoveryServer}) {
    EXPECT_EQ(parse<DiscoveryMode>(toString(m)), m);
  }
  for (TransportKind t : {TransportKind::kUdp, TransportKind::kBuiltin}) {
    EXPECT_EQ(parse<TransportKind>(toString(t)), t);
  }
  EXPECT_FALSE(parse<PlannerKind>("rrt"));
  EXPECT_FALSE(parse<PlannerKind>("JPS"));  // names are exact
  EXPECT_FALSE(parse<TransportKind>(""));
  EXPECT_EQ(choices<TransportKind>(), "udp or builtin");
  EXPECT_EQ(choices<DiscoveryMode>(), "multicast, initial_peers or discovery_server");
}

struct BadCase {
  const char* name;
  std::string yaml;
  const char* expected;  ///< regex the message must match: file, field and value
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, ErrorNamesFileFieldAndValue) {
  try {
    parseScenario(GetParam().yaml, "bad.yaml");
    FAIL() << "accepted a bad scenario";
  } catch (const ScenarioError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(GetParam().expected))) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    NamedBadInputs, BadScenario,
    ::testing::Values(
        BadCase{"unknown_key", replaced("separation_m: 1.0", "separation_m: 1.0\nspeed: 3"),
                "^bad.yaml: speed: unknown key"},
        BadCase{"unknown_nested_key", replaced("size_m: 0.3,", "size_m: 0.3, mass_kg: 2,"),
                "bad.yaml: vehicle_limits.mass_kg: unknown key"},
        BadCase{"negative_limit", replaced("v_max_mps: 1.0", "v_max_mps: -2"),
                "bad.yaml: vehicle_limits.v_max_mps: must be positive \\(-2\\)"},
        BadCase{"zero_limit", replaced("a_max_mps2: 1.0", "a_max_mps2: 0"),
                "bad.yaml: vehicle_limits.a_max_mps2: must be positive \\(0\\)"},
        BadCase{"start_outside_bounds", replaced("start: [1, 1, 2]", "start: [-1, 1, 2]"),
                "bad.yaml: vehicles\\[0\\].start: outside bounds \\(\\[-1, 1, 2\\]\\)"},
        BadCase{"goal_inside_obstacle", replaced("goal: [19, 7, 2]", "goal: [15, 5, 2]"),
                "bad.yaml: vehicles\\[1\\].goal: inside obstacles entry 1 \\(\\[15, 5, 2\\]\\)"},
        BadCase{"duplicate_id", replaced("id: 2,", "id: 1,"),
                "bad.yaml: vehicles\\[1\\].id: duplicate vehicle id \\(1\\)"},
        BadCase{"id_zero", replaced("id: 2,", "id: 0,"),
                "bad.yaml: vehicles\\[1\\].id: must be in 1..4294967295 \\(0\\)"},
        BadCase{"negative_id", replaced("id: 2,", "id: -1,"),
                "bad.yaml: vehicles\\[1\\].id: must be in 1..4294967295 \\(-1\\)"},
        BadCase{"missing_field", replaced("separation_m: 1.0\n", ""),
                "bad.yaml: separation_m: missing"},
        BadCase{"missing_nested", replaced(" reaction_time_s: 0.1", " size_m2: 1"),
                "bad.yaml: vehicle_limits.reaction_time_s: missing"},
        BadCase{"wrong_type", replaced("samples: 100", "samples: many"),
                "bad.yaml: roadmap.samples: wrong type \\(many\\)"},
        BadCase{"bad_vector", replaced("start: [1, 1, 2]", "start: [1, 1]"),
                "bad.yaml: vehicles\\[0\\].start: must be \\[x, y, z\\]"},
        BadCase{"unknown_planner", replaced("separation_m: 1.0", "separation_m: 1.0\nplanner: rrt"),
                "bad.yaml: planner: unknown planner \\(rrt\\)"},
        BadCase{"unknown_sensing_mode",
                replaced("separation_m: 1.0", "separation_m: 1.0\nsensing: {mode: radar}"),
                "bad.yaml: sensing.mode: must be broadcast or sensed \\(radar\\)"},
        BadCase{"unknown_discovery",
                replaced("separation_m: 1.0", "separation_m: 1.0\nnetwork: {discovery: mdns}"),
                "bad.yaml: network.discovery: must be multicast, initial_peers or "
                "discovery_server \\(mdns\\)"},
        BadCase{"unknown_transport",
                replaced("separation_m: 1.0", "separation_m: 1.0\nnetwork: {transport: tcp}"),
                "bad.yaml: network.transport: must be udp or builtin \\(tcp\\)"},
        BadCase{"unknown_membership",
                replaced("separation_m: 1.0", "separation_m: 1.0\nmembership: anyone"),
                "bad.yaml: membership: must be closed or open \\(anyone\\)"},
        BadCase{"unknown_spline",
                replaced("separation_m: 1.0", "separation_m: 1.0\ntrajectory: {spline: bezier}"),
                "bad.yaml: trajectory.spline: must be interpolation or thesis \\(bezier\\)"},
        BadCase{"duration_without_thesis",
                replaced("separation_m: 1.0", "separation_m: 1.0\ntrajectory: {duration_s: 10}"),
                "bad.yaml: trajectory.duration_s: applies to spline thesis only \\(10\\)"},
        BadCase{"unknown_rescaling",
                replaced("separation_m: 1.0", "separation_m: 1.0\ntrajectory: {rescaling: warp}"),
                "bad.yaml: trajectory.rescaling: must be fastest or thesis \\(warp\\)"},
        BadCase{"peer_silence_beyond_the_lease",
                replaced("separation_m: 1.0", "separation_m: 1.0\nruntime: {peer_silence_s: 90}"),
                "bad.yaml: runtime.peer_silence_s: must be at most 60 s \\(90\\)"},
        BadCase{"zero_rescale_step",
                replaced("separation_m: 1.0",
                         "separation_m: 1.0\ntrajectory: {rescaling: thesis, rescale_step_s: 0}"),
                "bad.yaml: trajectory.rescale_step_s: must be positive \\(0\\)"},
        BadCase{"via_outside_bounds",
                replaced("goal: [19, 9, 2]}", "goal: [19, 9, 2], via: [[5, 5, 2], [25, 5, 2]]}"),
                "bad.yaml: vehicles\\[0\\].via\\[1\\]: outside bounds \\(\\[25, 5, 2\\]\\)"},
        BadCase{"via_inside_obstacle",
                replaced("goal: [19, 9, 2]}", "goal: [19, 9, 2], via: [[15, 5, 2]]}"),
                "bad.yaml: vehicles\\[0\\].via\\[0\\]: inside obstacles entry 1"},
        BadCase{"via_not_a_point",
                replaced("goal: [19, 9, 2]}", "goal: [19, 9, 2], via: [[5, 5]]}"),
                "bad.yaml: vehicles\\[0\\].via\\[0\\]: must be \\[x, y, z\\]"},
        BadCase{"via_repeats_a_point",
                replaced("goal: [19, 9, 2]}", "goal: [19, 9, 2], via: [[5, 5, 2], [5, 5, 2]]}"),
                "bad.yaml: vehicles\\[0\\].via\\[1\\]: repeats the point before it"},
        BadCase{"reference_for_a_stranger",
                replaced("separation_m: 1.0",
                         "separation_m: 1.0\nreference_knots: {source: t, "
                         "vehicles: {7: [0, 1]}}"),
                "bad.yaml: reference_knots.vehicles.7: not a scenario vehicle"},
        BadCase{"reference_decreasing",
                replaced("separation_m: 1.0",
                         "separation_m: 1.0\nreference_knots: {source: t, "
                         "vehicles: {1: [0, 2, 1]}}"),
                "bad.yaml: reference_knots.vehicles.1: must be finite and non-decreasing \\(1\\)"},
        BadCase{"reference_bad_id",
                replaced("separation_m: 1.0",
                         "separation_m: 1.0\nreference_knots: {source: t, "
                         "vehicles: {one: [0, 1]}}"),
                "bad.yaml: reference_knots.vehicles.one: must be a vehicle id"},
        BadCase{"inverted_box", replaced("max: [10, 4, 5]", "max: [7, 4, 5]"),
                "bad.yaml: obstacles\\[0\\].box.max: must exceed min"},
        BadCase{"not_yaml", "name: [unclosed", "bad.yaml: not valid YAML"},
        BadCase{"not_a_mapping", "- 1\n- 2\n", "bad.yaml: .*must be a mapping"},
        BadCase{"no_vehicles", replaced("vehicles:", "vehicles: []\nunused:"),
                "bad.yaml: (vehicles: must list|unused: unknown key)"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Scenario, MissingFileIsNamed) {
  EXPECT_THROW(
      {
        try {
          loadScenario("/nonexistent/x.yaml");
        } catch (const ScenarioError& e) {
          EXPECT_STREQ(e.what(), "/nonexistent/x.yaml: cannot open scenario file");
          throw;
        }
      },
      ScenarioError);
}

TEST(Scenario, PointCloudFileIsReadRelativeToTheScenario) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/cloud.xyz") << "# scan\n5 5 1\n5.1 5 1\n";
  std::ofstream(dir + "/cloud.yaml")
      << replaced("obstacles:\n", "obstacles:\n  - point_cloud: {file: cloud.xyz}\n");
  const Scenario s = loadScenario(dir + "/cloud.yaml");
  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(std::get<env::PointCloud>(s.obstacles[0]).points_m.size(), 2u);
  std::ofstream(dir + "/broken.xyz") << "5 5\n";
  std::ofstream(dir + "/broken.yaml")
      << replaced("obstacles:\n", "obstacles:\n  - point_cloud: {file: broken.xyz}\n");
  try {
    loadScenario(dir + "/broken.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("bad point on line 1"), std::string::npos) << e.what();
  }
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* name : {"corridor5", "new_obstacle5"}) {
    const std::string path = std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/" + name + ".yaml";
    EXPECT_NO_THROW(loadScenario(path)) << path;
  }
}

/// The state beacon's rate follows the swarm's size: a small swarm keeps runtime.state_rate_hz,
/// a large one keeps each vehicle's receptions within kStateReceptionBudgetHz, and no swarm goes
/// below three periods per peer_silence_s.
TEST(Scenario, StateRateKeepsEachVehiclesReceptionsWithinTheBudget) {
  const std::string dir = std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/";
  const Scenario small = loadScenario(dir + "corridor5.yaml");
  EXPECT_DOUBLE_EQ(small.stateRateHz(), small.runtime.state_rate_hz);
  const Scenario large = loadScenario(dir + "swarm64.yaml");
  EXPECT_LT(large.stateRateHz(), large.runtime.state_rate_hz);
  EXPECT_LE(large.stateRateHz() * 63.0, kStateReceptionBudgetHz + 1e-9);
  EXPECT_GE(large.stateRateHz() * large.runtime.peer_silence_wall_s, 3.0);
  Scenario huge = large;
  while (huge.vehicles.size() < 400) huge.vehicles.push_back(huge.vehicles.back());
  EXPECT_DOUBLE_EQ(huge.stateRateHz(), 3.0 / huge.runtime.peer_silence_wall_s);
}

}  // namespace
}  // namespace swarm::config
