#include "swarm/report/foxglove_export.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "foxglove_schemas.h"
#include "swarm/env/obstacle_model.h"
#include "swarm/env/obstacle_script.h"
#include "swarm/msg/messages.h"
#include "swarm/spline/bspline.h"

namespace swarm::report {
namespace {

using nlohmann::json;

/// Frame every entity is expressed in, and the ROS-style root above it (as the ROS 2 mirror's
/// tf_static: RViz's default fixed frame is "map").
constexpr const char* kFrame = "world";
constexpr const char* kRootFrame = "map";
/// Points per planned curve in /scene/trajectories.
constexpr int kCurveSamples = 120;
/// foxglove.LinePrimitive types and foxglove.Log levels used here.
constexpr int kLineList = 2;
constexpr int kLineStrip = 0;
constexpr int kLogInfo = 2;
constexpr int kLogWarning = 3;
/// foxglove.NumericType FLOAT32 and foxglove.SceneEntityDeletion MATCHING_ID.
constexpr int kFloat32 = 7;
constexpr int kDeleteMatchingId = 0;

std::uint64_t toNs(double s) {
  return s <= 0.0 ? 0 : static_cast<std::uint64_t>(std::llround(s * 1e9));
}

json stamp(double s) {
  const std::uint64_t ns = toNs(s);
  return {{"sec", ns / 1000000000ULL}, {"nsec", ns % 1000000000ULL}};
}

json vec(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
json vec(const Vec3& p) { return vec(p.x(), p.y(), p.z()); }
json identity() { return {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}; }
json pose(const Vec3& p) { return {{"position", vec(p)}, {"orientation", identity()}}; }
json color(double r, double g, double b, double a) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}
json color(const Rgb& c, double a) { return color(c.r, c.g, c.b, a); }

json entity(double t, const std::string& id, double lifetime_s = 0.0) {
  const std::uint64_t life = toNs(lifetime_s);
  return {{"timestamp", stamp(t)},
          {"frame_id", kFrame},
          {"id", id},
          {"lifetime", {{"sec", life / 1000000000ULL}, {"nsec", life % 1000000000ULL}}},
          {"frame_locked", false},
          {"metadata", json::array()},
          {"arrows", json::array()},
          {"cubes", json::array()},
          {"spheres", json::array()},
          {"cylinders", json::array()},
          {"lines", json::array()},
          {"triangles", json::array()},
          {"texts", json::array()},
          {"models", json::array()}};
}

json line(int type, json points, json indices, json c, double thickness) {
  return {{"type", type},
          {"pose", pose(Vec3::Zero())},
          {"thickness", thickness},
          {"scale_invariant", true},
          {"points", std::move(points)},
          {"color", std::move(c)},
          {"colors", json::array()},
          {"indices", std::move(indices)}};
}

json sceneUpdate(json entities, json deletions = json::array()) {
  return {{"deletions", std::move(deletions)}, {"entities", std::move(entities)}};
}

/// Adds a solid shape's primitive to a scene entity (point clouds have their own topic).
void addShape(json& e, const env::Shape& shape, const json& c) {
  if (const auto* b = std::get_if<env::Box>(&shape)) {
    e["cubes"].push_back({{"pose", pose((b->min_m + b->max_m) / 2)},
                          {"size", vec(b->max_m - b->min_m)},
                          {"color", c}});
  } else if (const auto* s = std::get_if<env::Sphere>(&shape)) {
    const double d = 2 * s->radius_m;
    e["spheres"].push_back({{"pose", pose(s->center_m)}, {"size", vec(d, d, d)}, {"color", c}});
  } else if (const auto* y = std::get_if<env::Cylinder>(&shape)) {
    const double d = 2 * y->radius_m;
    e["cylinders"].push_back({{"pose", pose(y->base_center_m + Vec3(0, 0, y->height_m / 2))},
                              {"size", vec(d, d, y->height_m)},
                              {"bottom_scale", 1},
                              {"top_scale", 1},
                              {"color", c}});
  }
}

/// The 12 edges of the bounds box as a line list (24 points).
json boundsScene(const Recording& rec, double t) {
  const auto& b = rec.header["bounds"];
  const Vec3 mn(b["min"][0].get<double>(), b["min"][1].get<double>(), b["min"][2].get<double>());
  const Vec3 mx(b["max"][0].get<double>(), b["max"][1].get<double>(), b["max"][2].get<double>());
  const auto corner = [&](int i) {
    return vec(i & 1 ? mx.x() : mn.x(), i & 2 ? mx.y() : mn.y(), i & 4 ? mx.z() : mn.z());
  };
  json points = json::array();
  for (int i = 0; i < 8; ++i) {
    for (int axis = 1; axis <= 4; axis <<= 1) {
      if (!(i & axis)) {
        points.push_back(corner(i));
        points.push_back(corner(i | axis));
      }
    }
  }
  json e = entity(t, "bounds");
  e["lines"].push_back(line(kLineList, points, json::array(), color(0.2, 0.2, 0.2, 1.0), 1.5));
  return sceneUpdate({e});
}

json obstaclesScene(const Recording& rec, double t) {
  json e = entity(t, "obstacles");
  for (const env::Shape& s : rec.static_shapes) addShape(e, s, color(0.55, 0.55, 0.6, 0.7));
  return sceneUpdate({e});
}

/// The roadmap as one line list: the nodes once, the edges as index pairs.
json roadmapScene(const Recording& rec, double t) {
  json e = entity(t, "roadmap");
  if (rec.header.contains("roadmap")) {
    json points = json::array();
    for (const auto& n : rec.header["roadmap"]["nodes"])
      points.push_back(vec(n[0].get<double>(), n[1].get<double>(), n[2].get<double>()));
    json indices = json::array();
    for (const auto& edge : rec.header["roadmap"]["edges"]) {
      indices.push_back(edge[0]);
      indices.push_back(edge[1]);
    }
    e["lines"].push_back(line(kLineList, points, indices, color(0.3, 0.5, 0.9, 0.25), 1.0));
  }
  return sceneUpdate({e});
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 2]);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? kAlphabet[v & 63] : '=');
  }
  return out;
}

