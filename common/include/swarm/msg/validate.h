#pragma once
/// Validation of received messages before any use: the network is untrusted input.

#include <string>

#include "swarm/msg/messages.h"

namespace swarm::msg {

/// Limits a received message must respect.
struct ValidationLimits {
  std::size_t max_control_points = 4096;
  double max_abs_coordinate_m = 1e5;
  double max_start_offset_s = 86400.0;  ///< |start_time − receiver's now| beyond this is absurd
  double max_duration_s = 86400.0;
  double min_knot_span_s = 1e-6;          ///< a non-zero knot span shorter than this is absurd
  std::size_t max_heard_vehicles = 1024;  ///< a state's heard list (the IDL bound)
};

/// Why a message was rejected; empty when it is usable. Checks: finite values, degree 3,
/// knots = control points + degree + 1, non-decreasing knots with a non-empty domain, sizes
/// within limits, coordinates within limits, no non-zero knot span below min_knot_span_s, finite
/// derivatives, start time within max_start_offset_s of now_s, time scale in [0.001, 1000],
/// known status.
std::string validateTrajectory(const Trajectory& t, double now_s,
                               const ValidationLimits& limits = {});

/// Same for a state: finite values, known phase, coordinates within limits, a heard list that
/// is strictly ascending, within its limit and without the sender.
std::string validateState(const VehicleState& s, const ValidationLimits& limits = {});

/// Same for an obstacle: finite values, positive sizes, known kind and shape.
std::string validateObstacle(const Obstacle& o, const ValidationLimits& limits = {});

}  // namespace swarm::msg
