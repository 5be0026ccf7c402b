#include "swarm/config/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "swarm/core/random.h"
#include "swarm/maps/maps.h"

namespace swarm::config {
namespace {

class Reader;
struct MapContext;
void readObstacle(Reader r, std::vector<env::Shape>& out, MapContext* maps);

/// Reads one YAML mapping, remembering which keys were used so unknown ones are reported.
class Reader {
 public:
  Reader(const YAML::Node& node, std::string path, const std::string& origin)
      : node_(node), path_(std::move(path)), origin_(origin) {
    if (!node_.IsMap()) fail(path_, "must be a mapping", "");
  }

  [[noreturn]] void fail(const std::string& field, const std::string& problem,
                         const std::string& value) const {
    std::string msg = origin_ + ": " + field + ": " + problem;
    if (!value.empty()) msg += " (" + value + ")";
    throw ScenarioError(msg);
  }
  std::string field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YAML::Node node(const std::string& key) {
    used_.insert(key);
    const YAML::Node n = node_[key];
    if (!n) fail(field(key), "missing", "");
    return n;
  }
  template <typename T>
  T get(const std::string& key) {
    const YAML::Node n = node(key);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(field(key), "wrong type", YAML::Dump(n));
    }
  }
  template <typename T>
  T get(const std::string& key, T fallback) {
    return has(key) ? get<T>(key) : (used_.insert(key), fallback);
  }
  Vec3 vec3(const std::string& key) { return vec3Of(node(key), field(key)); }
  /// The node as [x, y, z] of finite numbers; `name` is its field in messages.
  Vec3 vec3Of(const YAML::Node& n, const std::string& name) const {
    if (!n.IsSequence() || n.size() != 3) fail(name, "must be [x, y, z]", YAML::Dump(n));
    Vec3 v;
    for (int i = 0; i < 3; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(name, "must be [x, y, z] numbers", YAML::Dump(n));
      }
      if (!std::isfinite(v[i])) fail(name, "must be finite", YAML::Dump(n));
    }
    return v;
  }
  /// An enumerated option: its snake_case name parsed once here; a bad name fails with
  /// `problem` (or "must be <choices>") and the value.
  template <typename E>
  E kind(const std::string& key, E fallback, const std::string& problem = "") {
    if (!has(key)) {
      used_.insert(key);
      return fallback;
    }
    const std::string text = get<std::string>(key);
    const std::optional<E> v = parse<E>(text);
    if (!v) fail(field(key), problem.empty() ? "must be " + choices<E>() : problem, text);
    return *v;
  }
  Reader child(const std::string& key) { return Reader(node(key), field(key), origin_); }
  /// Call last: any key never read is unknown.
  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!used_.count(key)) fail(field(key), "unknown key", "");
    }
  }
  const std::string& origin() const { return origin_; }
  const std::string& path() const { return path_; }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string& origin_;
  std::set<std::string> used_;
};

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string str(const Vec3& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

[[noreturn]] void fail(const Scenario& s, const std::string& field, const std::string& problem,
                       const std::string& value) {
  throw ScenarioError(s.source_path + ": " + field + ": " + problem +
                      (value.empty() ? "" : " (" + value + ")"));
}

void requirePositive(const Scenario& s, const std::string& field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) fail(s, field, "must be positive", str(v));
}

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

/// What reading a map obstacle needs from the rest of the scenario, and the cell grids read,
/// kept until the vehicles' starts and goals are checked against their free space.
struct MapContext {
  std::string base_dir;  ///< relative map files are read from the scenario's directory
  Bounds bounds;         ///< the planning bounds grown by reach_m: the cell grids' region
  double spacing_m = 0.0;
  /// Blocked space must lie closer than this to an obstacle point (d_safe + sampling margin),
  /// so the roadmap never takes a point inside it as free.
  double reach_m = 0.0;
  struct Grid {
    std::size_t obstacle;  ///< index in Scenario::obstacles
    std::string file;
    maps::CellGrid cells;
  };
  std::vector<Grid> grids;
};

