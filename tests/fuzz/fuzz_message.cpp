/// libFuzzer harness for the message validators (issue 6, hostile input). The input bytes are
/// decoded into a Trajectory, VehicleState or Obstacle domain struct exactly as a hostile peer
/// could fill one; the validators must never crash, and a trajectory they accept must make a
/// usable BSpline: construction does not throw and every position lies in the convex hull.

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "swarm/msg/messages.h"
#include "swarm/msg/validate.h"
#include "swarm/spline/bspline.h"

namespace {

/// Stops the run with a finding that libFuzzer records as a crash.
[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_message finding: %s\n", what);
  std::abort();
}

/// A double that is often a boundary case (NaN, ±Inf, 0, limits) and otherwise raw bits.
double consumeDouble(FuzzedDataProvider& in) {
  static constexpr double kSpecial[] = {0.0,    -0.0,   1.0,     -1.0,     0.5,      3.0,
                                        1e5,    -1e5,   1e5 + 1, 86400.,   1e300,    -1e300,
                                        5e-324, 1e-300, NAN,     INFINITY, -INFINITY};
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0:
      return kSpecial[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kSpecial) - 1)];
    case 1:
      return in.ConsumeFloatingPointInRange<double>(-100.0, 100.0);
    case 2:
      return static_cast<double>(in.ConsumeIntegral<std::int16_t>());
    default: {
      const std::uint64_t bits = in.ConsumeIntegral<std::uint64_t>();
      double d = 0.0;
      static_assert(sizeof d == sizeof bits);
      __builtin_memcpy(&d, &bits, sizeof d);
      return d;
    }
  }
}

swarm::Vec3 consumeVec3(FuzzedDataProvider& in) {
  const double x = consumeDouble(in);
  const double y = consumeDouble(in);
  const double z = consumeDouble(in);
  return {x, y, z};
}

/// A count that is usually small, sometimes just past the validator's limits.
std::size_t consumeCount(FuzzedDataProvider& in) {
  if (in.ConsumeIntegralInRange<int>(0, 15) == 0)
    return in.ConsumeIntegralInRange<std::size_t>(0, 5000);
  return in.ConsumeIntegralInRange<std::size_t>(0, 24);
}

/// Checks a trajectory the validator accepted: it must give a well-formed spline.
void exerciseSpline(const swarm::msg::Trajectory& t, FuzzedDataProvider& in) {
  swarm::spline::BSpline s;
  try {
    s = swarm::spline::BSpline(t.degree, t.control_points, t.knots);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "BSpline threw after validation passed: %s\n", e.what());
    fail("validated trajectory rejected by BSpline");
  }
  const double bound = s.hullNormBound();
  const double slack = 1e-9 * (1.0 + bound);
  const double times[] = {s.tBegin(), s.tEnd(), 0.5 * (s.tBegin() + s.tEnd()), consumeDouble(in),
                          consumeDouble(in)};
  for (const double time : times) {
    const swarm::Vec3 p = s.eval(time);
    if (!std::isnan(time) && !(p.allFinite() && p.norm() <= bound + slack)) {
      fail("eval outside the convex hull of the control points");
    }
    for (int k = 1; k <= 4; ++k) static_cast<void>(s.derivative(time, k));
  }
  static_cast<void>(s.derivativeCurve());
  static_cast<void>(s.duration());
  const double factor = consumeDouble(in);
  if (std::isfinite(factor) && factor >= 1.0 && factor <= 100.0) {
    static_cast<void>(s.scaledInTime(s.tBegin(), factor).eval(s.tEnd()));
  }
}

}  // namespace

/// libFuzzer entry point: one message per input.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const double now_s = in.ConsumeBool() ? 1.7e9 : consumeDouble(in);
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0: {
      swarm::msg::Trajectory t;
      t.vehicle = swarm::VehicleId(in.ConsumeIntegral<std::uint32_t>());
      t.revision = in.ConsumeIntegral<std::uint32_t>();
      t.launch_wall_s = in.ConsumeBool() ? now_s : consumeDouble(in);
      t.path_length_m = consumeDouble(in);
      t.roadmap_digest = in.ConsumeRandomLengthString(80);
      t.degree = in.ConsumeBool() ? 3 : in.ConsumeIntegral<std::uint8_t>();
      t.control_points.resize(consumeCount(in));
      for (swarm::Vec3& p : t.control_points) p = consumeVec3(in);
      const bool coherent = in.ConsumeBool();
      t.knots.resize(coherent ? t.control_points.size() + t.degree + 1 : consumeCount(in));
      double knot = consumeDouble(in);
      for (double& k : t.knots) {
        k = knot;
        knot =
            coherent && in.ConsumeBool() ? knot + std::abs(consumeDouble(in)) : consumeDouble(in);
      }
      t.start_wall_s = in.ConsumeBool() ? now_s : consumeDouble(in);
      t.time_scale = consumeDouble(in);
      t.status = static_cast<swarm::msg::TrajectoryStatus>(in.ConsumeIntegral<std::uint8_t>());
      if (swarm::msg::validateTrajectory(t, now_s).empty()) exerciseSpline(t, in);
      break;
    }
    case 1: {
      swarm::msg::VehicleState s;
      s.vehicle = swarm::VehicleId(in.ConsumeIntegral<std::uint32_t>());
      s.sent_wall_s = consumeDouble(in);
      s.flight_sim_s = consumeDouble(in);
      s.position_m = consumeVec3(in);
      s.velocity_mps_wall = consumeVec3(in);
      s.phase = static_cast<swarm::msg::Phase>(in.ConsumeIntegral<std::uint8_t>());
      s.revision = in.ConsumeIntegral<std::uint32_t>();
      s.heard.resize(consumeCount(in));
      for (swarm::VehicleId& v : s.heard) {
        v = swarm::VehicleId(in.ConsumeBool() ? in.ConsumeIntegralInRange<std::uint32_t>(0, 40)
                                              : in.ConsumeIntegral<std::uint32_t>());
      }
      if (swarm::msg::validateState(s).empty()) static_cast<void>(swarm::msg::toString(s.phase));
      break;
    }
    default: {
      swarm::msg::Obstacle o;
      o.id = in.ConsumeIntegral<std::uint32_t>();
      o.kind = static_cast<swarm::msg::ObstacleKind>(in.ConsumeIntegral<std::uint8_t>());
      o.shape = static_cast<swarm::msg::ObstacleShape>(in.ConsumeIntegral<std::uint8_t>());
      o.position_m = consumeVec3(in);
      o.size_m = consumeVec3(in);
      o.velocity_mps = consumeVec3(in);
      o.observed_wall_s = consumeDouble(in);
      o.lifetime_wall_s = consumeDouble(in);
      o.withdrawn = in.ConsumeBool();
      static_cast<void>(swarm::msg::validateObstacle(o));
      break;
    }
  }
  return 0;
}
