/// Issue 4 with real processes over Fast DDS: the injector publishes the scripted obstacles,
/// vehicles replan in flight, the monitor referees from ground truth.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "runtime_test_util.h"
#include "swarm/process/child_process.h"
#include "swarm/spline/bspline.h"

namespace {

using swarm::Vec3;
using swarm::process::ChildProcess;
using swarm::test::readFile;
using swarm::test::waitFor;

std::string freshDir(const std::string& name) { return swarm::test::freshDir("swarm_avoid", name); }
using swarm::spline::BSpline;

const std::string kBin = SWARM_BIN_DIR;
const std::string kScenarios = std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/";

/// Stated tolerance of the flown acceleration estimate above a_max: a velocity jump of
/// 0.05 m/s at a splice shows as 0.05 / 0.25 s (20 Hz states at time scale 5) = 0.2 m/s².
constexpr double kFlownAccelerationToleranceMps2 = 0.2;
/// Largest jump of velocity (m/s) and acceleration (m/s²) allowed across a splice joint of a
/// published curve.
constexpr double kSpliceVelocityJump = 1e-6;
constexpr double kSpliceAccelerationJump = 1e-4;
/// A path counts as unchanged when no point of the new curve is farther than this from it.
constexpr double kSamePathM = 0.05;

int launch(const std::string& scenario, const std::string& dir, int domain, double timeout_s) {
  const std::string path =
      scenario.find('/') == std::string::npos ? kScenarios + scenario : scenario;
  ChildProcess p(
      {kBin + "/swarm_launch", path, "--out", dir, "--domain", std::to_string(domain), "--plain"},
      swarm::process::ChildOptions{dir + "/launch.out", dir + "/launch.err"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto s = p.poll()) return *s;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ADD_FAILURE() << "swarm_launch did not finish within " << timeout_s << " s";
  return p.terminate(2.0);
}

/// Every vehicle's committed trajectories in the order received.
struct Flights {
  std::map<int, std::vector<nlohmann::json>> committed;
};

Flights readFlights(const std::string& dir) {
  Flights f;
  std::ifstream in(dir + "/recording.jsonl");
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    if (j.value("type", "") == "trajectory" && j.value("status", "") == "committed") {
      f.committed[j["vehicle"].get<int>()].push_back(j);
    }
  }
  return f;
}

BSpline curveOf(const nlohmann::json& t) {
  std::vector<Vec3> ctrl;
  for (const auto& p : t["control_points"]) ctrl.emplace_back(p[0], p[1], p[2]);
  return BSpline(t["degree"].get<int>(), ctrl, t["knots"].get<std::vector<double>>());
}

/// Largest distance from a point of `b` to the path of `a`.
double pathDeviation(const BSpline& a, const BSpline& b) {
  std::vector<Vec3> pa;
  for (double t = a.tBegin(); t <= a.tEnd(); t += 0.02) pa.push_back(a.eval(t));
  double worst = 0.0;
  for (double t = b.tBegin(); t <= b.tEnd(); t += 0.1) {
    const Vec3 q = b.eval(t);
    double best = 1e9;
    for (const Vec3& p : pa) best = std::min(best, (p - q).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

/// Splice joints of a published curve (interior knots of multiplicity 3) and the largest jump
/// of velocity and acceleration across them.
int spliceJoints(const BSpline& c, double* v_jump, double* a_jump) {
  const std::vector<double>& U = c.knots();
  int joints = 0;
  *v_jump = *a_jump = 0.0;
  for (std::size_t i = 4; i + 6 < U.size(); ++i) {
    if (U[i] == U[i + 2] && U[i] > U[i - 1] && U[i + 3] > U[i] && U[i] > c.tBegin()) {
      ++joints;
      const double t = U[i], h = 1e-9;
      *v_jump = std::max(*v_jump, (c.derivative(t - h, 1) - c.derivative(t + h, 1)).norm());
      *a_jump = std::max(*a_jump, (c.derivative(t - h, 2) - c.derivative(t + h, 2)).norm());
    }
  }
  return joints;
}

/// What every obstacle test asserts: all arrive, nothing collides, clearance from every
/// obstacle at least the safety distance, splices smooth in the published curves and the flown
/// states.
void expectSafeWithSmoothSplices(const swarm::monitor::RunReport& r, const Flights& f, int vehicles,
                                 double a_max) {
  EXPECT_EQ(r.arrived, vehicles);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.separation_violations, 0);
  EXPECT_GE(r.min_separation_m.value(), r.required_separation_m);
  const double d_safe = r.safety_distance_m;
  EXPECT_GE(r.min_obstacle_clearance_m.value(), d_safe);
  for (const auto& [id, c] : r.obstacle_clearance_m) {
    EXPECT_GE(c.value(), d_safe) << "obstacle " << id;
  }
  for (const auto& [id, v] : r.per_vehicle) {
    EXPECT_LE(v.max_flown_acceleration_mps2.value(), a_max + kFlownAccelerationToleranceMps2)
        << "vehicle " << id.value();
  }
  for (const auto& [id, ts] : f.committed) {
    double vj = 0, aj = 0;
    spliceJoints(curveOf(ts.back()), &vj, &aj);
    EXPECT_LE(vj, kSpliceVelocityJump) << "vehicle " << id;
    EXPECT_LE(aj, kSpliceAccelerationJump) << "vehicle " << id;
  }
}

/// The thesis's second experiment (Ch. 4): a new static obstacle on vehicle 1's path; only vehicle
/// 1 replans, every vehicle applies it and the digests agree. `dir` holds a finished run.
void expectOnlyVehicleOneReplans(const std::string& dir) {
  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  const Flights f = readFlights(dir);
  expectSafeWithSmoothSplices(r, f, 5, 1.0);
  EXPECT_TRUE(r.roadmap_digests_equal);
  // Every vehicle applied the obstacle: the final digests agree and differ from the first.
  std::set<std::string> finals;
  for (const auto& [id, ts] : f.committed) finals.insert(ts.back()["roadmap_digest"]);
  EXPECT_EQ(finals.size(), 1u);
  EXPECT_NE(*finals.begin(), f.committed.at(1).front()["roadmap_digest"].get<std::string>());
  // Vehicle 1 changed its path around the obstacle; the others kept theirs.
  const BSpline v1_before = curveOf(f.committed.at(1).front());
  const BSpline v1_after = curveOf(f.committed.at(1).back());
  EXPECT_GT(pathDeviation(v1_before, v1_after), 0.3);
  double vj = 0, aj = 0;
  EXPECT_GE(spliceJoints(v1_after, &vj, &aj), 1);
  for (int id = 2; id <= 5; ++id) {
    EXPECT_LT(
        pathDeviation(curveOf(f.committed.at(id).front()), curveOf(f.committed.at(id).back())),
        kSamePathM)
        << "vehicle " << id;
  }
  EXPECT_NE(readFile(dir + "/vehicle_1.log").find("roadmap detour"), std::string::npos);
}

TEST(ObstacleAvoidance, NewStaticObstacleOnlyVehicleOneReplansDigestsStayEqual) {
  const std::string dir = freshDir("new_obstacle5");
  ASSERT_EQ(launch("new_obstacle5.yaml", dir, 55, 300), 0) << readFile(dir + "/launch.err");
  expectOnlyVehicleOneReplans(dir);
}

/// The same experiment with the thesis's own spline (§3.2) and rescaling (Ch. 4 knot shift).
TEST(ObstacleAvoidance, NewStaticObstacleOnlyVehicleOneReplansWithTheThesisSpline) {
  const std::string dir = freshDir("new_obstacle5_thesis");
  std::string yaml = readFile(kScenarios + "new_obstacle5.yaml");
  const std::string planner = "planner: prm\n";
  ASSERT_NE(yaml.find(planner), std::string::npos);
  yaml.insert(yaml.find(planner) + planner.size(),
              "trajectory: {spline: thesis, rescaling: thesis}\n");
  // The thesis rescaling's 0.5 s knot steps can leave vehicle 1 relaunching a few times (3 s
  // each) before it flies; the experiment is a new obstacle on its path in flight, so the
  // obstacle appears later here (40 s instead of 20 s of simulated time, still ahead of it).
  const std::string appear = "appear_at_s: 20.0";
  ASSERT_NE(yaml.find(appear), std::string::npos);
  yaml.replace(yaml.find(appear), appear.size(), "appear_at_s: 40.0");
  const std::string scenario = dir + "/new_obstacle5_thesis.yaml";
  std::ofstream(scenario) << yaml;
  ASSERT_EQ(launch(scenario, dir, 71, 400), 0) << readFile(dir + "/launch.err");
  expectOnlyVehicleOneReplans(dir);
  EXPECT_NE(readFile(dir + "/vehicle_1.log").find("knot shift"), std::string::npos);
}

TEST(ObstacleAvoidance, NewStaticObstacleIsAvoidedByTheDynamicJpsReplanner) {
  const std::string dir = freshDir("new_obstacle5_dynamic_jps");
  ASSERT_EQ(launch("new_obstacle5_dynamic_jps.yaml", dir, 74, 300), 0)
      << readFile(dir + "/launch.err");
  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  const Flights f = readFlights(dir);
  expectSafeWithSmoothSplices(r, f, 5, 1.0);
  EXPECT_TRUE(r.roadmap_digests_equal);
  EXPECT_GT(pathDeviation(curveOf(f.committed.at(1).front()), curveOf(f.committed.at(1).back())),
            0.3);
  EXPECT_NE(readFile(dir + "/vehicle_1.log").find("roadmap detour"), std::string::npos);
}

TEST(ObstacleAvoidance, SensedStaticObstacleIsDetectedAndSharedByTheVehicleItself) {
  const std::string dir = freshDir("new_obstacle5_sensed");
  std::string yaml = readFile(kScenarios + "new_obstacle5.yaml");
  const std::string broadcast = "sensing: {mode: broadcast}";
  ASSERT_NE(yaml.find(broadcast), std::string::npos);
  yaml.replace(yaml.find(broadcast), broadcast.size(), "sensing: {mode: sensed, range_m: 6.0}");
  const std::string scenario = dir + "/new_obstacle5_sensed.yaml";
  std::ofstream(scenario) << yaml;
  ASSERT_EQ(launch(scenario, dir, 58, 300), 0) << readFile(dir + "/launch.err");
  EXPECT_FALSE(std::filesystem::exists(dir + "/obstacles.log")) << "no injector in sensed mode";
  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  const Flights f = readFlights(dir);
  expectSafeWithSmoothSplices(r, f, 5, 1.0);
  EXPECT_TRUE(r.roadmap_digests_equal);
  const std::string v1 = readFile(dir + "/vehicle_1.log");
  EXPECT_NE(v1.find("sensed obstacle 100"), std::string::npos);
  EXPECT_NE(v1.find("roadmap detour"), std::string::npos);
  EXPECT_GT(pathDeviation(curveOf(f.committed.at(1).front()), curveOf(f.committed.at(1).back())),
            0.3);
}

TEST(ObstacleAvoidance, CrossingDynamicObstacleIsPassedByTimeScalingAlone) {
  const std::string dir = freshDir("crossing5");
  ASSERT_EQ(launch("crossing5.yaml", dir, 56, 300), 0) << readFile(dir + "/launch.err");
  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  const Flights f = readFlights(dir);
  expectSafeWithSmoothSplices(r, f, 5, 1.0);
  EXPECT_GE(r.min_dynamic_obstacle_clearance_m.value(), r.safety_distance_m);
  int retimed = 0;
  for (const auto& [id, ts] : f.committed) {
    const BSpline first = curveOf(ts.front());
    const BSpline last = curveOf(ts.back());
    EXPECT_LT(pathDeviation(first, last), kSamePathM) << "vehicle " << id;
    retimed += last.tEnd() > first.tEnd() + 1.0;
  }
  EXPECT_GE(retimed, 1) << "the obstacle must really cross someone's path";
  std::string logs;
  for (int id = 1; id <= 5; ++id) logs += readFile(dir + "/vehicle_" + std::to_string(id) + ".log");
  EXPECT_NE(logs.find("time-scaled"), std::string::npos);
  EXPECT_EQ(logs.find("detour"), std::string::npos);
}

TEST(ObstacleAvoidance, HeadOnDynamicObstacleIsAvoidedByADetour) {
  const std::string dir = freshDir("headon_dynamic");
  ASSERT_EQ(launch("headon_dynamic.yaml", dir, 57, 300), 0) << readFile(dir + "/launch.err");
  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  const Flights f = readFlights(dir);
  expectSafeWithSmoothSplices(r, f, 2, 1.0);
  EXPECT_GE(r.min_dynamic_obstacle_clearance_m.value(), r.safety_distance_m);
  EXPECT_GT(pathDeviation(curveOf(f.committed.at(1).front()), curveOf(f.committed.at(1).back())),
            0.5);
  EXPECT_LT(pathDeviation(curveOf(f.committed.at(2).front()), curveOf(f.committed.at(2).back())),
            kSamePathM);
  EXPECT_NE(readFile(dir + "/vehicle_1.log").find("kinodynamic detour"), std::string::npos);
}

}  // namespace