std::optional<Bounds> readCrop(Reader& m) {
  if (!m.has("crop")) return std::nullopt;
  Reader c = m.child("crop");
  Bounds crop{c.vec3("min"), c.vec3("max")};
  c.finish();
  if (!((crop.max_m.array() > crop.min_m.array()).all())) {
    c.fail(c.field("max"), "must exceed min on every axis", str(crop.max_m));
  }
  return crop;
}

/// A map file as obstacle points: octomap and voxel_map through their cell grids (blocked-space
/// surface plus an interior lattice), point_cloud as its points. Map errors name the field.
env::PointCloud readMap(Reader& r, MapContext& maps, std::size_t index) {
  const char* kind = r.has("octomap")     ? "octomap"
                     : r.has("voxel_map") ? "voxel_map"
                                          : "point_cloud";
  Reader m = r.child(kind);
  std::string file = m.get<std::string>("file");
  if (!file.empty() && file[0] != '/') file = maps.base_dir + "/" + file;
  const std::optional<Bounds> crop = readCrop(m);
  try {
    if (std::string(kind) == "point_cloud") {
      m.finish();
      std::vector<Vec3> pts =
          maps::parsePointCloud(maps::readMapFile(file), file, maps::cloudFormatOf(file));
      if (crop) {
        pts.erase(std::remove_if(pts.begin(), pts.end(),
                                 [&](const Vec3& p) { return !crop->contains(p); }),
                  pts.end());
      }
      return env::PointCloud{std::move(pts)};
    }
    std::optional<maps::CellGrid> grid;
    if (std::string(kind) == "octomap") {
      maps::OctomapOptions o;
      o.occupancy_threshold = m.get<double>("occupancy_threshold", o.occupancy_threshold);
      const std::string unknown = m.get<std::string>("unknown", "occupied");
      if (unknown != "occupied" && unknown != "free") {
        m.fail(m.field("unknown"), "must be occupied or free", unknown);
      }
      o.unknown = unknown == "free" ? maps::UnknownSpace::kFree : maps::UnknownSpace::kOccupied;
      m.finish();
      if (!(o.occupancy_threshold > 0.0 && o.occupancy_threshold < 1.0)) {
        m.fail(m.field("occupancy_threshold"), "must lie in (0, 1)", str(o.occupancy_threshold));
      }
      grid.emplace(maps::parseOctomap(maps::readMapFile(file), file, maps.bounds, o));
    } else {
      const double voxel_m = m.get<double>("voxel_size_m");
      const Vec3 origin = m.vec3("origin");
      m.finish();
      if (!(voxel_m > 0.0) || !std::isfinite(voxel_m)) {
        m.fail(m.field("voxel_size_m"), "must be positive", str(voxel_m));
      }
      // Cells fine enough for the sampling margin (spacing·√2/2 ≥ cell·√3/2, checked below).
      const double per_voxel = std::ceil(voxel_m * std::sqrt(1.5) / maps.spacing_m);
      if (!(per_voxel <= 64.0)) {
        m.fail(
            m.field("voxel_size_m"),
            "needs more than 64 cells per voxel at obstacle_point_spacing_m " + str(maps.spacing_m),
            str(voxel_m));
      }
      grid.emplace(maps::parseVoxelMap(maps::readMapFile(file), file, maps.bounds, voxel_m, origin,
                                       static_cast<int>(std::max(1.0, per_voxel))));
    }
    // The samples cover the cells' faces only if the clearance map's sampling margin
    // (spacing·√2/2) reaches a cell's half-diagonal (cell·√3/2).
    const double min_spacing = grid->cellSize() * std::sqrt(1.5);
    if (maps.spacing_m < min_spacing) {
      m.fail("obstacle_point_spacing_m",
             "must be at least " + str(min_spacing) + " (cell size x sqrt(1.5)) for " + file,
             str(maps.spacing_m));
    }
    if (crop) grid->freeOutside(*crop);
    env::PointCloud cloud{grid->obstaclePoints(maps.reach_m)};
    maps.grids.push_back({index, file, std::move(*grid)});
    return cloud;
  } catch (const maps::MapError& e) {
    m.fail(m.field("file"), e.what(), "");
  }
}

