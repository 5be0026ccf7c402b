/// swarm_bench_splines (issue 14 item 5): the two spline constructions side by side.
///
/// For every scenario (all of configs/scenarios/*.yaml by default, loaded as the runtime loads
/// them) every vehicle is planned twice with the same World and PlanOptions that differ only in
/// `spline`: the global interpolation (m + 5 control points for waypoints t_0..t_m) and the
/// thesis's §3.2 pseudo-control points (3n − 2). The thesis column keeps the scenario's
/// trajectory.duration_s (thesis_table41: 10 s; 0 elsewhere, the shortest duration within the
/// limits). Per construction: control points and serialized bytes of the trajectory message
/// (dds::serializedSize), max deviation of the curve from the vehicle's waypoint polyline, min
/// obstacle clearance along the curve, planned duration / T* (T* = restToRestTimeBound of the
/// polyline length), start speed |C'(t0)|, curve-check midpoint insertions and failed plans.
/// JSON on stdout, a table on stderr (or on stdout alone with --table).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "swarm/cli/runtime.h"
#include "swarm/config/scenario.h"
#include "swarm/dds/wire_size.h"
#include "swarm/grid/path_utils.h"
#include "swarm/plan/pipeline.h"

namespace {

using swarm::Vec3;
using swarm::config::SplineConstruction;

/// Curve samples per knot span for the deviation and clearance figures.
constexpr int kSamplesPerSpan = 64;

/// Milliseconds of wall time since t0.
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Distance from p to the segment a–b.
double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

/// Distance from p to the polyline through `points`.
double polylineDistance(const Vec3& p, const std::vector<Vec3>& points) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    d = std::min(d, segmentDistance(p, points[i], points[i + 1]));
  return d;
}

/// One vehicle planned by one construction.
nlohmann::json measureVehicle(const swarm::plan::World& world, const swarm::config::VehicleSpec& v,
                              const swarm::plan::PlanOptions& options) {
  const swarm::plan::VehiclePlan p =
      swarm::plan::planVehicle(world, v.start_m, v.goal_m, options, v.via_m);
  nlohmann::json j = {{"vehicle", v.id.value()},
                      {"status", std::string(swarm::toString(p.status))},
                      {"waypoints", p.waypoints.size()},
                      {"densified", p.densified}};
  if (p.status != swarm::PlanStatus::kOk || !p.spline) return j;
  const swarm::spline::BSpline& c = *p.spline;
  swarm::msg::Trajectory t;
  t.vehicle = v.id;
  t.roadmap_digest = world.digest();
  t.degree = static_cast<std::uint8_t>(c.degree());
  t.control_points = c.controlPoints();
  t.knots = c.knots();
  const int samples = kSamplesPerSpan * static_cast<int>(c.knots().size() - 2 * c.degree() - 1);
  double deviation = 0.0, clearance = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= samples; ++i) {
    const Vec3 q = c.eval(c.tBegin() + c.duration() * i / samples);
    deviation = std::max(deviation, polylineDistance(q, p.waypoints));
    clearance = std::min(clearance, world.map().clearance(q));
  }
  const double length = swarm::grid::pathLength(p.waypoints);
  const double t_star =
      swarm::spline::restToRestTimeBound(length, options.fit.v_max_mps, options.fit.a_max_mps2);
  j["control_points"] = c.controlPoints().size();
  j["knots"] = c.knots().size();
  j["message_bytes"] = swarm::dds::serializedSize(t);
  j["polyline_length_m"] = length;
  j["max_deviation_m"] = deviation;
  j["min_clearance_m"] = std::isfinite(clearance) ? nlohmann::json(clearance) : nullptr;
  j["duration_s"] = c.duration();
  j["t_star_s"] = t_star;
  j["duration_over_t_star"] = c.duration() / t_star;
  j["start_speed_mps"] = c.derivative(c.tBegin(), 1).norm();
  return j;
}

/// Aggregates of one construction over a scenario's vehicles.
nlohmann::json summarize(const nlohmann::json& vehicles, double plan_ms) {
  int ok = 0, densified = 0, densified_vehicles = 0;
  double cps = 0.0, bytes = 0.0, dev = 0.0, ratio_sum = 0.0, ratio_max = 0.0, v0 = 0.0;
  double clearance = std::numeric_limits<double>::infinity();
  nlohmann::json failed = nlohmann::json::array();
  for (const auto& v : vehicles) {
    densified += v["densified"].get<int>();
    densified_vehicles += v["densified"].get<int>() > 0;
    if (v["status"] != "ok") {
      failed.push_back({{"vehicle", v["vehicle"]}, {"status", v["status"]}});
      continue;
    }
    ++ok;
    cps += v["control_points"].get<double>();
    bytes += v["message_bytes"].get<double>();
    dev = std::max(dev, v["max_deviation_m"].get<double>());
    if (!v["min_clearance_m"].is_null())
      clearance = std::min(clearance, v["min_clearance_m"].get<double>());
    ratio_sum += v["duration_over_t_star"].get<double>();
    ratio_max = std::max(ratio_max, v["duration_over_t_star"].get<double>());
    v0 = std::max(v0, v["start_speed_mps"].get<double>());
  }
  const double n = std::max(ok, 1);
  return {{"planned", ok},
          {"failed", failed},
          {"densified_midpoints", densified},
          {"vehicles_densified", densified_vehicles},
          {"control_points_mean", cps / n},
          {"message_bytes_mean", bytes / n},
          {"max_deviation_m", dev},
          {"min_clearance_m", std::isfinite(clearance) ? nlohmann::json(clearance) : nullptr},
          {"duration_over_t_star_mean", ratio_sum / n},
          {"duration_over_t_star_max", ratio_max},
          {"start_speed_max_mps", v0},
          {"plan_ms", plan_ms}};
}

