#include "swarm/monitor/run_report.h"

#include <fstream>
#include <limits>

namespace swarm::monitor {
namespace {

using nlohmann::json;

/// A value or null.
json orNull(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

std::vector<std::uint32_t> ids(const std::vector<VehicleId>& v) {
  std::vector<std::uint32_t> out;
  for (VehicleId id : v) out.push_back(id.value());
  return out;
}

/// Reads keys of one JSON object, naming the full key path in every error.
class Reader {
 public:
  Reader(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) throw RunReportError("run report: " + where() + " is not an object");
  }

  bool has(const std::string& key) const { return j_.contains(key); }
  const json& at(const std::string& key) const {
    if (!j_.contains(key)) throw RunReportError("run report: missing key '" + name(key) + "'");
    return j_.at(key);
  }
  Reader object(const std::string& key) const { return Reader(at(key), name(key)); }
  const json& array(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_array()) bad(key, "an array");
    return v;
  }
  double number(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_number()) bad(key, "a number");
    return v.get<double>();
  }
  std::optional<double> numberOrNull(const std::string& key) const {
    const json& v = at(key);
    if (v.is_null()) return std::nullopt;
    if (!v.is_number()) bad(key, "a number or null");
    return v.get<double>();
  }
  std::int64_t integer(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_number_integer()) bad(key, "an integer");
    return v.get<std::int64_t>();
  }
  std::uint64_t count(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
      bad(key, "a non-negative integer");
    }
    return v.get<std::uint64_t>();
  }
  bool boolean(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_boolean()) bad(key, "true or false");
    return v.get<bool>();
  }
  std::string string(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_string()) bad(key, "a string");
    return v.get<std::string>();
  }
  std::vector<double> numbers(const std::string& key) const {
    std::vector<double> out;
    for (const json& x : array(key)) {
      if (!x.is_number()) bad(key, "an array of numbers");
      out.push_back(x.get<double>());
    }
    return out;
  }
  std::vector<std::string> strings(const std::string& key) const {
    std::vector<std::string> out;
    for (const json& x : array(key)) {
      if (!x.is_string()) bad(key, "an array of strings");
      out.push_back(x.get<std::string>());
    }
    return out;
  }
  std::vector<VehicleId> vehicleIds(const std::string& key) const {
    std::vector<VehicleId> out;
    for (const json& x : array(key)) {
      if (!x.is_number_unsigned()) bad(key, "an array of vehicle ids");
      out.emplace_back(x.get<std::uint32_t>());
    }
    return out;
  }
  std::map<std::string, std::uint64_t> counts(const std::string& key) const {
    std::map<std::string, std::uint64_t> out;
    const Reader r = object(key);
    for (const auto& [k, v] : r.j_.items()) out[k] = r.count(k);
    return out;
  }
  /// The object's keys, each parsed as an unsigned id.
  std::vector<std::pair<std::uint32_t, std::string>> idKeys() const {
    std::vector<std::pair<std::uint32_t, std::string>> out;
    for (const auto& [k, v] : j_.items()) {
      std::size_t used = 0;
      unsigned long id = 0;
      try {
        id = std::stoul(k, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (k.empty() || used != k.size() || id > UINT32_MAX) {
        throw RunReportError("run report: key '" + name(k) + "' is not an id");
      }
      out.emplace_back(static_cast<std::uint32_t>(id), k);
    }
    return out;
  }

  std::string name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  std::string where() const { return path_.empty() ? "the document" : "'" + path_ + "'"; }
  [[noreturn]] void bad(const std::string& key, const std::string& expected) const {
    throw RunReportError("run report: key '" + name(key) + "' must be " + expected + " (is " +
                         j_.at(key).dump() + ")");
  }

  const json& j_;
  std::string path_;
};

/// The JSON array of a list of dropped senders.
json droppedSendersJson(const std::vector<DroppedSender>& list) {
  json out = json::array();
  for (const DroppedSender& d : list) {
    out.push_back({{"kind", d.kind}, {"id", d.id}, {"sender", d.sender}, {"messages", d.messages}});
  }
  return out;
}

/// Reads the list of dropped senders under `key`, naming the first bad entry.
std::vector<DroppedSender> droppedSendersFrom(const Reader& r, const std::string& key) {
  std::vector<DroppedSender> out;
  const json& list = r.array(key);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Reader d(list[i], r.name(key) + "[" + std::to_string(i) + "]");
    const std::int64_t id = d.integer("id");
    if (id < 0 || id > std::numeric_limits<std::uint32_t>::max()) {
      throw RunReportError("run report: key '" + d.name("id") + "' is not an id");
    }
    out.push_back({d.string("kind"), static_cast<std::uint32_t>(id), d.string("sender"),
                   d.count("messages")});
  }
  return out;
}