/// Random vertical cylinders (the thesis places random obstacles; these shapes are ours), drawn
/// from their own seed.
void addRandomCylinders(Reader r, std::vector<env::Shape>& out) {
  SeededRng rng(r.get<std::uint64_t>("seed"));
  const int count = r.get<int>("count");
  const Vec3 lo = r.vec3("min");
  const Vec3 hi = r.vec3("max");
  const double r_min = r.get<double>("radius_min_m");
  const double r_max = r.get<double>("radius_max_m");
  r.finish();
  if (count < 0 || count > 100000) r.fail(r.field("count"), "must be in 0..100000", str(count));
  if (!(r_min > 0.0) || !(r_max >= r_min)) {
    r.fail(r.field("radius_min_m"), "need 0 < radius_min_m <= radius_max_m", str(r_min));
  }
  if (!((hi.array() > lo.array()).all())) r.fail(r.field("max"), "must exceed min", str(hi));
  for (int i = 0; i < count; ++i) {
    const Vec3 c(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()), lo.z());
    out.push_back(env::Cylinder{c, rng.uniform(r_min, r_max), hi.z() - lo.z()});
  }
}

void readScripted(Reader r, std::vector<ScriptedObstacle>& out) {
  ScriptedObstacle o;
  const long id = r.get<long>("id");
  if (id < 0 || id > 0xFFFFFFFFL) r.fail(r.field("id"), "must be in 0..4294967295", str(id));
  o.id = static_cast<std::uint32_t>(id);
  const std::string kind = r.get<std::string>("kind");
  if (kind != "static" && kind != "dynamic") {
    r.fail(r.field("kind"), "must be static or dynamic", kind);
  }
  o.dynamic = kind == "dynamic";
  o.appear_at_sim_s = r.get<double>("appear_at_s");
  o.vanish_at_sim_s = r.get<double>("vanish_at_s", 0.0);
  o.velocity_mps = r.has("velocity_mps") ? r.vec3("velocity_mps") : Vec3::Zero();
  if (!(o.appear_at_sim_s >= 0.0))
    r.fail(r.field("appear_at_s"), "must be >= 0", str(o.appear_at_sim_s));
  if (o.vanish_at_sim_s != 0.0 && !(o.vanish_at_sim_s > o.appear_at_sim_s)) {
    r.fail(r.field("vanish_at_s"), "must be after appear_at_s", str(o.vanish_at_sim_s));
  }
  if (!o.dynamic && o.velocity_mps != Vec3::Zero()) {
    r.fail(r.field("velocity_mps"), "a static obstacle cannot move", str(o.velocity_mps));
  }
  std::vector<env::Shape> shapes;
  Reader shape = r.child("shape");
  readObstacle(shape, shapes, nullptr);
  if (shapes.size() != 1 || std::holds_alternative<env::PointCloud>(shapes[0])) {
    r.fail(r.field("shape"), "must be one box, sphere or cylinder", "");
  }
  o.shape = shapes[0];
  r.finish();
  out.push_back(o);
}

