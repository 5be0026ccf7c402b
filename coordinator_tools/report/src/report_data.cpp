#include "swarm/report/report_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <tuple>

#include "swarm/env/clearance_map.h"
#include "swarm/env/obstacle_model.h"
#include "swarm/env/obstacle_script.h"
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

/// A solid as the flight recorder writes shapes ({"box": ...}, {"sphere": ...}, {"cylinder": ...}).
nlohmann::json solidJson(const env::Shape& shape) {
  if (const auto* b = std::get_if<env::Box>(&shape))
    return {{"box", {{"min", toJson(b->min_m)}, {"max", toJson(b->max_m)}}}};
  if (const auto* s = std::get_if<env::Sphere>(&shape))
    return {{"sphere", {{"center", toJson(s->center_m)}, {"radius_m", s->radius_m}}}};
  if (const auto* c = std::get_if<env::Cylinder>(&shape))
    return {{"cylinder",
             {{"base", toJson(c->base_center_m)},
              {"radius_m", c->radius_m},
              {"height_m", c->height_m}}}};
  return nullptr;
}

/// Obstacles that exist for a while: each observation the monitor received (from its receipt to
/// the next message of that id, its lifetime's end or the run's end; never once withdrawn) and
/// each scripted obstacle's ground truth (from its appearance to its vanishing). Times are wall
/// seconds from t0; the solid is where it is at ref_s and moves at velocity_wall_mps.
nlohmann::json timedObstacles(const Recording& rec, double t0) {
  nlohmann::json out = nlohmann::json::array();
  const double scale = rec.header["time_scale"].get<double>();
  for (std::size_t i = 0; i < rec.observed.size(); ++i) {
    const msg::Obstacle& o = rec.observed[i].obstacle;
    if (o.withdrawn) continue;
    std::optional<double> until;
    for (std::size_t j = i + 1; j < rec.observed.size() && !until; ++j)
      if (rec.observed[j].obstacle.id == o.id) until = rec.observed[j].recv_time_s;
    if (o.lifetime_wall_s > 0.0)
      until = std::min(until.value_or(std::numeric_limits<double>::infinity()),
                       o.observed_wall_s + o.lifetime_wall_s);
    out.push_back({{"source", "observed"},
                   {"id", o.id},
                   {"from_s", rec.observed[i].recv_time_s - t0},
                   {"until_s", until ? nlohmann::json(*until - t0) : nlohmann::json(nullptr)},
                   {"ref_s", o.observed_wall_s - t0},
                   {"velocity_wall_mps", toJson(o.velocity_mps * scale)},
                   {"shape", solidJson(env::shapeAt(o, o.position_m))}});
  }
  const auto epoch = rec.launchEpoch_s();
  if (!epoch) return out;
  for (const config::ScriptedObstacle& o : rec.scripted) {
    const double appear = env::appearWallTime_s(o, *epoch, scale);
    const auto vanish = env::vanishWallTime_s(o, *epoch, scale);
    const auto shape = env::scriptedShapeAt(o, *epoch, appear, scale);
    if (!shape) continue;
    out.push_back(
        {{"source", "scripted"},
         {"id", o.id},
         {"from_s", appear - t0},
         {"until_s", vanish ? nlohmann::json(*vanish - t0) : nlohmann::json(nullptr)},
         {"ref_s", appear - t0},
         {"velocity_wall_mps", toJson(o.dynamic ? Vec3(o.velocity_mps * scale) : Vec3::Zero())},
         {"shape", solidJson(*shape)}});
  }
  return out;
}

/// Spacing of the clearance map over point clouds: its sampling margin (spacing·√2/2, 7 mm) is
/// all it subtracts from the exact distance to the nearest point.
constexpr double kCloudSpacing_m = 0.01;

}  // namespace

Rgb vehicleColor(int vehicle_id) {
  // HSL to RGB with saturation 0.7 and lightness 0.45.
  const double h = std::fmod(std::fabs(vehicle_id * 137.508), 360.0) / 60.0;
  const double chroma = (1.0 - std::fabs(2 * 0.45 - 1.0)) * 0.7;
  const double x = chroma * (1.0 - std::fabs(std::fmod(h, 2.0) - 1.0));
  const double m = 0.45 - chroma / 2;
  const int sector = static_cast<int>(h) % 6;
  const double rgb[6][3] = {{chroma, x, 0}, {x, chroma, 0}, {0, chroma, x},
                            {0, x, chroma}, {x, 0, chroma}, {chroma, 0, x}};
  return {rgb[sector][0] + m, rgb[sector][1] + m, rgb[sector][2] + m};
}

