#include "swarm/monitor/flight_recorder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarm/agent/rejoin_policy.h"
#include "swarm/conflict/conflict.h"
#include "swarm/core/sim_clock.h"
#include "swarm/env/obstacle_model.h"
#include "swarm/msg/validate.h"

namespace swarm::monitor {
namespace {

/// Rate of the dense equivalent the report compares against (positions per simulated second).
constexpr double kDenseRateHz = 50.0;
/// The referee's clock estimate spans the whole run (wall seconds, far beyond any run).
constexpr double kWholeRunS = 1e9;
/// Bytes of one position in the dense equivalent (three doubles).
constexpr std::size_t kDensePointBytes = 24;

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

/// A finite value, or nothing (a minimum over nothing is +inf).
std::optional<double> finiteOrNone(double v) {
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

/// Median of a non-empty sample (the upper one of the middle pair for even sizes).
double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// "vehicle <id>", with the writer's GUID when the transport names it.
std::string vehicleSender(VehicleId id, const std::string& writer) {
  std::string out = "vehicle " + std::to_string(id.value());
  if (!writer.empty()) out += " (writer " + writer + ")";
  return out;
}

/// The i-th name of a list parallel to the samples, or "" when the transport names none.
const std::string& nameAt(const std::vector<std::string>& names, std::size_t i) {
  static const std::string kNone;
  return i < names.size() ? names[i] : kNone;
}

const char* statusName(msg::TrajectoryStatus s) {
  switch (s) {
    case msg::TrajectoryStatus::kNegotiating:
      return "negotiating";
    case msg::TrajectoryStatus::kCommitted:
      return "committed";
    case msg::TrajectoryStatus::kFailed:
      return "failed";
    case msg::TrajectoryStatus::kHolding:
      return "holding";
  }
  return "unknown";
}

nlohmann::json shapeJson(const env::Shape& s) {
  struct V {
    nlohmann::json operator()(const env::Box& b) const {
      return {{"box", {{"min", vec(b.min_m)}, {"max", vec(b.max_m)}}}};
    }
    nlohmann::json operator()(const env::Sphere& b) const {
      return {{"sphere", {{"center", vec(b.center_m)}, {"radius_m", b.radius_m}}}};
    }
    nlohmann::json operator()(const env::Cylinder& c) const {
      return {
          {"cylinder",
           {{"base", vec(c.base_center_m)}, {"radius_m", c.radius_m}, {"height_m", c.height_m}}}};
    }
    nlohmann::json operator()(const env::PointCloud& c) const {
      nlohmann::json pts = nlohmann::json::array();
      for (const Vec3& p : c.points_m) pts.push_back(vec(p));
      return {{"point_cloud", {{"points", pts}}}};
    }
  };
  return std::visit(V{}, s);
}

Vec3 positionAt(const std::vector<Sample>& s, double t) {
  if (t <= s.front().t_s) return s.front().p_m;
  if (t >= s.back().t_s) return s.back().p_m;
  const auto it =
      std::upper_bound(s.begin(), s.end(), t, [](double v, const Sample& x) { return v < x.t_s; });
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double u = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 1.0;
  return a.p_m + u * (b.p_m - a.p_m);
}

}  // namespace

void MonitorOptions::validate() const {
  if (!(clock_offset_tolerance_s > 0.0) || !std::isfinite(clock_offset_tolerance_s)) {
    throw std::invalid_argument("clock_offset_tolerance_s must be positive and finite (" +
                                std::to_string(clock_offset_tolerance_s) + ")");
  }
  if (clock_offset_min_states < 1) {
    throw std::invalid_argument("clock_offset_min_states must be at least 1 (" +
                                std::to_string(clock_offset_min_states) + ")");
  }
  if (!(drop_log_period_s >= 0.0) || !std::isfinite(drop_log_period_s)) {
    throw std::invalid_argument("drop_log_period_s must be >= 0 and finite (" +
                                std::to_string(drop_log_period_s) + ")");
  }
}

double minTrackSeparation(const std::vector<Sample>& a, const std::vector<Sample>& b,
                          double* at_time_s) {
  double best = std::numeric_limits<double>::infinity();
  if (a.empty() || b.empty()) return best;
  const double t0 = std::max(a.front().t_s, b.front().t_s);
  std::vector<double> times;
  for (const Sample& s : a)
    if (s.t_s >= t0) times.push_back(s.t_s);
  for (const Sample& s : b)
    if (s.t_s >= t0) times.push_back(s.t_s);
  times.push_back(t0);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  // Between consecutive sample times both tracks move linearly: the closest approach of two
  // linear motions is exact, r(u) = r0 + u·(r1 − r0), minimised at u* = clamp(−r0·d/|d|²).
  Vec3 r_prev = positionAt(a, times.front()) - positionAt(b, times.front());
  best = r_prev.norm();
  if (at_time_s) *at_time_s = times.front();
  for (std::size_t k = 1; k < times.size(); ++k) {
    const Vec3 r = positionAt(a, times[k]) - positionAt(b, times[k]);
    const Vec3 d = r - r_prev;
    const double dd = d.squaredNorm();
    const double u = dd > 0.0 ? std::clamp(-r_prev.dot(d) / dd, 0.0, 1.0) : 0.0;
    const double dist = (r_prev + u * d).norm();
    if (dist < best) {
      best = dist;
      if (at_time_s) *at_time_s = times[k - 1] + u * (times[k] - times[k - 1]);
    }
    r_prev = r;
  }
  return best;
}

FlightRecorder::FlightRecorder(const config::Scenario& scenario, plan::World& world,
                               std::ostream& out, WireSizeFn wire_size, double start_time_s,
                               const MonitorOptions& options, LogFn log)
    : scenario_(scenario),
      world_(world),
      out_(out),
      wire_size_(std::move(wire_size)),
      start_time_s_(start_time_s),
      options_(options),
      log_(std::move(log)) {
  options_.validate();
  scenario_shapes_ = world_.map().shapes().size();
  for (const config::VehicleSpec& v : scenario.vehicles) expected_.insert(v.id);
  nlohmann::json header;
  header["type"] = "header";
  header["format"] = "swarm-recording";
  header["version"] = 1;
  header["scenario"] = scenario.name;
  header["scenario_file"] = scenario.source_path;
  header["start_time_s"] = start_time_s;
  header["time_scale"] = scenario.runtime.time_scale;
  header["required_separation_m"] = scenario.separation_m;
  header["vehicle_radius_m"] = env::vehicleRadius(scenario.limits);
  header["safety_distance_m"] = world.safetyDistance();
  header["bounds"] = {{"min", vec(scenario.bounds.min_m)}, {"max", vec(scenario.bounds.max_m)}};
  nlohmann::json obstacles = nlohmann::json::array();
  for (const env::Shape& s : scenario.obstacles) obstacles.push_back(shapeJson(s));
  header["obstacles"] = obstacles;
  nlohmann::json scripted = nlohmann::json::array();
  for (const config::ScriptedObstacle& o : scenario.scripted_obstacles) {
    scripted.push_back({{"id", o.id},
                        {"kind", o.dynamic ? "dynamic" : "static"},
                        {"shape", shapeJson(o.shape)},
                        {"velocity_mps", vec(o.velocity_mps)},
                        {"appear_at_s", o.appear_at_sim_s},
                        {"vanish_at_s", o.vanish_at_sim_s}});
  }
  header["scripted_obstacles"] = scripted;
  header["sensing_mode"] = std::string(config::toString(scenario.sensing.mode));
  nlohmann::json vehicles = nlohmann::json::array();
  for (const config::VehicleSpec& v : scenario.vehicles) {
    vehicles.push_back({{"id", v.id.value()}, {"start", vec(v.start_m)}, {"goal", vec(v.goal_m)}});
  }
  header["vehicles"] = vehicles;
  header["roadmap_digest"] = world.digest();
  nlohmann::json nodes = nlohmann::json::array();
  for (const Vec3& n : world.roadmap().nodes) nodes.push_back(vec(n));
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& [a, b] : world.roadmap().edges) edges.push_back({a, b});
  header["roadmap"] = {{"nodes", nodes}, {"edges", edges}};
  out_ << header.dump() << '\n';
}

void FlightRecorder::drop(const std::string& kind, const std::string& sender,
                          std::optional<VehicleId> vehicle, const std::string& reason,
                          double now_s) {
  ++dropped_;
  ++dropped_by_kind_[kind];
  ++dropped_by_reason_[reason];
  ++dropped_by_sender_[sender];
  DropLog& l = drop_log_[sender];
  if (now_s < l.next_s) {
    ++l.suppressed;
    return;
  }
  nlohmann::json e = {
      {"type", "event"},  {"recv_time_s", now_s}, {"what", "dropped_message"}, {"kind", kind},
      {"sender", sender}, {"reason", reason},     {"suppressed", l.suppressed}};
  if (vehicle) e["vehicle"] = vehicle->value();
  out_ << e.dump() << '\n';
  if (log_) {
    log_("warn", "dropped " + kind + " from " + sender + ": " + reason +
                     (l.suppressed ? " (" + std::to_string(l.suppressed) +
                                         " more from this sender not logged)"
                                   : ""));
  }
  l.suppressed = 0;
  l.next_s = now_s + options_.drop_log_period_s;
}

void FlightRecorder::ingest(const agent::Inbox& in, double now_s) {
  undecodable_ += in.undecodable;
  for (std::size_t i = 0; i < in.trajectories.size(); ++i) {
    onTrajectory(in.trajectories[i], nameAt(in.trajectory_writers, i), now_s);
  }
  for (std::size_t i = 0; i < in.states.size(); ++i) {
    onState(in.states[i], nameAt(in.state_writers, i), in.stateReceivedWall_s(i, now_s));
  }
  for (const agent::DuplicateWriterSample& d : in.duplicate_writers) onDuplicateWriter(d, now_s);
  for (const agent::PartitionMismatchSample& m : in.partition_mismatches) {
    onPartitionMismatch(m, now_s);
  }
  for (const msg::Obstacle& o : in.obstacles) onObstacle(o, now_s);
  for (VehicleId v : in.lost_vehicles) {
    auto it = vehicles_.find(v);
    if (it != vehicles_.end()) it->second.lost = true;
    out_ << nlohmann::json{{"type", "event"},
                           {"recv_time_s", now_s},
                           {"what", "vehicle_lost"},
                           {"vehicle", v.value()}}
                .dump()
         << '\n';
  }
}

void FlightRecorder::onObstacle(const msg::Obstacle& o, double now_s) {
  const std::string why = msg::validateObstacle(o);
  if (!why.empty()) {
    ++rejected_[{"obstacle", o.id, ""}];
    drop("obstacle", "obstacle " + std::to_string(o.id), std::nullopt, why, now_s);
    return;
  }
  out_ << nlohmann::json{{"type", "obstacle"},
                         {"recv_time_s", now_s},
                         {"id", o.id},
                         {"kind", o.kind == msg::ObstacleKind::kDynamic ? "dynamic" : "static"},
                         {"shape", static_cast<int>(o.shape)},
                         {"position", vec(o.position_m)},
                         {"size", vec(o.size_m)},
                         {"velocity", vec(o.velocity_mps)},
                         {"observed_time_s", o.observed_wall_s},
                         {"lifetime_s", o.lifetime_wall_s},
                         {"withdrawn", o.withdrawn}}
              .dump()
       << '\n';
  // The same roadmap update every vehicle makes, so their digests can be checked against it.
  if (o.kind == msg::ObstacleKind::kStatic && !o.withdrawn && applied_static_.insert(o.id).second) {
    world_.applyStaticObstacle(env::shapeAt(o, o.position_m));
  }
}

void FlightRecorder::onDuplicateWriter(const agent::DuplicateWriterSample& d, double now_s) {
  ++duplicate_writer_messages_;
  auto& [bound, count] = duplicate_writers_[{d.vehicle, d.sender}];
  bound = d.bound_sender;
  ++count;
  drop(d.kind, vehicleSender(d.vehicle, d.sender), d.vehicle,
       "two writers claim vehicle " + std::to_string(d.vehicle.value()), now_s);
}

void FlightRecorder::onPartitionMismatch(const agent::PartitionMismatchSample& m, double now_s) {
  ++partition_mismatch_messages_;
  drop(m.kind, vehicleSender(m.vehicle, m.sender), m.vehicle,
       "writer in partition " + m.sender_partition + " may not speak for vehicle " +
           std::to_string(m.vehicle.value()),
       now_s);
}

void FlightRecorder::onTrajectory(const msg::Trajectory& t, const std::string& writer,
                                  double now_s) {
  const std::string why = msg::validateTrajectory(t, now_s);
  if (!why.empty()) {
    ++rejected_[{"trajectory", t.vehicle.value(), writer}];
    drop("trajectory", vehicleSender(t.vehicle, writer), t.vehicle, why, now_s);
    return;
  }
  if (!expected_.count(t.vehicle)) {
    ++unknown_vehicle_[{"trajectory", t.vehicle.value(), writer}];
    drop("trajectory", vehicleSender(t.vehicle, writer), t.vehicle, "not a scenario vehicle",
         now_s);
    return;
  }
  epoch_.observe(t);
  ++trajectory_messages_;
  const std::size_t bytes = wire_size_(t);
  trajectory_bytes_ += bytes;
  msg::Trajectory empty = t;
  empty.control_points.clear();
  empty.knots.clear();
  const double duration = t.knots.back() - t.knots.front();
  const auto dense_points = static_cast<std::size_t>(std::ceil(duration * kDenseRateHz)) + 1;
  dense_bytes_ += wire_size_(empty) + dense_points * kDensePointBytes;
  if (!first_trajectory_s_) first_trajectory_s_ = now_s;
  VehicleRecord& r = vehicles_[t.vehicle];
  ++r.trajectory_messages;
  r.last_heard_s = now_s;
  if (r.lost) {
    // Heard again: a restarted process or a healed partition.
    r.lost = false;
    out_ << nlohmann::json{{"type", "event"},
                           {"recv_time_s", now_s},
                           {"what", "vehicle_back"},
                           {"vehicle", t.vehicle.value()}}
                .dump()
         << '\n';
  }
  const bool timing_changed = !r.trajectory || r.trajectory->knots != t.knots ||
                              r.trajectory->launch_wall_s != t.launch_wall_s ||
                              r.trajectory->control_points != t.control_points;
  if (timing_changed) {
    ++r.timing_revisions;
    last_timing_change_s_ = now_s;
  }
  if (!r.first_trajectory) r.first_trajectory = t;
  if (t.status == msg::TrajectoryStatus::kCommitted) r.launch_wall_s = t.start_wall_s;
  r.trajectory = t;
  nlohmann::json cps = nlohmann::json::array();
  for (const Vec3& p : t.control_points) cps.push_back(vec(p));
  out_ << nlohmann::json{{"type", "trajectory"},
                         {"recv_time_s", now_s},
                         {"vehicle", t.vehicle.value()},
                         {"revision", t.revision},
                         {"status", statusName(t.status)},
                         {"launch_time_s", t.launch_wall_s},
                         {"start_time_s", t.start_wall_s},
                         {"time_scale", t.time_scale},
                         {"path_length_m", t.path_length_m},
                         {"roadmap_digest", t.roadmap_digest},
                         {"degree", t.degree},
                         {"control_points", cps},
                         {"knots", t.knots},
                         {"bytes", bytes}}
              .dump()
       << '\n';
}

void FlightRecorder::onState(const msg::VehicleState& s, const std::string& writer, double now_s) {
  const std::string why = msg::validateState(s);
  if (!why.empty()) {
    ++rejected_[{"state", s.vehicle.value(), writer}];
    drop("state", vehicleSender(s.vehicle, writer), s.vehicle, why, now_s);
    return;
  }
  if (!expected_.count(s.vehicle)) {
    ++unknown_vehicle_[{"state", s.vehicle.value(), writer}];
    drop("state", vehicleSender(s.vehicle, writer), s.vehicle, "not a scenario vehicle", now_s);
    return;
  }
  VehicleRecord& r = vehicles_[s.vehicle];
  ++r.state_messages;
  r.last_heard_s = now_s;
  if (!r.samples.empty() && s.sent_wall_s <= r.samples.back().t_s) return;  // reordered or repeated
  if (!r.clock) {
    agent::ClockOffsetOptions clock;
    clock.tolerance_wall_s = options_.clock_offset_tolerance_s;
    clock.min_samples = options_.clock_offset_min_states;
    clock.latency_floor_wall_s = std::min(clock.latency_floor_wall_s, clock.tolerance_wall_s / 2.0);
    clock.window_wall_s = kWholeRunS;
    r.clock.emplace(clock);
  }
  r.clock->add(s.sent_wall_s, now_s);
  if (s.phase == msg::Phase::kFlying) {
    // velocity_mps is metres per wall second (curve derivative × time scale); in simulated
    // units v = v_wall / k and Δt = Δt_wall · k, so a = |Δv_wall| / (k² Δt_wall).
    const double k = scenario_.runtime.time_scale;
    const double speed = s.velocity_mps_wall.norm() / k;
    r.max_flown_speed_mps = std::max(r.max_flown_speed_mps.value_or(speed), speed);
    if (r.last_state && r.last_state->phase == msg::Phase::kFlying) {
      const double dt_wall = s.sent_wall_s - r.last_state->sent_wall_s;
      const double a =
          (s.velocity_mps_wall - r.last_state->velocity_mps_wall).norm() / (k * k * dt_wall);
      r.max_flown_acceleration_mps2 = std::max(r.max_flown_acceleration_mps2.value_or(a), a);
    }
  }
  r.samples.push_back({s.sent_wall_s, s.position_m});
  r.last_state = s;
  if (s.phase == msg::Phase::kArrived && !r.arrival_wall_s) r.arrival_wall_s = s.sent_wall_s;
  for (const auto& [id, other] : vehicles_) {
    if (id == s.vehicle || !other.last_state) continue;
    // The other's latest state, carried to this sample's time with its velocity.
    const msg::VehicleState& o = *other.last_state;
    const Vec3 there = o.position_m + o.velocity_mps_wall * (s.sent_wall_s - o.sent_wall_s);
    live_min_separation_m_ = std::min(live_min_separation_m_, (there - s.position_m).norm());
  }
  std::vector<std::uint32_t> heard;
  for (VehicleId v : s.heard) heard.push_back(v.value());
  out_ << nlohmann::json{{"type", "state"},
                         {"recv_time_s", now_s},
                         {"vehicle", s.vehicle.value()},
                         {"time_s", s.sent_wall_s},
                         {"sim_time_s", s.flight_sim_s},
                         {"position", vec(s.position_m)},
                         {"velocity", vec(s.velocity_mps_wall)},
                         {"phase", msg::toString(s.phase)},
                         {"revision", s.revision},
                         {"heard", heard}}
              .dump()
       << '\n';
}

std::optional<VehicleId> FlightRecorder::heardOnlyByVehicles(double now_s) const {
  std::vector<std::pair<VehicleId, const std::vector<VehicleId>*>> lists;
  std::set<VehicleId> known;
  for (const auto& [id, r] : vehicles_) {
    const bool finished = r.last_state && (r.last_state->phase == msg::Phase::kArrived ||
                                           r.last_state->phase == msg::Phase::kFailed);
    const bool recent = r.last_heard_s && now_s - *r.last_heard_s <= kSilentWall_s;
    if (finished || recent) known.insert(id);
    if (recent && r.last_state) lists.emplace_back(id, &r.last_state->heard);
  }
  // The vehicles' own rule (agent/rejoin_policy.h); the monitor has no id of its own.
  const auto unheard = agent::heardOnlyByOthers(lists, known, expected_, std::nullopt);
  return unheard ? std::optional<VehicleId>(unheard->first) : std::nullopt;
}

bool FlightRecorder::allDone() const {
  for (VehicleId id : expected_) {
    auto it = vehicles_.find(id);
    if (it == vehicles_.end()) return false;
    const auto& t = it->second.trajectory;
    if (t && t->status == msg::TrajectoryStatus::kFailed) continue;
    if (!it->second.last_state) return false;
    const msg::Phase p = it->second.last_state->phase;
    if (p != msg::Phase::kArrived && p != msg::Phase::kFailed) return false;
  }
  return true;
}

Progress FlightRecorder::progress(double now_s) const {
  Progress p;
  p.min_separation_m = live_min_separation_m_;
  for (const auto& [id, r] : vehicles_) {
    Progress::Vehicle v;
    if (r.last_state) {
      v.phase = r.last_state->phase;
      v.revision = r.last_state->revision;
    }
    if (r.trajectory && r.last_state) {
      const double end = r.trajectory->knots.back();  // knots are seconds from the start
      v.progress = end > 0.0 ? std::clamp(r.last_state->flight_sim_s / end, 0.0, 1.0) : 0.0;
      if (v.phase == msg::Phase::kFlying) {
        v.eta_s = std::max(0.0, r.trajectory->start_wall_s +
                                    SimClock(r.trajectory->time_scale).toWall_s(end) - now_s);
      }
    }
    p.vehicles[id] = v;
  }
  return p;
}

FlightRecorder::Clearances FlightRecorder::clearances() const {
  Clearances c;
  for (const config::ScriptedObstacle& o : scenario_.scripted_obstacles) {
    c.scripted_m[o.id] = std::numeric_limits<double>::infinity();
  }
  const double r_u = env::vehicleRadius(scenario_.limits);
  const double k = scenario_.runtime.time_scale;
  const std::optional<double> epoch = epoch_.wallTime_s();
  for (const auto& [id, r] : vehicles_) {
    for (const Sample& x : r.samples) {
      double nearest = std::numeric_limits<double>::infinity();
      const std::vector<env::Shape>& shapes = world_.map().shapes();
      for (std::size_t i = 0; i < scenario_shapes_ && i < shapes.size(); ++i) {
        nearest = std::min(nearest, env::signedDistance(shapes[i], x.p_m));
      }
      c.static_m = std::min(c.static_m, nearest);
      if (epoch) {
        for (const config::ScriptedObstacle& o : scenario_.scripted_obstacles) {
          const auto shape = env::scriptedShapeAt(o, *epoch, x.t_s, k);
          if (!shape) continue;
          const double d = env::signedDistance(*shape, x.p_m);
          double& per = c.scripted_m[o.id];
          per = std::min(per, d);
          double& kind = o.dynamic ? c.dynamic_m : c.static_m;
          kind = std::min(kind, d);
          nearest = std::min(nearest, d);
        }
      }
      c.all_m = std::min(c.all_m, nearest);
      if (nearest < r_u) ++c.contact_samples;
    }
  }
  return c;
}

std::map<VehicleId, double> FlightRecorder::clockOffsets() const {
  std::map<VehicleId, double> offsets;
  for (const auto& [id, r] : vehicles_) {
    if (r.clock && r.clock->estimate_s()) offsets[id] = *r.clock->estimate_s();
  }
  if (offsets.empty()) return offsets;
  // The median vehicle is the reference: the majority of clocks is assumed synchronised, so a
  // single clock ahead or behind is the one flagged.
  std::vector<double> all;
  for (const auto& [id, m] : offsets) all.push_back(m);
  const double reference = median(all);
  for (auto& [id, m] : offsets) m -= reference;
  return offsets;
}

RunReport FlightRecorder::report(double now_s) const {
  RunReport j;
  j.scenario = scenario_.name;
  j.vehicles = expected_.size();
  std::set<std::string> digests;
  std::optional<double> first_launch, last_arrival;
  const std::map<VehicleId, double> offsets = clockOffsets();
  for (const auto& [id, r] : vehicles_) {
    j.state_messages += r.state_messages;
    if (r.trajectory) digests.insert(r.trajectory->roadmap_digest);
    const bool done = r.last_state && r.last_state->phase == msg::Phase::kArrived;
    j.arrived += done && expected_.count(id);
    if ((r.last_state && r.last_state->phase == msg::Phase::kFailed) ||
        (r.trajectory && r.trajectory->status == msg::TrajectoryStatus::kFailed)) {
      j.failed.push_back(id);
    }
    if (r.launch_wall_s)
      first_launch = std::min(first_launch.value_or(*r.launch_wall_s), *r.launch_wall_s);
    if (r.arrival_wall_s)
      last_arrival = std::max(last_arrival.value_or(*r.arrival_wall_s), *r.arrival_wall_s);
    VehicleReport v;
    v.trajectory_messages = r.trajectory_messages;
    v.state_messages = r.state_messages;
    v.timing_revisions = r.timing_revisions;
    v.phase = r.last_state ? msg::toString(r.last_state->phase) : "unknown";
    v.lost = r.lost;
    v.max_flown_acceleration_mps2 = r.max_flown_acceleration_mps2;
    v.max_flown_speed_mps = r.max_flown_speed_mps;
    const auto offset = offsets.find(id);
    if (offset != offsets.end()) v.clock_offset_s = offset->second;
    if (r.first_trajectory && r.trajectory &&
        r.trajectory->status != msg::TrajectoryStatus::kFailed) {
      TimingChange t;
      t.knots_initial = r.first_trajectory->knots;
      t.knots_final = r.trajectory->knots;
      const double d0 = r.first_trajectory->knots.back() - r.first_trajectory->knots.front();
      const double d1 = r.trajectory->knots.back() - r.trajectory->knots.front();
      t.stretch_factor = d0 > 0.0 ? d1 / d0 : 1.0;
      t.delay_s = r.trajectory->knots.front() - r.first_trajectory->knots.front();
      t.rescaled = r.trajectory->knots != r.first_trajectory->knots;
      t.duration_s = d1;
      t.roadmap_digest = r.trajectory->roadmap_digest;
      v.timing = std::move(t);
    }
    if (r.arrival_wall_s && r.launch_wall_s) {
      v.arrival_time_s =
          SimClock(scenario_.runtime.time_scale).elapsedSim_s(*r.launch_wall_s, *r.arrival_wall_s);
    }
    j.per_vehicle[id] = std::move(v);
  }
  const double r_u = env::vehicleRadius(scenario_.limits);
  double min_sep = std::numeric_limits<double>::infinity();
  int contacts = 0, violations = 0;
  // A suspect's states are read on the swarm's clock: sample times shifted by its offset.
  std::map<VehicleId, std::vector<Sample>> tracks;
  for (const auto& [id, r] : vehicles_) {
    std::vector<Sample> t = r.samples;
    const auto off = offsets.find(id);
    if (off != offsets.end() && std::abs(off->second) > options_.clock_offset_tolerance_s) {
      for (Sample& s : t) s.t_s += off->second;
    }
    tracks[id] = std::move(t);
  }
  for (auto a = vehicles_.begin(); a != vehicles_.end(); ++a) {
    for (auto b = std::next(a); b != vehicles_.end(); ++b) {
      double at = 0.0;
      const double d = minTrackSeparation(tracks[a->first], tracks[b->first], &at);
      if (conflict::undercuts(d, scenario_.separation_m)) ++violations;
      if (d < 2.0 * r_u) ++contacts;
      if (d < min_sep) {
        min_sep = d;
        j.min_separation_at = ClosestApproach{{a->first, b->first}, at};
      }
    }
  }
  const Clearances clear = clearances();
  j.collisions = contacts + static_cast<int>(clear.contact_samples > 0);
  j.vehicle_contacts = contacts;
  j.obstacle_contact_samples = clear.contact_samples;
  j.separation_violations = violations;
  j.min_separation_m = finiteOrNone(min_sep);
  j.required_separation_m = scenario_.separation_m;
  j.min_obstacle_clearance_m = finiteOrNone(clear.all_m);
  j.min_static_obstacle_clearance_m = finiteOrNone(clear.static_m);
  j.min_dynamic_obstacle_clearance_m = finiteOrNone(clear.dynamic_m);
  for (const auto& [id, d] : clear.scripted_m) j.obstacle_clearance_m[id] = finiteOrNone(d);
  j.launch_epoch_s = epoch_.wallTime_s();
  j.safety_distance_m = world_.safetyDistance();
  j.roadmap_digests_equal =
      digests.size() <= 1 && (digests.empty() || *digests.begin() == world_.digest());
  j.roadmap_digests = std::vector<std::string>(digests.begin(), digests.end());
  if (first_trajectory_s_ && last_timing_change_s_) {
    j.agreement_time_s = *last_timing_change_s_ - *first_trajectory_s_;
  }
  if (first_launch && last_arrival) {
    j.makespan_s =
        SimClock(scenario_.runtime.time_scale).elapsedSim_s(*first_launch, *last_arrival);
    j.makespan_wall_s = *last_arrival - *first_launch;
  }
  j.trajectory_messages = trajectory_messages_;
  j.trajectory_bytes_mean =
      trajectory_messages_ ? double(trajectory_bytes_) / trajectory_messages_ : 0.0;
  j.dense_equivalent_bytes_mean =
      trajectory_messages_ ? double(dense_bytes_) / trajectory_messages_ : 0.0;
  const auto listed = [](const SenderCounts& counts, std::uint64_t& total) {
    std::vector<DroppedSender> out;
    for (const auto& [key, n] : counts) {
      const auto& [kind, id, sender] = key;
      out.push_back({kind, id, sender, n});
      total += n;
    }
    return out;
  };
  j.rejected_senders = listed(rejected_, j.rejected_messages);
  j.undecodable_messages = undecodable_;
  j.unknown_vehicle_senders = listed(unknown_vehicle_, j.unknown_vehicle_messages);
  j.duplicate_writer_messages = duplicate_writer_messages_;
  j.partition_mismatch_messages = partition_mismatch_messages_;
  for (const auto& [key, value] : duplicate_writers_) {
    j.duplicate_writers.push_back({key.first, key.second, value.first, value.second});
  }
  j.dropped_messages = {dropped_, dropped_by_kind_, dropped_by_reason_, dropped_by_sender_};
  for (const auto& [id, off] : offsets) {
    if (std::abs(off) > options_.clock_offset_tolerance_s) j.clock_offset_suspects.push_back(id);
  }
  j.clock_offset_tolerance_s = options_.clock_offset_tolerance_s;
  j.monitor_wall_s = now_s - start_time_s_;
  return j;
}

RunReport FlightRecorder::finish(double now_s) {
  const RunReport r = report(now_s);
  for (VehicleId id : r.clock_offset_suspects) {
    const double off = r.per_vehicle.at(id).clock_offset_s.value();
    out_ << nlohmann::json{{"type", "event"},
                           {"recv_time_s", now_s},
                           {"what", "clock_offset_suspect"},
                           {"vehicle", id.value()},
                           {"clock_offset_s", off},
                           {"tolerance_s", options_.clock_offset_tolerance_s}}
                .dump()
         << '\n';
    if (log_) {
      log_("warn", "vehicle " + std::to_string(id.value()) + ": clock offset " +
                       std::to_string(off) + " s exceeds the tolerance of " +
                       std::to_string(options_.clock_offset_tolerance_s) + " s");
    }
  }
  out_ << nlohmann::json{{"type", "summary"}, {"recv_time_s", now_s}, {"report", r}}.dump() << '\n';
  out_.flush();
  return r;
}

}  // namespace swarm::monitor