void readObstacle(Reader r, std::vector<env::Shape>& out, MapContext* maps) {
  if (r.has("box")) {
    Reader b = r.child("box");
    env::Box box{b.vec3("min"), b.vec3("max")};
    b.finish();
    if (!((box.max_m.array() > box.min_m.array()).all())) {
      b.fail(b.field("max"), "must exceed min on every axis", str(box.max_m));
    }
    out.push_back(box);
  } else if (r.has("sphere")) {
    Reader b = r.child("sphere");
    env::Sphere s{b.vec3("center"), b.get<double>("radius_m")};
    b.finish();
    if (!(s.radius_m > 0.0)) b.fail(b.field("radius_m"), "must be positive", str(s.radius_m));
    out.push_back(s);
  } else if (r.has("cylinder")) {
    Reader b = r.child("cylinder");
    env::Cylinder c{b.vec3("base"), b.get<double>("radius_m"), b.get<double>("height_m")};
    b.finish();
    if (!(c.radius_m > 0.0)) b.fail(b.field("radius_m"), "must be positive", str(c.radius_m));
    if (!(c.height_m > 0.0)) b.fail(b.field("height_m"), "must be positive", str(c.height_m));
    out.push_back(c);
  } else if (r.has("point_cloud") || r.has("octomap") || r.has("voxel_map")) {
    if (maps == nullptr) r.fail(r.path(), "a map cannot be a scripted obstacle", "");
    out.push_back(readMap(r, *maps, out.size()));
  } else if (r.has("random_cylinders")) {
    addRandomCylinders(r.child("random_cylinders"), out);
  } else {
    r.fail(r.path(),
           "needs one of box, sphere, cylinder, point_cloud, octomap, voxel_map, random_cylinders",
           "");
  }
  r.finish();
}