std::string cssColor(const Rgb& c) {
  const auto byte = [](double v) {
    return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  char buf[8];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return buf;
}

namespace {

using Cell = std::tuple<long long, long long, long long>;

/// The occupied cells with a free face neighbour inside the cells' bounding box: what can be
/// seen from free space (the walls of a building scan whose unknown space is filled). Outside
/// the box counts as occupied, so the outer shell of a filled map is not drawn.
std::set<Cell> visibleCells(const std::set<Cell>& cells) {
  Cell lo = *cells.begin(), hi = *cells.begin();
  for (const auto& [i, j, k] : cells) {
    lo = {std::min(std::get<0>(lo), i), std::min(std::get<1>(lo), j), std::min(std::get<2>(lo), k)};
    hi = {std::max(std::get<0>(hi), i), std::max(std::get<1>(hi), j), std::max(std::get<2>(hi), k)};
  }
  const auto freeInside = [&](long long i, long long j, long long k) {
    return i >= std::get<0>(lo) && i <= std::get<0>(hi) && j >= std::get<1>(lo) &&
           j <= std::get<1>(hi) && k >= std::get<2>(lo) && k <= std::get<2>(hi) &&
           !cells.count({i, j, k});
  };
  std::set<Cell> out;
  for (const auto& [i, j, k] : cells) {
    if (freeInside(i - 1, j, k) || freeInside(i + 1, j, k) || freeInside(i, j - 1, k) ||
        freeInside(i, j + 1, k) || freeInside(i, j, k - 1) || freeInside(i, j, k + 1)) {
      out.emplace(i, j, k);
    }
  }
  return out;
}

}  // namespace

DownsampledCloud voxelDownsample(const std::vector<Vec3>& points, double voxel_m,
                                 std::size_t max_points) {
  DownsampledCloud out;
  out.input = points.size();
  out.voxel_m = voxel_m;
  if (points.empty() || !(voxel_m > 0.0)) return out;
  std::set<Cell> cells;
  while (true) {
    cells.clear();
    for (const Vec3& p : points) {
      cells.emplace(static_cast<long long>(std::floor(p.x() / out.voxel_m)),
                    static_cast<long long>(std::floor(p.y() / out.voxel_m)),
                    static_cast<long long>(std::floor(p.z() / out.voxel_m)));
    }
    std::set<Cell> visible = visibleCells(cells);
    // A solid block with no free space in its box shows whole.
    if (!visible.empty()) cells = std::move(visible);
    if (cells.size() <= std::max<std::size_t>(max_points, 1)) break;
    out.voxel_m *= 2.0;
  }
  out.points.reserve(cells.size());
  for (const auto& [i, j, k] : cells) {
    out.points.emplace_back((static_cast<double>(i) + 0.5) * out.voxel_m,
                            (static_cast<double>(j) + 0.5) * out.voxel_m,
                            (static_cast<double>(k) + 0.5) * out.voxel_m);
  }
  return out;
}

DownsampledCloud obstacleCloud(const Recording& rec, const ReportOptions& options) {
  std::vector<Vec3> all;
  for (const env::Shape& s : rec.static_shapes) {
    if (const auto* c = std::get_if<env::PointCloud>(&s))
      all.insert(all.end(), c->points_m.begin(), c->points_m.end());
  }
  return voxelDownsample(all, options.cloud_voxel_m,
                         static_cast<std::size_t>(std::max(options.cloud_max_points, 1)));
}

SeparationSeries separationSeries(const std::map<int, std::vector<StateSample>>& tracks,
                                  int samples) {
  SeparationSeries out;
  if (tracks.size() < 2 || samples < 2) return out;
  double t_min = std::numeric_limits<double>::infinity();
  double t_max = -t_min;
  for (const auto& [id, s] : tracks) {
    t_min = std::min(t_min, s.front().time_s);
    t_max = std::max(t_max, s.back().time_s);
  }
  for (int i = 0; i < samples; ++i) {
    const double t = t_min + (t_max - t_min) * i / (samples - 1);
    out.t_wall_s.push_back(t);
    out.d_m.push_back(minSeparationAt(tracks, t));
  }
  return out;
}

/// The header's point clouds in a clearance map (none: no map).
struct ObstacleDistance::Clouds {
  std::optional<env::ClearanceMap> map;
};

ObstacleDistance::ObstacleDistance(const Recording& rec)
    : rec_(rec), epoch_s_(rec.launchEpoch_s()), clouds_(std::make_unique<Clouds>()) {
  std::vector<env::Shape> clouds;
  for (const env::Shape& s : rec.static_shapes)
    if (std::holds_alternative<env::PointCloud>(s)) clouds.push_back(s);
  if (!clouds.empty()) clouds_->map.emplace(std::move(clouds), kCloudSpacing_m);
}

ObstacleDistance::~ObstacleDistance() = default;

double ObstacleDistance::at(const Vec3& p, double t_wall_s) const {
  double best = std::numeric_limits<double>::infinity();
  for (const env::Shape& s : rec_.static_shapes)
    if (!std::holds_alternative<env::PointCloud>(s))
      best = std::min(best, env::signedDistance(s, p));
  if (clouds_->map) best = std::min(best, clouds_->map->clearance(p));
  if (epoch_s_) {
    const double scale = rec_.header["time_scale"].get<double>();
    for (const config::ScriptedObstacle& o : rec_.scripted) {
      const auto shape = env::scriptedShapeAt(o, *epoch_s_, t_wall_s, scale);
      if (shape) best = std::min(best, env::signedDistance(*shape, p));
    }
  }
  return best;
}

std::string ReportOptions::validate() const {
  if (spline_samples < 2)
    return "spline_samples must be >= 2, got " + std::to_string(spline_samples);
  if (separation_samples < 2)
    return "separation_samples must be >= 2, got " + std::to_string(separation_samples);
  if (!(cloud_voxel_m > 0.0) || !std::isfinite(cloud_voxel_m))
    return "cloud_voxel_m must be positive and finite, got " + std::to_string(cloud_voxel_m);
  if (cloud_max_points < 1)
    return "cloud_max_points must be >= 1, got " + std::to_string(cloud_max_points);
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

nlohmann::json knotComparison(const Recording& rec, const config::ReferenceKnots& reference) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [id, printed] : reference.knots) {
    const TrajectoryRevision* last = nullptr;
    for (const auto& t : rec.trajectories)
      if (t.vehicle == static_cast<int>(id.value())) last = &t;
    nlohmann::json ours = nullptr;
    if (last) {
      ours = nlohmann::json::array();
      for (const double k : last->knots) ours.push_back(reference.cut(k));
    }
    rows.push_back({{"id", id.value()},
                    {"revision", last ? nlohmann::json(last->revision) : nlohmann::json(nullptr)},
                    {"ours", ours},
                    {"reference", printed},
                    {"match", last != nullptr && reference.matches(id, last->knots)}});
  }
  return {{"source", reference.source}, {"decimals", reference.decimals}, {"vehicles", rows}};
}