/// foxglove.PointCloud of the downsampled cloud: x, y, z as little-endian float32.
json pointCloud(const DownsampledCloud& cloud, double t) {
  std::string data;
  data.reserve(cloud.points.size() * 12);
  for (const Vec3& p : cloud.points) {
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      std::uint32_t bits = 0;
      std::memcpy(&bits, &f, sizeof(bits));
      for (int b = 0; b < 4; ++b) data.push_back(static_cast<char>((bits >> (8 * b)) & 0xFF));
    }
  }
  json fields = json::array();
  for (int k = 0; k < 3; ++k)
    fields.push_back({{"name", std::string(1, "xyz"[k])}, {"offset", 4 * k}, {"type", kFloat32}});
  return {{"timestamp", stamp(t)}, {"frame_id", kFrame}, {"pose", pose(Vec3::Zero())},
          {"point_stride", 12},    {"fields", fields},   {"data", base64(data)}};
}

json frameTransform(double t, const std::string& parent, const std::string& child, const Vec3& p) {
  return {{"timestamp", stamp(t)},
          {"parent_frame_id", parent},
          {"child_frame_id", child},
          {"translation", vec(p)},
          {"rotation", identity()}};
}

json deletion(double t, const std::string& id) {
  return {{"timestamp", stamp(t)}, {"type", kDeleteMatchingId}, {"id", id}};
}

/// An event line as a log message: its `what`, then its other fields as key=value.
json logLine(const json& event) {
  const std::string what = event.value("what", "event");
  std::string text = what;
  for (const auto& [k, v] : event.items()) {
    if (k == "type" || k == "what" || k == "recv_time_s") continue;
    text += " " + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  }
  const bool info = what == "vehicle_back";
  return {{"timestamp", stamp(event.value("recv_time_s", 0.0))},
          {"level", info ? kLogInfo : kLogWarning},
          {"message", text},
          {"name", "swarm_monitor"},
          {"file", ""},
          {"line", 0}};
}

/// The phase's number in msg::Phase (for plots), -1 for a name it does not have.
int phaseCode(const std::string& name) {
  for (int p = 0; p <= static_cast<int>(msg::Phase::kFailed); ++p)
    if (name == msg::toString(static_cast<msg::Phase>(p))) return p;
  return -1;
}