Scenario parseRoot(const YAML::Node& root, const std::string& origin) {
  Scenario s;
  s.source_path = origin;
  Reader r(root, "", origin);
  s.name = r.get<std::string>("name");
  {
    Reader b = r.child("bounds");
    s.bounds.min_m = b.vec3("min");
    s.bounds.max_m = b.vec3("max");
    b.finish();
  }
  s.obstacle_point_spacing_m =
      r.get<double>("obstacle_point_spacing_m", s.obstacle_point_spacing_m);
  {
    Reader l = r.child("vehicle_limits");
    s.limits.size_m = l.get<double>("size_m");
    s.limits.v_max_mps = l.get<double>("v_max_mps");
    s.limits.a_max_mps2 = l.get<double>("a_max_mps2");
    s.limits.reaction_time_s = l.get<double>("reaction_time_s");
    l.finish();
  }
  // Maps need valid bounds, spacing and limits: check those fields before reading any file.
  if (!((s.bounds.max_m.array() > s.bounds.min_m.array()).all())) {
    fail(s, "bounds.max", "must exceed bounds.min on every axis", str(s.bounds.max_m));
  }
  requirePositive(s, "obstacle_point_spacing_m", s.obstacle_point_spacing_m);
  const double reach_m =
      env::safetyDistance(s.limits) + s.obstacle_point_spacing_m * std::sqrt(2.0) / 2.0;
  // Map content just outside the bounds is still within d_safe of a vehicle inside them.
  const double pad_m = std::isfinite(reach_m) ? std::max(reach_m, 0.0) : 0.0;
  const Bounds region{s.bounds.min_m - Vec3::Constant(pad_m),
                      s.bounds.max_m + Vec3::Constant(pad_m)};
  MapContext maps{directoryOf(origin), region, s.obstacle_point_spacing_m, reach_m, {}};
  if (r.has("obstacles")) {
    const YAML::Node list = r.node("obstacles");
    if (!list.IsSequence()) r.fail("obstacles", "must be a list", "");
    for (std::size_t i = 0; i < list.size(); ++i) {
      readObstacle(Reader(list[i], "obstacles[" + std::to_string(i) + "]", origin), s.obstacles,
                   &maps);
    }
  }
  {
    Reader m = r.child("roadmap");
    s.roadmap.seed = m.get<std::uint64_t>("seed");
    s.roadmap.samples = m.get<int>("samples");
    s.roadmap.k_neighbours = m.get<int>("k_neighbours");
    s.roadmap.max_edge_length_m = m.get<double>("max_edge_length_m");
    m.finish();
  }
  s.separation_m = r.get<double>("separation_m");
  s.planner = r.kind("planner", s.planner, "unknown planner");
  // The grid planners' occupancy grid measures every voxel against every point of a cloud: a
  // map's hundreds of thousands of points would take hours.
  if (isGridPlanner(s.planner) && !maps.grids.empty()) {
    r.fail("planner", "octomap and voxel_map obstacles need planner prm",
           std::string(toString(s.planner)));
  }
  if (r.has("grid")) {
    Reader g = r.child("grid");
    s.grid.voxel_size_m = g.get<double>("voxel_size_m", s.grid.voxel_size_m);
    g.finish();
  }
  if (r.has("trajectory")) {
    Reader t = r.child("trajectory");
    TrajectoryOptions& o = s.trajectory;
    o.spline = t.kind("spline", o.spline);
    o.duration_s = t.get<double>("duration_s", o.duration_s);
    o.rescaling = t.kind("rescaling", o.rescaling);
    o.rescale_step_s = t.get<double>("rescale_step_s", o.rescale_step_s);
    t.finish();
  }
  if (r.has("reference_knots")) {
    Reader k = r.child("reference_knots");
    s.reference.source = k.get<std::string>("source");
    s.reference.decimals = k.get<int>("decimals", s.reference.decimals);
    const YAML::Node table = k.node("vehicles");
    if (!table.IsMap()) k.fail(k.field("vehicles"), "must map vehicle ids to knot lists", "");
    Reader rows(table, k.field("vehicles"), origin);
    for (const auto& kv : table) {
      const std::string key = kv.first.as<std::string>();
      long id = 0;
      try {
        id = kv.first.as<long>();
      } catch (const YAML::Exception&) {
        rows.fail(rows.field(key), "must be a vehicle id", key);
      }
      if (id <= 0 || id > 0xFFFFFFFFL) rows.fail(rows.field(key), "must be a vehicle id", key);
      s.reference.knots.emplace_back(VehicleId(static_cast<std::uint32_t>(id)),
                                     rows.get<std::vector<double>>(key));
    }
    rows.finish();
    k.finish();
  }
  if (r.has("runtime")) {
    Reader t = r.child("runtime");
    RuntimeOptions& o = s.runtime;
    o.time_scale = t.get<double>("time_scale", o.time_scale);
    o.negotiation_window_wall_s =
        t.get<double>("negotiation_window_s", o.negotiation_window_wall_s);
    o.launch_guard_wall_s = t.get<double>("launch_guard_s", o.launch_guard_wall_s);
    o.peer_wait_wall_s = t.get<double>("peer_wait_s", o.peer_wait_wall_s);
    o.state_rate_hz = t.get<double>("state_rate_hz", o.state_rate_hz);
    o.max_delay_sim_s = t.get<double>("max_delay_s", o.max_delay_sim_s);
    o.timeout_wall_s = t.get<double>("timeout_s", o.timeout_wall_s);
    o.replan_delay_wall_s = t.get<double>("replan_delay_s", o.replan_delay_wall_s);
    o.check_period_wall_s = t.get<double>("check_period_s", o.check_period_wall_s);
    o.peer_silence_wall_s = t.get<double>("peer_silence_s", o.peer_silence_wall_s);
    t.finish();
  }
  if (r.has("network")) {
    Reader n = r.child("network");
    NetworkOptions& o = s.network;
    o.discovery = n.kind("discovery", o.discovery);
    o.initial_peers = n.get<std::vector<std::string>>("initial_peers", o.initial_peers);
    o.discovery_server = n.get<std::string>("discovery_server", o.discovery_server);
    o.domain_id = n.get<int>("domain_id", o.domain_id);
    o.transport = n.kind("transport", o.transport);
    n.finish();
  }
  if (r.has("scripted_obstacles")) {
    const YAML::Node scripted = r.node("scripted_obstacles");
    if (!scripted.IsSequence()) r.fail("scripted_obstacles", "must be a list", "");
    for (std::size_t i = 0; i < scripted.size(); ++i) {
      readScripted(Reader(scripted[i], "scripted_obstacles[" + std::to_string(i) + "]", origin),
                   s.scripted_obstacles);
    }
  }
  if (r.has("sensing")) {
    Reader n = r.child("sensing");
    s.sensing.mode = n.kind("mode", s.sensing.mode);
    s.sensing.range_m = n.get<double>("range_m", s.sensing.range_m);
    n.finish();
  }
  s.membership = r.kind("membership", s.membership);
  const YAML::Node list = r.node("vehicles");
  if (!list.IsSequence()) r.fail("vehicles", "must be a list", "");
  for (std::size_t i = 0; i < list.size(); ++i) {
    Reader v(list[i], "vehicles[" + std::to_string(i) + "]", origin);
    const long id = v.get<long>("id");
    if (id < 0 || id > 0xFFFFFFFFL) v.fail(v.field("id"), "must be in 1..4294967295", str(id));
    VehicleSpec spec{
        VehicleId(static_cast<std::uint32_t>(id)), v.vec3("start"), v.vec3("goal"), {}};
    if (v.has("via")) {
      const YAML::Node via = v.node("via");
      if (!via.IsSequence()) v.fail(v.field("via"), "must be a list of [x, y, z]", "");
      for (std::size_t j = 0; j < via.size(); ++j) {
        spec.via_m.push_back(v.vec3Of(via[j], v.field("via[" + std::to_string(j) + "]")));
      }
    }
    s.vehicles.push_back(std::move(spec));
    v.finish();
  }
  r.finish();
  // Before validate(): its point-distance test would name a start deep in unknown space only by
  // the obstacle points near it, not by what the map says.
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    for (const auto& [end, p] : {std::pair<const char*, Vec3>{"start", s.vehicles[i].start_m},
                                 std::pair<const char*, Vec3>{"goal", s.vehicles[i].goal_m}}) {
      for (const MapContext::Grid& g : maps.grids) {
        if (g.cells.blockedAt(p)) {
          fail(s, "vehicles[" + std::to_string(i) + "]." + end,
               "in occupied or unknown space of obstacles entry " + std::to_string(g.obstacle) +
                   " (" + g.file + ")",
               str(p));
        }
      }
    }
  }
  s.validate();
  return s;
}

}  // namespace