nlohmann::json buildReportData(const Recording& rec, const ReportOptions& options,
                               const config::ReferenceKnots* reference) {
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
  // Point clouds are drawn from their downsampled "point_cloud" below, not inlined whole.
  nlohmann::json solids = nlohmann::json::array();
  for (const auto& o : h["obstacles"])
    if (!o.contains("point_cloud")) solids.push_back(o);
  data["obstacles"] = solids;
  data["timed_obstacles"] = timedObstacles(rec, t0);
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
    nlohmann::json out{{"id", id},
                       {"start", v["start"]},
                       {"goal", v["goal"]},
                       {"color", cssColor(vehicleColor(id))}};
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
  data["reference_knots"] = reference && !reference->knots.empty() ? knotComparison(rec, *reference)
                                                                   : nlohmann::json(nullptr);
  data["time_range"] = {t_min - t0, t_max - t0};

  const SeparationSeries sep = separationSeries(tracks, options.separation_samples);
  nlohmann::json sep_t = nlohmann::json::array();
  for (const double t : sep.t_wall_s) sep_t.push_back(t - t0);
  data["separation"] = {{"t", sep_t}, {"d", sep.d_m}};
  const DownsampledCloud cloud = obstacleCloud(rec, options);
  nlohmann::json cloud_points = nlohmann::json::array();
  for (const Vec3& p : cloud.points) cloud_points.push_back(toJson(p));
  data["point_cloud"] = {
      {"voxel_m", cloud.voxel_m}, {"input_points", cloud.input}, {"points", cloud_points}};
  return data;
}

}  // namespace swarm::report