/// A foxglove.Time as JSON Schema: an object with its properties spelled out (Foxglove's schema
/// parser walks `properties` of every object and rejects an object without them).
json timeSchema() {
  return json{{"type", "object"},
              {"title", "time"},
              {"properties",
               {{"sec", {{"type", "integer"}, {"minimum", 0}}},
                {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}},
              {"required", {"sec", "nsec"}}};
}

/// JSON Schemas of this project's own plot topics (not Foxglove types).
std::string statsSchema() {
  const json number{{"type", "number"}};
  return json{{"title", "swarm.VehicleStats"},
              {"description",
               "A vehicle's flown state for plots: speed, phase and distances at its state time"},
              {"type", "object"},
              {"properties",
               {{"timestamp", timeSchema()},
                {"vehicle", {{"type", "integer"}}},
                {"phase", {{"type", "string"}}},
                {"phase_code", {{"type", "integer"}}},
                {"speed_sim_mps", number},
                {"speed_wall_mps", number},
                {"nearest_peer_m", number},
                {"nearest_obstacle_m", number}}},
              {"required",
               {"timestamp", "vehicle", "phase", "phase_code", "speed_sim_mps", "speed_wall_mps"}}}
      .dump();
}

std::string separationSchema() {
  const json number{{"type", "number"}};
  return json{{"title", "swarm.Separation"},
              {"description", "The swarm's minimum pairwise separation of flown positions"},
              {"type", "object"},
              {"properties",
               {{"timestamp", timeSchema()},
                {"min_separation_m", number},
                {"required_separation_m", number},
                {"contact_distance_m", number}}},
              {"required",
               {"timestamp", "min_separation_m", "required_separation_m", "contact_distance_m"}}}
      .dump();
}

/// One message waiting to be written in log-time order.
struct Pending {
  std::uint64_t log_ns = 0;
  std::uint64_t publish_ns = 0;
  std::uint16_t channel = 0;
  std::string data;
};

/// A header field as metadata text (strings unquoted, anything else as JSON, absent as "").
std::string text(const json& h, const char* key) {
  const auto it = h.find(key);
  if (it == h.end()) return "";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace

std::string FoxgloveExportOptions::validate() const {
  const std::string sampling_why = sampling.validate();
  if (!sampling_why.empty()) return "sampling." + sampling_why;
  const std::string mcap_why = mcap.validate();
  if (!mcap_why.empty()) return "mcap." + mcap_why;
  if (!(scripted_rate_hz > 0.0) || !std::isfinite(scripted_rate_hz))
    return "scripted_rate_hz must be positive and finite, got " + std::to_string(scripted_rate_hz);
  return "";
}

ExportCounts writeFoxgloveMcap(const Recording& rec, std::ostream& out,
                               const FoxgloveExportOptions& options) {
  const std::string why = options.validate();
  if (!why.empty()) throw std::invalid_argument("FoxgloveExportOptions: " + why);
  McapWriter w(out, "", std::string("swarm_report ") + options.git_version, options.mcap);
  namespace fs = foxglove_schemas;
  const auto scene_schema = w.addSchema("foxglove.SceneUpdate", "jsonschema", fs::kSceneUpdate);
  const auto pose_schema = w.addSchema("foxglove.PoseInFrame", "jsonschema", fs::kPoseInFrame);
  const auto cloud_schema = w.addSchema("foxglove.PointCloud", "jsonschema", fs::kPointCloud);
  const auto tf_schema = w.addSchema("foxglove.FrameTransform", "jsonschema", fs::kFrameTransform);
  const auto log_schema = w.addSchema("foxglove.Log", "jsonschema", fs::kLog);
  const auto stats_schema = w.addSchema("swarm.VehicleStats", "jsonschema", statsSchema());
  const auto sep_schema = w.addSchema("swarm.Separation", "jsonschema", separationSchema());

  std::map<std::uint16_t, std::string> topics;
  const auto channel = [&](std::uint16_t schema, const std::string& topic) {
    const auto id = w.addChannel(schema, topic, "json");
    topics[id] = topic;
    return id;
  };
  const auto ch_bounds = channel(scene_schema, "/scene/bounds");
  const auto ch_obstacles = channel(scene_schema, "/scene/obstacles");
  const auto ch_cloud = channel(cloud_schema, "/scene/point_cloud");
  const auto ch_roadmap = channel(scene_schema, "/scene/roadmap");
  const auto ch_scripted = channel(scene_schema, "/scene/obstacles/scripted");
  const auto ch_observed = channel(scene_schema, "/scene/obstacles/observed");
  const auto ch_vehicles = channel(scene_schema, "/scene/vehicles");
  const auto ch_traj = channel(scene_schema, "/scene/trajectories");
  const auto ch_tf = channel(tf_schema, "/tf");
  const auto ch_sep = channel(sep_schema, "/swarm/separation");
  const auto ch_events = channel(log_schema, "/events");
  std::map<int, std::uint16_t> pose_channel;
  std::map<int, std::uint16_t> stats_channel;
  for (int id : rec.vehicleIds()) {
    const std::string prefix = "/vehicle_" + std::to_string(id);
    pose_channel[id] = channel(pose_schema, prefix + "/pose");
    stats_channel[id] = channel(stats_schema, prefix + "/stats");
  }

  const json& h = rec.header;
  const double time_scale = h["time_scale"].get<double>();
  double t_first = h["start_time_s"].get<double>();
  double t_last = t_first;
  for (const auto& s : rec.states) {
    t_first = std::min(t_first, s.recv_time_s);
    t_last = std::max(t_last, s.recv_time_s);
  }
  for (const auto& r : rec.trajectories) t_first = std::min(t_first, r.recv_time_s);

  std::vector<Pending> pending;
  const auto put = [&](std::uint16_t ch, double log_s, double publish_s, const json& msg) {
    pending.push_back({toNs(log_s), toNs(publish_s), ch, msg.dump()});
  };

  // The scene's static layers and the root transform, once at the start.
  put(ch_bounds, t_first, t_first, boundsScene(rec, t_first));
  put(ch_obstacles, t_first, t_first, obstaclesScene(rec, t_first));
  put(ch_roadmap, t_first, t_first, roadmapScene(rec, t_first));
  const DownsampledCloud cloud = obstacleCloud(rec, options.sampling);
  if (!cloud.points.empty()) put(ch_cloud, t_first, t_first, pointCloud(cloud, t_first));
  put(ch_tf, t_first, t_first, frameTransform(t_first, kRootFrame, kFrame, Vec3::Zero()));

  // Scripted obstacles where the script puts them (ground truth from the launch epoch).
  const auto epoch = rec.launchEpoch_s();
  if (epoch) {
    const double step = 1.0 / options.scripted_rate_hz;
    for (const config::ScriptedObstacle& o : rec.scripted) {
      const std::string id = "scripted_" + std::to_string(o.id);
      const double appear = env::appearWallTime_s(o, *epoch, time_scale);
      const auto vanish = env::vanishWallTime_s(o, *epoch, time_scale);
      const double until = vanish ? std::min(*vanish, t_last) : t_last;
      for (double t = appear; t < until || t == appear; t += step) {
        const auto shape = env::scriptedShapeAt(o, *epoch, t, time_scale);
        if (!shape) break;
        json e = entity(t, id);
        addShape(e, *shape, o.dynamic ? color(0.9, 0.45, 0.1, 0.8) : color(0.6, 0.4, 0.3, 0.7));
        put(ch_scripted, t, t, sceneUpdate({e}));
        if (!o.dynamic) break;
      }
      if (vanish && *vanish <= t_last)
        put(ch_scripted, *vanish, *vanish, sceneUpdate(json::array(), {deletion(*vanish, id)}));
    }
  }

  // Obstacle messages as the monitor received them: shown for their lifetime, until withdrawn.
  for (const ObstacleObservation& ob : rec.observed) {
    const msg::Obstacle& o = ob.obstacle;
    const std::string id = "observed_" + std::to_string(o.id);
    if (o.withdrawn) {
      put(ch_observed, ob.recv_time_s, o.observed_wall_s,
          sceneUpdate(json::array(), {deletion(ob.recv_time_s, id)}));
      continue;
    }
    json e = entity(ob.recv_time_s, id, o.lifetime_wall_s);
    addShape(e, env::shapeAt(o, o.position_m), color(0.85, 0.2, 0.2, 0.6));
    put(ch_observed, ob.recv_time_s, o.observed_wall_s, sceneUpdate({e}));
  }

  for (const TrajectoryRevision& r : rec.trajectories) {
    const spline::BSpline curve(r.degree, r.control_points, r.knots);
    json points = json::array();
    for (int i = 0; i < kCurveSamples; ++i)
      points.push_back(
          vec(curve.eval(curve.tBegin() + curve.duration() * i / (kCurveSamples - 1))));
    json e = entity(r.recv_time_s, "trajectory_" + std::to_string(r.vehicle));
    e["lines"].push_back(
        line(kLineStrip, points, json::array(), color(vehicleColor(r.vehicle), 1.0), 2.0));
    put(ch_traj, r.recv_time_s, r.recv_time_s, sceneUpdate({e}));
  }

  const auto tracks = statesByVehicle(rec);
  const ObstacleDistance obstacle_distance(rec);
  const double d = 2 * h.value("vehicle_radius_m", 0.25);
  for (const StateSample& s : rec.states) {
    const std::string frame = "vehicle_" + std::to_string(s.vehicle);
    json e = entity(s.time_s, frame);
    e["spheres"].push_back({{"pose", pose(s.position)},
                            {"size", vec(d, d, d)},
                            {"color", color(vehicleColor(s.vehicle), 1.0)}});
    e["texts"].push_back({{"pose", pose(s.position + Vec3(0, 0, d))},
                          {"billboard", true},
                          {"font_size", 14},
                          {"scale_invariant", true},
                          {"color", color(0, 0, 0, 1)},
                          {"text", std::to_string(s.vehicle)}});
    put(ch_vehicles, s.recv_time_s, s.time_s, sceneUpdate({e}));
    put(pose_channel[s.vehicle], s.recv_time_s, s.time_s,
        json{{"timestamp", stamp(s.time_s)}, {"frame_id", kFrame}, {"pose", pose(s.position)}});
    put(ch_tf, s.recv_time_s, s.time_s, frameTransform(s.time_s, kFrame, frame, s.position));

    json stats{{"timestamp", stamp(s.time_s)},
               {"vehicle", s.vehicle},
               {"phase", s.phase},
               {"phase_code", phaseCode(s.phase)},
               {"speed_wall_mps", s.velocity_wall_mps.norm()},
               {"speed_sim_mps", s.velocity_wall_mps.norm() / time_scale}};
    double peer = std::numeric_limits<double>::infinity();
    for (const auto& [other, track] : tracks)
      if (other != s.vehicle)
        peer = std::min(peer, (flownPositionAt(track, s.time_s) - s.position).norm());
    if (std::isfinite(peer)) stats["nearest_peer_m"] = peer;
    const double clearance = obstacle_distance.at(s.position, s.time_s);
    if (std::isfinite(clearance)) stats["nearest_obstacle_m"] = clearance;
    put(stats_channel[s.vehicle], s.recv_time_s, s.time_s, stats);
  }

  const SeparationSeries sep = separationSeries(tracks, options.sampling.separation_samples);
  for (std::size_t i = 0; i < sep.t_wall_s.size(); ++i) {
    const double t = sep.t_wall_s[i];
    put(ch_sep, t, t,
        json{{"timestamp", stamp(t)},
             {"min_separation_m", sep.d_m[i]},
             {"required_separation_m", h["required_separation_m"].get<double>()},
             {"contact_distance_m", d}});
  }

  for (const json& ev : rec.events) {
    const double t = ev.value("recv_time_s", t_first);
    put(ch_events, t, t, logLine(ev));
  }

  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.log_ns < b.log_ns; });
  for (const Pending& p : pending) w.writeMessage(p.channel, p.log_ns, p.publish_ns, p.data);

  w.writeMetadata("swarm_run",
                  {{"scenario", text(h, "scenario")},
                   {"scenario_file", text(h, "scenario_file")},
                   {"recording", rec.path},
                   {"time_scale", fmt(time_scale)},
                   {"start_time_s", fmt(h["start_time_s"].get<double>())},
                   {"required_separation_m", fmt(h["required_separation_m"].get<double>())},
                   {"roadmap_digest", text(h, "roadmap_digest")},
                   {"vehicles", std::to_string(rec.vehicleIds().size())},
                   {"point_cloud_voxel_m", fmt(cloud.voxel_m)},
                   {"foxglove_schemas", fs::kVersion},
                   {"git_version", options.git_version}});
  w.finish();
  ExportCounts counts;
  for (const auto& [id, topic] : topics) counts.per_topic[topic] = w.messageCount(id);
  return counts;
}

}  // namespace swarm::report