const std::vector<double>* ReferenceKnots::of(VehicleId id) const {
  for (const auto& [v, k] : knots) {
    if (v == id) return &k;
  }
  return nullptr;
}

double ReferenceKnots::cut(double value) const {
  // Cut, not rounded, as the thesis prints 10/13 as 0.769 and 2·10/13 as 1.538.
  const double scale = std::pow(10.0, decimals);
  return std::floor(value * scale + 1e-6) / scale;
}

bool ReferenceKnots::matches(VehicleId id, const std::vector<double>& ours) const {
  const std::vector<double>* printed = of(id);
  if (!printed || printed->size() != ours.size()) return false;
  const double half_step = 0.5 / std::pow(10.0, decimals);
  for (std::size_t i = 0; i < ours.size(); ++i) {
    if (std::abs(cut(ours[i]) - (*printed)[i]) > half_step) return false;
  }
  return true;
}

const VehicleSpec* Scenario::vehicle(VehicleId id) const {
  for (const VehicleSpec& v : vehicles) {
    if (v.id == id) return &v;
  }
  return nullptr;
}

double Scenario::stateRateHz() const {
  const double peers = static_cast<double>(std::max<std::size_t>(vehicles.size(), 2) - 1);
  const double floor_hz = std::min(runtime.state_rate_hz, 3.0 / runtime.peer_silence_wall_s);
  return std::max(std::min(runtime.state_rate_hz, kStateReceptionBudgetHz / peers), floor_hz);
}