/// Both constructions on one scenario file.
nlohmann::json benchScenario(const std::string& path) {
  const swarm::config::Scenario sc = swarm::config::loadScenario(path);
  auto t0 = std::chrono::steady_clock::now();
  const swarm::plan::World world(sc);
  const double world_ms = msSince(t0);
  nlohmann::json out = {{"scenario", sc.name},
                        {"planner", std::string(swarm::config::toString(sc.planner))},
                        {"vehicles", sc.vehicles.size()},
                        {"safety_distance_m", world.safetyDistance()},
                        {"world_ms", world_ms}};
  for (const SplineConstruction construction :
       {SplineConstruction::kInterpolation, SplineConstruction::kThesis}) {
    swarm::plan::PlanOptions options = swarm::plan::planOptionsFor(sc);
    options.spline = construction;
    nlohmann::json vehicles = nlohmann::json::array();
    t0 = std::chrono::steady_clock::now();
    for (const auto& v : sc.vehicles) vehicles.push_back(measureVehicle(world, v, options));
    const std::string key(swarm::config::toString(construction));
    out[key] = summarize(vehicles, msSince(t0));
    out[key]["per_vehicle"] = vehicles;
  }
  const nlohmann::json& a = out["interpolation"];
  const nlohmann::json& b = out["thesis"];
  const auto ratio = [&](const char* field) {
    const double den = a[field].get<double>();
    return den > 0.0 ? nlohmann::json(b[field].get<double>() / den) : nlohmann::json(nullptr);
  };
  out["thesis_over_interpolation"] = {
      {"duration_over_t_star_mean", ratio("duration_over_t_star_mean")},
      {"max_deviation_m", ratio("max_deviation_m")}};
  return out;
}

/// v with `decimals` decimals, "-" for null.
std::string fixed(const nlohmann::json& v, int decimals) {
  if (v.is_null()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v.get<double>());
  return buf;
}

/// The human-readable table: one row per scenario and construction.
std::string table(const nlohmann::json& scenarios) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%-26s %-6s %5s %6s %7s %8s %8s %7s %7s %6s %6s %5s %7s\n",
                "scenario", "spline", "ok", "cp", "bytes", "dev_m", "clear_m", "T/T*", "T/T*mx",
                "v0", "dens", "fail", "ms");
  s << line;
  for (const auto& sc : scenarios) {
    for (const char* key : {"interpolation", "thesis"}) {
      const auto& c = sc[key];
      std::snprintf(
          line, sizeof line, "%-26s %-6s %2d/%-2d %6s %7s %8s %8s %7s %7s %6s %6d %5zu %7s\n",
          sc["scenario"].get<std::string>().c_str(),
          key == std::string("thesis") ? "thesis" : "interp", c["planned"].get<int>(),
          sc["vehicles"].get<int>(), fixed(c["control_points_mean"], 1).c_str(),
          fixed(c["message_bytes_mean"], 0).c_str(), fixed(c["max_deviation_m"], 3).c_str(),
          fixed(c["min_clearance_m"], 3).c_str(), fixed(c["duration_over_t_star_mean"], 3).c_str(),
          fixed(c["duration_over_t_star_max"], 3).c_str(),
          fixed(c["start_speed_max_mps"], 2).c_str(), c["densified_midpoints"].get<int>(),
          c["failed"].size(), fixed(c["plan_ms"], 0).c_str());
      s << line;
    }
    const auto& r = sc["thesis_over_interpolation"];
    s << "  thesis/interpolation: T/T* " << fixed(r["duration_over_t_star_mean"], 3)
      << ", max deviation " << fixed(r["max_deviation_m"], 3) << "; d_safe "
      << fixed(sc["safety_distance_m"], 3) << " m, world " << fixed(sc["world_ms"], 0) << " ms\n";
  }
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm_bench_splines: interpolation and thesis §3.2 splines on every scenario"};
  std::vector<std::string> names;
  std::string scenario_dir = "configs/scenarios";
  bool table_only = false;
  app.add_option("--scenarios", names, "scenario names in --scenario-dir (default: all *.yaml)");
  app.add_option("--scenario-dir", scenario_dir, "directory of the scenario files");
  app.add_flag("--table", table_only, "print only the table, on stdout");
  CLI11_PARSE(app, argc, argv);
  return swarm::cli::runGuarded("swarm_bench_splines", [&]() -> int {
    if (names.empty()) {
      if (!std::filesystem::is_directory(scenario_dir))
        throw std::invalid_argument("--scenario-dir " + scenario_dir + " is not a directory");
      for (const auto& e : std::filesystem::directory_iterator(scenario_dir))
        if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
      std::sort(names.begin(), names.end());
    }
    const auto t0 = std::chrono::steady_clock::now();
    nlohmann::json scenarios = nlohmann::json::array();
    for (const std::string& name : names) {
      scenarios.push_back(benchScenario(scenario_dir + "/" + name + ".yaml"));
      if (!table_only) std::cerr << "swarm_bench_splines: " << name << " done" << std::endl;
    }
    const nlohmann::json out = {
        {"bytes", "dds::serializedSize of the msg::Trajectory (CDR payload with encapsulation)"},
        {"samples_per_span", kSamplesPerSpan},
        {"total_ms", msSince(t0)},
        {"scenarios", scenarios}};
    if (table_only) {
      std::cout << table(scenarios);
    } else {
      std::cout << out.dump(2) << std::endl;
      std::cerr << table(scenarios);
    }
    return 0;
  });
}
