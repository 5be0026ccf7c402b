#include "swarm/report/recording.h"

#include <fstream>
#include <set>
#include <sstream>

#include "swarm/spline/bspline.h"

namespace swarm::report {
namespace {

/// Raised inside the loader only, turned into a LoadResult with the line number.
struct LineError {
  std::string what;
};

const nlohmann::json& field(const nlohmann::json& j, const char* name) {
  auto it = j.find(name);
  if (it == j.end()) throw LineError{std::string("missing field '") + name + "'"};
  return *it;
}

double number(const nlohmann::json& j, const char* name) {
  const auto& v = field(j, name);
  if (!v.is_number()) throw LineError{std::string("field '") + name + "' is not a number"};
  return v.get<double>();
}

int integer(const nlohmann::json& j, const char* name) {
  const auto& v = field(j, name);
  if (!v.is_number_integer())
    throw LineError{std::string("field '") + name + "' is not an integer"};
  return v.get<int>();
}

Vec3 vec3(const nlohmann::json& v, const char* name) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw LineError{std::string("field '") + name + "' is not [x, y, z]"};
  return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

double nonNegative(const nlohmann::json& j, const char* name) {
  const double v = number(j, name);
  if (!(v >= 0.0)) throw LineError{std::string("field '") + name + "' must be >= 0"};
  return v;
}

/// A shape as the flight recorder writes it ({"box": ...}, {"sphere": ...}, {"cylinder": ...},
/// {"point_cloud": ...}).
env::Shape parseShape(const nlohmann::json& j) {
  if (!j.is_object()) throw LineError{"an obstacle shape is not an object"};
  if (j.contains("box")) {
    const auto& b = j["box"];
    return env::Box{vec3(field(b, "min"), "box.min"), vec3(field(b, "max"), "box.max")};
  }
  if (j.contains("sphere")) {
    const auto& b = j["sphere"];
    return env::Sphere{vec3(field(b, "center"), "sphere.center"), nonNegative(b, "radius_m")};
  }
  if (j.contains("cylinder")) {
    const auto& b = j["cylinder"];
    return env::Cylinder{vec3(field(b, "base"), "cylinder.base"), nonNegative(b, "radius_m"),
                         nonNegative(b, "height_m")};
  }
  if (j.contains("point_cloud")) {
    const auto& points = field(j["point_cloud"], "points");
    if (!points.is_array()) throw LineError{"field 'point_cloud.points' is not a list"};
    env::PointCloud c;
    c.points_m.reserve(points.size());
    for (const auto& p : points) c.points_m.push_back(vec3(p, "point_cloud.points"));
    return c;
  }
  throw LineError{"an obstacle shape is none of box, sphere, cylinder, point_cloud"};
}

config::ScriptedObstacle parseScripted(const nlohmann::json& j) {
  config::ScriptedObstacle o;
  const int id = integer(j, "id");
  if (id < 0) throw LineError{"a scripted obstacle id is negative"};
  o.id = static_cast<std::uint32_t>(id);
  o.shape = parseShape(field(j, "shape"));
  o.dynamic = j.value("kind", "") == "dynamic";
  o.velocity_mps = vec3(field(j, "velocity_mps"), "velocity_mps");
  o.appear_at_sim_s = number(j, "appear_at_s");
  o.vanish_at_sim_s = number(j, "vanish_at_s");
  return o;
}

ObstacleObservation parseObservation(const nlohmann::json& j) {
  ObstacleObservation out;
  out.recv_time_s = number(j, "recv_time_s");
  msg::Obstacle& o = out.obstacle;
  const int id = integer(j, "id");
  const int shape = integer(j, "shape");
  if (id < 0) throw LineError{"an obstacle id is negative"};
  if (shape < 0 || shape > 2) throw LineError{"obstacle shape must be 0, 1 or 2"};
  o.id = static_cast<std::uint32_t>(id);
  o.kind =
      j.value("kind", "") == "dynamic" ? msg::ObstacleKind::kDynamic : msg::ObstacleKind::kStatic;
  o.shape = static_cast<msg::ObstacleShape>(shape);
  o.position_m = vec3(field(j, "position"), "position");
  o.size_m = vec3(field(j, "size"), "size");
  if (j.contains("velocity")) o.velocity_mps = vec3(j["velocity"], "velocity");
  o.observed_wall_s = j.value("observed_time_s", out.recv_time_s);
  o.lifetime_wall_s = j.value("lifetime_s", 0.0);
  o.withdrawn = j.value("withdrawn", false);
  return out;
}

void checkHeader(const nlohmann::json& h) {
  if (!h.is_object() || h.value("type", "") != "header")
    throw LineError{"first line is not a header (type != \"header\")"};
  if (h.value("format", "") != "swarm-recording")
    throw LineError{"header format is not \"swarm-recording\""};
  if (integer(h, "version") != 1) throw LineError{"unsupported recording version"};
  number(h, "start_time_s");
  number(h, "time_scale");
  number(h, "required_separation_m");
  const auto& b = field(h, "bounds");
  vec3(field(b, "min"), "bounds.min");
  vec3(field(b, "max"), "bounds.max");
  if (!field(h, "vehicles").is_array()) throw LineError{"field 'vehicles' is not a list"};
  for (const auto& v : h["vehicles"]) {
    integer(v, "id");
    vec3(field(v, "start"), "start");
    vec3(field(v, "goal"), "goal");
  }
  if (!field(h, "obstacles").is_array()) throw LineError{"field 'obstacles' is not a list"};
}

TrajectoryRevision parseTrajectory(const nlohmann::json& j) {
  TrajectoryRevision t;
  t.recv_time_s = number(j, "recv_time_s");
  t.vehicle = integer(j, "vehicle");
  t.revision = integer(j, "revision");
  t.status = j.value("status", "");
  t.launch_time_s = j.value("launch_time_s", 0.0);
  t.start_time_s = number(j, "start_time_s");
  t.time_scale = number(j, "time_scale");
  t.degree = integer(j, "degree");
  if (!field(j, "control_points").is_array() || !field(j, "knots").is_array())
    throw LineError{"control_points and knots must be lists"};
  for (const auto& p : j["control_points"]) t.control_points.push_back(vec3(p, "control_points"));
  for (const auto& k : j["knots"]) {
    if (!k.is_number()) throw LineError{"a knot is not a number"};
    t.knots.push_back(k.get<double>());
  }
  if (t.time_scale <= 0.0) throw LineError{"time_scale must be positive"};
  const std::string why = spline::BSpline::validate(t.degree, t.control_points, t.knots);
  if (!why.empty()) throw LineError{"trajectory is not a valid B-spline: " + why};
  return t;
}

StateSample parseState(const nlohmann::json& j) {
  StateSample s;
  s.recv_time_s = number(j, "recv_time_s");
  s.vehicle = integer(j, "vehicle");
  s.time_s = number(j, "time_s");
  s.sim_time_s = j.value("sim_time_s", 0.0);
  s.position = vec3(field(j, "position"), "position");
  if (j.contains("velocity")) s.velocity_wall_mps = vec3(j["velocity"], "velocity");
  s.phase = j.value("phase", "");
  return s;
}

}  // namespace

std::vector<int> Recording::vehicleIds() const {
  std::set<int> ids;
  for (const auto& v : header["vehicles"]) ids.insert(v["id"].get<int>());
  return {ids.begin(), ids.end()};
}

std::optional<double> Recording::launchEpoch_s() const {
  if (report && report->launch_epoch_s) return report->launch_epoch_s;
  std::optional<double> epoch;
  for (const TrajectoryRevision& t : trajectories) {
    if (t.status != "committed" || t.launch_time_s <= 0.0) continue;
    if (!epoch || t.launch_time_s < *epoch) epoch = t.launch_time_s;
  }
  return epoch;
}

LoadResult loadRecording(const std::string& path) {
  LoadResult result;
  result.recording.path = path;
  std::ifstream in(path);
  if (!in) {
    result.error = path + ": cannot open file";
    return result;
  }
  std::string line;
  std::size_t line_no = 0;
  std::set<int> known;
  Recording& rec = result.recording;
  try {
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty() && line_no > 1) continue;
      nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded()) throw LineError{"not a JSON object"};
      if (!j.is_object()) throw LineError{"not a JSON object"};
      if (line_no == 1) {
        checkHeader(j);
        rec.header = std::move(j);
        for (const auto& o : rec.header["obstacles"]) rec.static_shapes.push_back(parseShape(o));
        if (rec.header.contains("scripted_obstacles")) {
          if (!rec.header["scripted_obstacles"].is_array())
            throw LineError{"field 'scripted_obstacles' is not a list"};
          for (const auto& o : rec.header["scripted_obstacles"])
            rec.scripted.push_back(parseScripted(o));
        }
        for (const auto& v : rec.header["vehicles"]) known.insert(v["id"].get<int>());
        continue;
      }
      const std::string type = j.value("type", "");
      if (type == "trajectory") {
        auto t = parseTrajectory(j);
        if (known.count(t.vehicle)) rec.trajectories.push_back(std::move(t));
      } else if (type == "state") {
        auto s = parseState(j);
        if (known.count(s.vehicle)) rec.states.push_back(std::move(s));
      } else if (type == "obstacle") {
        rec.observed.push_back(parseObservation(j));
        rec.obstacles.push_back(std::move(j));
      } else if (type == "event") {
        rec.events.push_back(std::move(j));
      } else if (type == "summary") {
        try {
          rec.report = field(j, "report").get<monitor::RunReport>();
        } catch (const monitor::RunReportError& e) {
          throw LineError{e.what()};
        }
      } else if (type == "header") {
        throw LineError{"a second header"};
      } else {
        throw LineError{"unknown line type '" + type + "'"};
      }
    }
  } catch (const LineError& e) {
    result.error = path + ":" + std::to_string(line_no) + ": " + e.what;
    return result;
  } catch (const nlohmann::json::exception& e) {
    result.error = path + ":" + std::to_string(line_no) + ": " + e.what();
    return result;
  }
  if (line_no == 0) {
    result.error = path + ":1: empty file (no header)";
    return result;
  }
  result.ok = true;
  return result;
}

}  // namespace swarm::report