void Scenario::validate() const {
  const Scenario& s = *this;
  if (name.empty()) fail(s, "name", "must not be empty", "");
  if (!((bounds.max_m.array() > bounds.min_m.array()).all())) {
    fail(s, "bounds.max", "must exceed bounds.min on every axis", str(bounds.max_m));
  }
  requirePositive(s, "obstacle_point_spacing_m", obstacle_point_spacing_m);
  requirePositive(s, "vehicle_limits.size_m", limits.size_m);
  requirePositive(s, "vehicle_limits.v_max_mps", limits.v_max_mps);
  requirePositive(s, "vehicle_limits.a_max_mps2", limits.a_max_mps2);
  if (!(limits.reaction_time_s >= 0.0) || !std::isfinite(limits.reaction_time_s)) {
    fail(s, "vehicle_limits.reaction_time_s", "must be non-negative", str(limits.reaction_time_s));
  }
  if (roadmap.samples <= 0) fail(s, "roadmap.samples", "must be positive", str(roadmap.samples));
  if (roadmap.k_neighbours <= 0) {
    fail(s, "roadmap.k_neighbours", "must be positive", str(roadmap.k_neighbours));
  }
  requirePositive(s, "roadmap.max_edge_length_m", roadmap.max_edge_length_m);
  requirePositive(s, "separation_m", separation_m);
  requirePositive(s, "grid.voxel_size_m", grid.voxel_size_m);
  requirePositive(s, "runtime.time_scale", runtime.time_scale);
  requirePositive(s, "runtime.negotiation_window_s", runtime.negotiation_window_wall_s);
  if (!(runtime.launch_guard_wall_s >= 0.0)) {
    fail(s, "runtime.launch_guard_s", "must be non-negative", str(runtime.launch_guard_wall_s));
  }
  if (!(runtime.peer_wait_wall_s >= 0.0)) {
    fail(s, "runtime.peer_wait_s", "must be non-negative", str(runtime.peer_wait_wall_s));
  }
  requirePositive(s, "runtime.state_rate_hz", runtime.state_rate_hz);
  requirePositive(s, "runtime.max_delay_s", runtime.max_delay_sim_s);
  requirePositive(s, "runtime.timeout_s", runtime.timeout_wall_s);
  requirePositive(s, "runtime.replan_delay_s", runtime.replan_delay_wall_s);
  requirePositive(s, "runtime.check_period_s", runtime.check_period_wall_s);
  if (!(runtime.peer_silence_wall_s * runtime.state_rate_hz >= 3.0)) {
    fail(s, "runtime.peer_silence_s", "must cover at least 3 state periods (1/state_rate_hz)",
         str(runtime.peer_silence_wall_s));
  }
  // It is also the DDS writers' liveliness lease, which must end well inside the participant
  // lease (120 s, dds::DdsOptions): a killed vehicle is reported lost before it is dropped.
  if (!(runtime.peer_silence_wall_s <= kMaxPeerSilence_s)) {
    fail(s, "runtime.peer_silence_s", "must be at most " + str(kMaxPeerSilence_s) + " s",
         str(runtime.peer_silence_wall_s));
  }
  if (network.discovery == DiscoveryMode::kInitialPeers && network.initial_peers.empty()) {
    fail(s, "network.initial_peers", "must list at least one peer for initial_peers", "");
  }
  if (network.domain_id < 0 || network.domain_id > 232) {
    fail(s, "network.domain_id", "must be in 0..232", str(network.domain_id));
  }
  requirePositive(s, "sensing.range_m", sensing.range_m);
  if (!(trajectory.duration_s >= 0.0) || !std::isfinite(trajectory.duration_s)) {
    fail(s, "trajectory.duration_s", "must be non-negative", str(trajectory.duration_s));
  }
  if (trajectory.duration_s > 0.0 && trajectory.spline != SplineConstruction::kThesis) {
    fail(s, "trajectory.duration_s", "applies to spline thesis only", str(trajectory.duration_s));
  }
  requirePositive(s, "trajectory.rescale_step_s", trajectory.rescale_step_s);
  for (std::size_t i = 0; i < reference.knots.size(); ++i) {
    const auto& [id, knots] = reference.knots[i];
    if (!vehicle(id)) {
      fail(s, "reference_knots.vehicles." + std::to_string(id.value()), "not a scenario vehicle",
           "");
    }
    for (std::size_t j = 0; j < knots.size(); ++j) {
      if (!std::isfinite(knots[j]) || (j > 0 && knots[j] < knots[j - 1])) {
        fail(s, "reference_knots.vehicles." + std::to_string(id.value()),
             "must be finite and non-decreasing", str(knots[j]));
      }
    }
  }
  if (reference.decimals < 0 || reference.decimals > 12) {
    fail(s, "reference_knots.decimals", "must be in 0..12", std::to_string(reference.decimals));
  }
  std::set<std::uint32_t> obstacle_ids;
  for (std::size_t i = 0; i < scripted_obstacles.size(); ++i) {
    if (!obstacle_ids.insert(scripted_obstacles[i].id).second) {
      fail(s, "scripted_obstacles[" + std::to_string(i) + "].id", "duplicate obstacle id",
           std::to_string(scripted_obstacles[i].id));
    }
  }
  if (vehicles.empty()) fail(s, "vehicles", "must list at least one vehicle", "");
  std::set<std::uint32_t> ids;
  const double r_u = env::vehicleRadius(limits);
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const VehicleSpec& v = vehicles[i];
    const std::string f = "vehicles[" + std::to_string(i) + "]";
    // Id 0 is never a member (docs/security.md, "Membership"): a listed vehicle 0 would be no
    // peer to the others, only an obstacle they avoid without negotiating with it.
    if (v.id == VehicleId(0)) fail(s, f + ".id", "must be in 1..4294967295", "0");
    if (!ids.insert(v.id.value()).second) {
      fail(s, f + ".id", "duplicate vehicle id", std::to_string(v.id.value()));
    }
    for (const auto& [name_, p] : {std::pair<const char*, Vec3>{"start", v.start_m},
                                   std::pair<const char*, Vec3>{"goal", v.goal_m}}) {
      if (!bounds.contains(p)) fail(s, f + "." + name_, "outside bounds", str(p));
      for (std::size_t k = 0; k < obstacles.size(); ++k) {
        if (env::signedDistance(obstacles[k], p) < r_u) {
          fail(s, f + "." + name_, "inside obstacles entry " + std::to_string(k), str(p));
        }
      }
    }
    for (std::size_t j = 0; j < v.via_m.size(); ++j) {
      const std::string name_ = f + ".via[" + std::to_string(j) + "]";
      const Vec3& p = v.via_m[j];
      if (!bounds.contains(p)) fail(s, name_, "outside bounds", str(p));
      const Vec3& before = j == 0 ? v.start_m : v.via_m[j - 1];
      if (!((p - before).norm() > 1e-6)) fail(s, name_, "repeats the point before it", str(p));
      for (std::size_t k = 0; k < obstacles.size(); ++k) {
        if (env::signedDistance(obstacles[k], p) < r_u) {
          fail(s, name_, "inside obstacles entry " + std::to_string(k), str(p));
        }
      }
    }
    if (!v.via_m.empty() && !((v.goal_m - v.via_m.back()).norm() > 1e-6)) {
      fail(s, f + ".goal", "repeats the last via point", str(v.goal_m));
    }
  }
}

Scenario parseScenario(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ": not valid YAML: " + e.what());
  }
  try {
    return parseRoot(root, origin);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ": " + e.what());
  }
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open scenario file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parseScenario(buf.str(), path);
}

}  // namespace swarm::config