json vehicleJson(const VehicleReport& v) {
  json j;
  j["trajectory_messages"] = v.trajectory_messages;
  j["state_messages"] = v.state_messages;
  j["timing_revisions"] = v.timing_revisions;
  j["phase"] = v.phase;
  j["lost"] = v.lost;
  j["max_flown_acceleration_mps2"] = orNull(v.max_flown_acceleration_mps2);
  j["max_flown_speed_mps"] = orNull(v.max_flown_speed_mps);
  j["clock_offset_s"] = orNull(v.clock_offset_s);
  if (v.timing) {
    j["knots_initial"] = v.timing->knots_initial;
    j["knots_final"] = v.timing->knots_final;
    j["stretch_factor"] = v.timing->stretch_factor;
    j["delay_s"] = v.timing->delay_s;
    j["rescaled"] = v.timing->rescaled;
    j["duration_s"] = v.timing->duration_s;
    j["roadmap_digest"] = v.timing->roadmap_digest;
  }
  if (v.arrival_time_s) j["arrival_time_s"] = *v.arrival_time_s;
  return j;
}

VehicleReport vehicleFrom(const Reader& r) {
  VehicleReport v;
  v.trajectory_messages = r.count("trajectory_messages");
  v.state_messages = r.count("state_messages");
  const std::uint64_t revisions = r.count("timing_revisions");
  if (revisions > UINT32_MAX) {
    throw RunReportError("run report: key '" + r.name("timing_revisions") + "' is too large");
  }
  v.timing_revisions = static_cast<std::uint32_t>(revisions);
  v.phase = r.string("phase");
  v.lost = r.boolean("lost");
  v.max_flown_acceleration_mps2 = r.numberOrNull("max_flown_acceleration_mps2");
  v.max_flown_speed_mps = r.numberOrNull("max_flown_speed_mps");
  v.clock_offset_s = r.numberOrNull("clock_offset_s");
  // The timing keys come as a group: any one of them present requires all.
  if (r.has("knots_initial") || r.has("knots_final") || r.has("stretch_factor") ||
      r.has("delay_s") || r.has("rescaled") || r.has("duration_s") || r.has("roadmap_digest")) {
    TimingChange t;
    t.knots_initial = r.numbers("knots_initial");
    t.knots_final = r.numbers("knots_final");
    t.stretch_factor = r.number("stretch_factor");
    t.delay_s = r.number("delay_s");
    t.rescaled = r.boolean("rescaled");
    t.duration_s = r.number("duration_s");
    t.roadmap_digest = r.string("roadmap_digest");
    v.timing = std::move(t);
  }
  if (r.has("arrival_time_s")) v.arrival_time_s = r.number("arrival_time_s");
  return v;
}

}  // namespace

