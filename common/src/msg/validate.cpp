#include "swarm/msg/validate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarm/spline/bspline.h"

namespace swarm::msg {
namespace {

bool withinLimits(const Vec3& p, const ValidationLimits& l) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() <= l.max_abs_coordinate_m;
}

}  // namespace

std::string validateTrajectory(const Trajectory& t, double now_s, const ValidationLimits& l) {
  if (t.degree != 3) return "degree " + std::to_string(t.degree) + " is not 3";
  if (t.control_points.size() > l.max_control_points) {
    return "oversize: " + std::to_string(t.control_points.size()) + " control points";
  }
  const std::string spline_problem = spline::BSpline::validate(t.degree, t.control_points, t.knots);
  if (!spline_problem.empty()) return spline_problem;
  for (const Vec3& p : t.control_points) {
    if (!withinLimits(p, l)) return "control point outside the coordinate limit";
  }
  if (t.knots.back() - t.knots.front() > l.max_duration_s) return "duration beyond limit";
  for (std::size_t i = 1; i < t.knots.size(); ++i) {
    const double span = t.knots[i] - t.knots[i - 1];
    if (span > 0.0 && span < l.min_knot_span_s) return "knot span below the minimum";
  }
  try {
    // Derivatives divide by knot spans: make sure velocity and acceleration stay finite.
    const spline::BSpline curve(t.degree, t.control_points, t.knots);
    curve.derivativeCurve().derivativeCurve().derivativeCurve();
  } catch (const std::invalid_argument&) {
    return "derivatives not finite";
  }
  if (!std::isfinite(t.start_wall_s) || std::abs(t.start_wall_s - now_s) > l.max_start_offset_s) {
    return "start time absurdly far from now";
  }
  if (!std::isfinite(t.launch_wall_s) || std::abs(t.launch_wall_s - now_s) > l.max_start_offset_s) {
    return "launch time absurdly far from now";
  }
  if (!(t.time_scale >= 1e-3) || !(t.time_scale <= 1000.0))
    return "time scale not in [0.001, 1000]";
  if (!(t.path_length_m >= 0.0) || !std::isfinite(t.path_length_m)) return "bad path length";
  if (static_cast<int>(t.status) > static_cast<int>(TrajectoryStatus::kHolding)) {
    return "unknown status";
  }
  if (t.roadmap_digest.size() > 64) return "oversize roadmap digest";
  return "";
}

std::string validateState(const VehicleState& s, const ValidationLimits& l) {
  if (!std::isfinite(s.sent_wall_s) || !std::isfinite(s.flight_sim_s)) return "non-finite time";
  if (!withinLimits(s.position_m, l)) return "position not finite or beyond limit";
  if (!s.velocity_mps_wall.allFinite()) return "velocity not finite";
  if (static_cast<int>(s.phase) > static_cast<int>(Phase::kFailed)) return "unknown phase";
  if (s.heard.size() > l.max_heard_vehicles) return "heard list longer than its limit";
  for (std::size_t i = 1; i < s.heard.size(); ++i) {
    if (!(s.heard[i - 1] < s.heard[i])) return "heard list not strictly ascending";
  }
  if (std::binary_search(s.heard.begin(), s.heard.end(), s.vehicle)) {
    return "heard list names the sender";
  }
  return "";
}

std::string validateObstacle(const Obstacle& o, const ValidationLimits& l) {
  if (static_cast<int>(o.kind) > static_cast<int>(ObstacleKind::kDynamic)) return "unknown kind";
  if (static_cast<int>(o.shape) > static_cast<int>(ObstacleShape::kCylinder))
    return "unknown shape";
  if (!withinLimits(o.position_m, l)) return "position not finite or beyond limit";
  if (!o.velocity_mps.allFinite()) return "velocity not finite";
  if (!o.size_m.allFinite() || !(o.size_m.x() > 0.0)) return "size not positive";
  if (o.size_m.cwiseAbs().maxCoeff() > l.max_abs_coordinate_m) return "size beyond limit";
  if (o.shape == ObstacleShape::kBox && !((o.size_m.array() > 0.0).all())) {
    return "box half extents not positive";
  }
  if (o.shape == ObstacleShape::kCylinder && !(o.size_m.z() > 0.0))
    return "cylinder height not positive";
  if (!std::isfinite(o.observed_wall_s) || !(o.lifetime_wall_s >= 0.0) ||
      !std::isfinite(o.lifetime_wall_s)) {
    return "bad observation time or lifetime";
  }
  return "";
}

}  // namespace swarm::msg
