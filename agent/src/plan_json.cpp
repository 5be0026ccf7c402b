#include "plan_json.h"

namespace swarm::agent {

nlohmann::json toJson(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json toJson(const std::vector<Vec3>& points) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec3& p : points) a.push_back(toJson(p));
  return a;
}

nlohmann::json planToJson(VehicleId id, const plan::World& world, const plan::VehiclePlan& plan,
                          double plan_time_ms) {
  nlohmann::json j;
  j["vehicle_id"] = id.value();
  j["status"] = std::string(toString(plan.status));
  j["planner"] = std::string(config::toString(world.planner()));
  j["roadmap_digest"] = world.digest();
  j["roadmap_nodes"] = world.roadmap().nodes.size();
  j["roadmap_edges"] = world.roadmap().edges.size();
  j["roadmap_path_nodes"] = plan.node_ids;
  j["waypoints"] = toJson(plan.waypoints);
  j["control_points"] =
      plan.spline ? toJson(plan.spline->controlPoints()) : nlohmann::json::array();
  j["knots"] = plan.spline ? nlohmann::json(plan.spline->knots()) : nlohmann::json::array();
  j["duration_s"] = plan.spline ? plan.spline->duration() : 0.0;
  j["plan_time_ms"] = plan_time_ms;
  return j;
}

}  // namespace swarm::agent