void to_json(nlohmann::json& j, const RunReport& r) {
  j = json::object();
  j["scenario"] = r.scenario;
  j["vehicles"] = r.vehicles;
  j["arrived"] = r.arrived;
  j["failed"] = ids(r.failed);
  j["collisions"] = r.collisions;
  j["vehicle_contacts"] = r.vehicle_contacts;
  j["obstacle_contact_samples"] = r.obstacle_contact_samples;
  j["separation_violations"] = r.separation_violations;
  j["min_separation_m"] = orNull(r.min_separation_m);
  j["min_separation_at"] = r.min_separation_at ? json{{"vehicles",
                                                       {r.min_separation_at->vehicles[0].value(),
                                                        r.min_separation_at->vehicles[1].value()}},
                                                      {"time_s", r.min_separation_at->time_s}}
                                               : json(nullptr);
  j["required_separation_m"] = r.required_separation_m;
  j["min_obstacle_clearance_m"] = orNull(r.min_obstacle_clearance_m);
  j["min_static_obstacle_clearance_m"] = orNull(r.min_static_obstacle_clearance_m);
  j["min_dynamic_obstacle_clearance_m"] = orNull(r.min_dynamic_obstacle_clearance_m);
  json per_obstacle = json::object();
  for (const auto& [id, d] : r.obstacle_clearance_m) per_obstacle[std::to_string(id)] = orNull(d);
  j["obstacle_clearance_m"] = per_obstacle;
  j["launch_epoch_s"] = orNull(r.launch_epoch_s);
  j["safety_distance_m"] = r.safety_distance_m;
  j["roadmap_digests_equal"] = r.roadmap_digests_equal;
  j["roadmap_digests"] = r.roadmap_digests;
  j["agreement_time_s"] = orNull(r.agreement_time_s);
  j["makespan_s"] = orNull(r.makespan_s);
  j["makespan_wall_s"] = orNull(r.makespan_wall_s);
  j["trajectory_messages"] = r.trajectory_messages;
  j["trajectory_bytes_mean"] = r.trajectory_bytes_mean;
  j["dense_equivalent_bytes_mean"] = r.dense_equivalent_bytes_mean;
  j["state_messages"] = r.state_messages;
  j["rejected_messages"] = r.rejected_messages;
  j["rejected_senders"] = droppedSendersJson(r.rejected_senders);
  j["undecodable_messages"] = r.undecodable_messages;
  j["unknown_vehicle_messages"] = r.unknown_vehicle_messages;
  j["unknown_vehicle_senders"] = droppedSendersJson(r.unknown_vehicle_senders);
  j["duplicate_writer_messages"] = r.duplicate_writer_messages;
  json duplicates = json::array();
  for (const DuplicateWriter& d : r.duplicate_writers) {
    duplicates.push_back({{"vehicle", d.vehicle.value()},
                          {"sender", d.sender},
                          {"bound_sender", d.bound_sender},
                          {"messages", d.messages}});
  }
  j["duplicate_writers"] = duplicates;
  j["partition_mismatch_messages"] = r.partition_mismatch_messages;
  j["dropped_messages"] = {{"total", r.dropped_messages.total},
                           {"by_kind", r.dropped_messages.by_kind},
                           {"by_reason", r.dropped_messages.by_reason},
                           {"by_sender", r.dropped_messages.by_sender}};
  j["clock_offset_suspects"] = ids(r.clock_offset_suspects);
  j["clock_offset_tolerance_s"] = r.clock_offset_tolerance_s;
  j["monitor_wall_s"] = r.monitor_wall_s;
  json per = json::object();
  for (const auto& [id, v] : r.per_vehicle) per[std::to_string(id.value())] = vehicleJson(v);
  j["per_vehicle"] = per;
  if (r.timed_out) j["timed_out"] = *r.timed_out;
}

