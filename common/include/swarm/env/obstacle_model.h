#pragma once
/// Geometry of an observed obstacle (msg::Obstacle): its shape now and its linear prediction
/// (thesis §1.1: a dynamic obstacle is extrapolated from its last observation).
///
/// Units: positions in world metres; velocity_mps in metres per SIMULATED second (like the
/// vehicle limits); observed_wall_s is wall time. At wall time t the predicted position is
/// p + v·(t − t_obs)·time_scale.

#include "swarm/env/obstacles.h"
#include "swarm/msg/messages.h"

namespace swarm::env {

/// Predicted reference position (sphere/box centre, cylinder base centre) at wall time t_s.
Vec3 predictedPosition(const msg::Obstacle& o, double t_s, double time_scale);

/// The obstacle's solid with its reference point at `position_m`.
Shape shapeAt(const msg::Obstacle& o, const Vec3& position_m);

/// Radius of a sphere about the reference-centred solid that encloses it (boxes: half the
/// diagonal; cylinders: about the axis mid-point).
double boundingRadius(const msg::Obstacle& o);

/// Centre of that enclosing sphere when the reference point is at `position_m`.
Vec3 boundingCentre(const msg::Obstacle& o, const Vec3& position_m);

/// Signed distance from p to the obstacle's predicted surface at wall time t_s.
double distanceAt(const msg::Obstacle& o, const Vec3& p, double t_s, double time_scale);

}  // namespace swarm::env
