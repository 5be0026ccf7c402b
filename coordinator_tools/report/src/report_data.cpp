#include "swarm/report/report_data.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarm/spline/bspline.h"

namespace swarm::report {
namespace {

nlohmann::json toJson(const Vec3& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }

/// x, y, z sampled against simulated time: {"t": [...], "p": [[x,y,z], ...]}.
nlohmann::json sampleRevision(const TrajectoryRevision& rev, int samples) {
  const spline::BSpline curve(rev.degree, rev.control_points, rev.knots);
  nlohmann::json t = nlohmann::json::array();
  nlohmann::json p = nlohmann::json::array();
  const int n = std::max(samples, 2);
  for (int i = 0; i < n; ++i) {
    const double u = curve.tBegin() + curve.duration() * i / (n - 1);
    t.push_back(u);
    p.push_back(toJson(curve.eval(u)));
  }
  return {{"revision", rev.revision},
          {"status", rev.status},
          {"knots", rev.knots},
          {"start_time_s", rev.start_time_s},
          {"time_scale", rev.time_scale},
          {"t", t},
          {"p", p}};
}

}  // namespace

std::string ReportOptions::validate() const {
  if (spline_samples < 2)
    return "spline_samples must be >= 2, got " + std::to_string(spline_samples);
  if (separation_samples < 2)
    return "separation_samples must be >= 2, got " + std::to_string(separation_samples);
  return "";
}

Vec3 flownPositionAt(const std::vector<StateSample>& s, double t) {
  if (s.empty()) return Vec3::Zero();
  if (t <= s.front().time_s) return s.front().position;
  if (t >= s.back().time_s) return s.back().position;
  auto it = std::upper_bound(s.begin(), s.end(), t,
                             [](double v, const StateSample& x) { return v < x.time_s; });
  const StateSample& b = *it;
  const StateSample& a = *(it - 1);
  const double span = b.time_s - a.time_s;
  const double w = span > 0.0 ? (t - a.time_s) / span : 1.0;
  return a.position + w * (b.position - a.position);
}

std::map<int, std::vector<StateSample>> statesByVehicle(const Recording& rec) {
  std::map<int, std::vector<StateSample>> out;
  for (const auto& s : rec.states) out[s.vehicle].push_back(s);
  for (auto& [id, v] : out)
    std::stable_sort(v.begin(), v.end(), [](const StateSample& a, const StateSample& b) {
      return a.time_s < b.time_s;
    });
  return out;
}

double minSeparationAt(const std::map<int, std::vector<StateSample>>& tracks, double t) {
  std::vector<Vec3> p;
  for (const auto& [id, s] : tracks) p.push_back(flownPositionAt(s, t));
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) best = std::min(best, (p[i] - p[j]).norm());
  return best;
}

nlohmann::json buildReportData(const Recording& rec, const ReportOptions& options) {
  const auto& h = rec.header;
  const double t0 = h["start_time_s"].get<double>();
  const auto tracks = statesByVehicle(rec);
  nlohmann::json data;
  data["scenario"] = h.value("scenario", "");
  data["source"] = rec.path;
  data["start_time_s"] = t0;
  data["time_scale"] = h["time_scale"];
  data["required_separation_m"] = h["required_separation_m"];
  data["vehicle_radius_m"] = h.value("vehicle_radius_m", 0.0);
  data["bounds"] = h["bounds"];
  data["obstacles"] = h["obstacles"];
  data["dynamic_obstacles"] = rec.obstacles;
  data["roadmap"] = h.value("roadmap", nlohmann::json{{"nodes", nlohmann::json::array()},
                                                      {"edges", nlohmann::json::array()}});
  data["report"] = rec.report ? nlohmann::json(*rec.report) : nlohmann::json(nullptr);

  double t_min = std::numeric_limits<double>::infinity();
  double t_max = -t_min;
  for (const auto& [id, s] : tracks) {
    t_min = std::min(t_min, s.front().time_s);
    t_max = std::max(t_max, s.back().time_s);
  }
  if (tracks.empty()) t_min = t_max = t0;

  nlohmann::json vehicles = nlohmann::json::array();
  for (const auto& v : h["vehicles"]) {
    const int id = v["id"].get<int>();
    nlohmann::json out{{"id", id}, {"start", v["start"]}, {"goal", v["goal"]}};
    nlohmann::json track = nlohmann::json::array();
    auto it = tracks.find(id);
    std::size_t state_count = 0;
    if (it != tracks.end()) {
      state_count = it->second.size();
      for (const auto& s : it->second)
        track.push_back({s.time_s - t0, s.position.x(), s.position.y(), s.position.z()});
    }
    out["track"] = track;
    const TrajectoryRevision* first = nullptr;
    const TrajectoryRevision* last = nullptr;
    std::size_t traj_count = 0;
    for (const auto& t : rec.trajectories) {
      if (t.vehicle != id) continue;
      ++traj_count;
      if (!first) first = &t;
      last = &t;
    }
    out["initial"] = first ? sampleRevision(*first, options.spline_samples) : nlohmann::json();
    out["final"] = last ? sampleRevision(*last, options.spline_samples) : nlohmann::json();
    out["state_messages"] = state_count;
    out["trajectory_messages"] = traj_count;
    // The report's entry when the run was summarised (a vehicle the monitor never heard has
    // none); otherwise the last phase its states showed.
    const monitor::VehicleReport* pv = nullptr;
    if (rec.report) {
      const auto entry = rec.report->per_vehicle.find(VehicleId(static_cast<std::uint32_t>(id)));
      if (entry != rec.report->per_vehicle.end()) pv = &entry->second;
    }
    out["arrival_time_s"] =
        pv && pv->arrival_time_s ? nlohmann::json(*pv->arrival_time_s) : nlohmann::json(nullptr);
    out["phase"] = pv ? pv->phase : it != tracks.end() ? it->second.back().phase : "";
    out["stretch_factor"] =
        pv && pv->timing ? nlohmann::json(pv->timing->stretch_factor) : nlohmann::json(nullptr);
    vehicles.push_back(out);
  }
  data["vehicles"] = vehicles;
  data["time_range"] = {t_min - t0, t_max - t0};

  nlohmann::json sep_t = nlohmann::json::array();
  nlohmann::json sep_d = nlohmann::json::array();
  if (tracks.size() >= 2) {
    const int n = options.separation_samples;
    for (int i = 0; i < n; ++i) {
      const double t = t_min + (t_max - t_min) * i / (n - 1);
      sep_t.push_back(t - t0);
      sep_d.push_back(minSeparationAt(tracks, t));
    }
  }
  data["separation"] = {{"t", sep_t}, {"d", sep_d}};
  return data;
}

}  // namespace swarm::report