void from_json(const nlohmann::json& j, RunReport& out) {
  const Reader r(j, "");
  RunReport x;
  x.scenario = r.string("scenario");
  x.vehicles = r.count("vehicles");
  x.arrived = static_cast<int>(r.integer("arrived"));
  x.failed = r.vehicleIds("failed");
  x.collisions = static_cast<int>(r.integer("collisions"));
  x.vehicle_contacts = static_cast<int>(r.integer("vehicle_contacts"));
  x.obstacle_contact_samples = r.count("obstacle_contact_samples");
  x.separation_violations = static_cast<int>(r.integer("separation_violations"));
  x.min_separation_m = r.numberOrNull("min_separation_m");
  if (!r.at("min_separation_at").is_null()) {
    const Reader at = r.object("min_separation_at");
    const std::vector<VehicleId> pair = at.vehicleIds("vehicles");
    if (pair.size() != 2) {
      throw RunReportError("run report: key '" + at.name("vehicles") + "' must hold two ids");
    }
    x.min_separation_at = ClosestApproach{{pair[0], pair[1]}, at.number("time_s")};
  }
  x.required_separation_m = r.number("required_separation_m");
  x.min_obstacle_clearance_m = r.numberOrNull("min_obstacle_clearance_m");
  x.min_static_obstacle_clearance_m = r.numberOrNull("min_static_obstacle_clearance_m");
  x.min_dynamic_obstacle_clearance_m = r.numberOrNull("min_dynamic_obstacle_clearance_m");
  const Reader per_obstacle = r.object("obstacle_clearance_m");
  for (const auto& [id, key] : per_obstacle.idKeys()) {
    x.obstacle_clearance_m[id] = per_obstacle.numberOrNull(key);
  }
  x.launch_epoch_s = r.numberOrNull("launch_epoch_s");
  x.safety_distance_m = r.number("safety_distance_m");
  x.roadmap_digests_equal = r.boolean("roadmap_digests_equal");
  x.roadmap_digests = r.strings("roadmap_digests");
  x.agreement_time_s = r.numberOrNull("agreement_time_s");
  x.makespan_s = r.numberOrNull("makespan_s");
  x.makespan_wall_s = r.numberOrNull("makespan_wall_s");
  x.trajectory_messages = r.count("trajectory_messages");
  x.trajectory_bytes_mean = r.number("trajectory_bytes_mean");
  x.dense_equivalent_bytes_mean = r.number("dense_equivalent_bytes_mean");
  x.state_messages = r.count("state_messages");
  x.rejected_messages = r.count("rejected_messages");
  x.rejected_senders = droppedSendersFrom(r, "rejected_senders");
  x.undecodable_messages = r.count("undecodable_messages");
  x.unknown_vehicle_messages = r.count("unknown_vehicle_messages");
  x.unknown_vehicle_senders = droppedSendersFrom(r, "unknown_vehicle_senders");
  x.duplicate_writer_messages = r.count("duplicate_writer_messages");
  const json& duplicates = r.array("duplicate_writers");
  for (std::size_t i = 0; i < duplicates.size(); ++i) {
    const Reader d(duplicates[i], "duplicate_writers[" + std::to_string(i) + "]");
    const std::int64_t vehicle = d.integer("vehicle");
    if (vehicle < 0 || vehicle > std::numeric_limits<std::uint32_t>::max()) {
      throw RunReportError("run report: duplicate_writers[" + std::to_string(i) +
                           "].vehicle is not a vehicle id");
    }
    x.duplicate_writers.push_back({VehicleId(static_cast<std::uint32_t>(vehicle)),
                                   d.string("sender"), d.string("bound_sender"),
                                   d.count("messages")});
  }
  x.partition_mismatch_messages = r.count("partition_mismatch_messages");
  const Reader dropped = r.object("dropped_messages");
  x.dropped_messages.total = dropped.count("total");
  x.dropped_messages.by_kind = dropped.counts("by_kind");
  x.dropped_messages.by_reason = dropped.counts("by_reason");
  x.dropped_messages.by_sender = dropped.counts("by_sender");
  x.clock_offset_suspects = r.vehicleIds("clock_offset_suspects");
  x.clock_offset_tolerance_s = r.number("clock_offset_tolerance_s");
  x.monitor_wall_s = r.number("monitor_wall_s");
  const Reader per = r.object("per_vehicle");
  for (const auto& [id, key] : per.idKeys()) {
    x.per_vehicle[VehicleId(id)] = vehicleFrom(per.object(key));
  }
  if (r.has("timed_out")) x.timed_out = r.boolean("timed_out");
  out = std::move(x);
}

RunReport loadRunReport(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RunReportError("run report: cannot read " + path);
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) throw RunReportError("run report: " + path + " is not JSON");
  try {
    return j.get<RunReport>();
  } catch (const RunReportError& e) {
    throw RunReportError(path + ": " + e.what());
  }
}

}  // namespace swarm::monitor
