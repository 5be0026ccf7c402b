#include "swarm/plan/replan.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>

#include "swarm/core/constants.h"
#include "swarm/core/format.h"

namespace swarm::plan {
namespace {

/// Waypoints closer than this to the next one are dropped (the interpolation system becomes
/// ill-conditioned for near-coincident waypoints).
constexpr double kMinWaypointGapM = 0.05;
/// Time step of the arc-length sampling of a remaining curve, simulated seconds.
constexpr double kArcSampleStepS = 0.02;
/// Braking distance margin of the retiming ramp and of the stop on the path.
constexpr double kBrakingMargin = 2.0;

using conflict::clippedFrom;

/// Points of `c` from t_from to its end, about `spacing_m` apart along the arc, with their times
/// and arc positions (the first is c(t_from) at arc 0; the last is the end point).
struct ArcSamples {
  std::vector<Vec3> points;
  std::vector<double> times;
  std::vector<double> arc_m;
};

ArcSamples sampleArc(const spline::BSpline& c, double t_from, double spacing_m) {
  ArcSamples s;
  Vec3 prev = c.eval(t_from);
  s.points.push_back(prev);
  s.times.push_back(t_from);
  s.arc_m.push_back(0.0);
  double arc = 0.0, since = 0.0;
  for (double t = t_from + kArcSampleStepS; t < c.tEnd(); t += kArcSampleStepS) {
    const Vec3 p = c.eval(t);
    arc += (p - prev).norm();
    since += (p - prev).norm();
    prev = p;
    if (since >= spacing_m) {
      s.points.push_back(p);
      s.times.push_back(t);
      s.arc_m.push_back(arc);
      since = 0.0;
    }
  }
  const Vec3 end = c.eval(c.tEnd());
  arc += (end - prev).norm();
  if ((end - s.points.back()).norm() < kMinWaypointGapM && s.points.size() > 1) {
    s.points.pop_back();
    s.times.pop_back();
    s.arc_m.pop_back();
  }
  s.points.push_back(end);
  s.times.push_back(c.tEnd());
  s.arc_m.push_back(arc);
  return s;
}

/// Index of the first sample at or beyond arc position a.
std::size_t atArc(const ArcSamples& s, double a) {
  return static_cast<std::size_t>(std::lower_bound(s.arc_m.begin(), s.arc_m.end(), a) -
                                  s.arc_m.begin());
}

/// Drops waypoints that nearly coincide with their predecessor (keeps the first and the last).
void dropNearDuplicates(std::vector<Vec3>& w) {
  std::vector<Vec3> out{w.front()};
  for (std::size_t i = 1; i < w.size(); ++i) {
    const bool last = i + 1 == w.size();
    if ((w[i] - out.back()).norm() >= kMinWaypointGapM) {
      out.push_back(w[i]);
    } else if (last && out.size() > 1) {
      out.back() = w[i];
    }
  }
  w = std::move(out);
}

double polylineLength(const std::vector<Vec3>& w) {
  double l = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) l += (w[i] - w[i - 1]).norm();
  return l;
}

/// The unchanged head of the trajectory up to the splice (extended by a hover when the vehicle
/// already rests at the end of its curve; a hover at the start when it has not left it yet, as
/// after a launch delay, where the curve begins later).
spline::BSpline headOf(const spline::BSpline& current, double t_s) {
  if (t_s <= current.tBegin()) {
    return spline::BSpline::constant(current.eval(current.tBegin()), t_s - 1.0, t_s);
  }
  if (t_s < current.tEnd()) return current.headUntil(t_s);
  if (t_s == current.tEnd()) return current;
  return current.joinedWith(
      spline::BSpline::constant(current.eval(current.tEnd()), current.tEnd(), t_s));
}

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The arrival past which a slow-down of `curve` from t_s on is a crawl
/// (ReplanOptions::max_slow_down_delay_fraction of the flight left, late).
double crawlArrival_s(const spline::BSpline& curve, double t_s, const ReplanOptions& options) {
  return curve.tEnd() + options.max_slow_down_delay_fraction * (curve.tEnd() - t_s);
}

/// The first of the slow-downs of in.current that clears the threats, tried in the order of
/// their arrivals: every factor slowed only until the path has passed its first conflict (by
/// twice the distance it requires), then at the old timing again, and slowed to the end. Only
/// those whose arrival, estimated from the old interval durations scaled where slowed, lies in
/// (after_s, until_s]; *too_late is set when one arrived past in.latest_end_s. A slow-down for
/// one crossing vehicle slowed the whole rest of the flight (swarm64: three of them in a row
/// stretched a 40 s flight to 630 s), and the first factor clear to the end could arrive minutes
/// after a larger one that resumes past the conflict (antipodal24: slowed by 4 to the end,
/// arriving at 233 s instead of about 80 s).
ReplanResult slowedClear(const ReplanInput& in, const Threats& threats,
                         const ValidityChecker& validity, const PlanOptions& plan,
                         const ReplanOptions& options, double after_s, double until_s,
                         bool* too_late) {
  const double t_s = in.splice_time_s, t_end = in.current->tEnd();
  const double t_conflict = firstConflictTime(*in.current, in.start_sim_s, t_s, threats, validity);
  double required_m = 0.0;
  for (const conflict::Obstruction& o : threats.moving)
    required_m = std::max(required_m, o.required_m);
  const double resume_at_s = t_conflict + 2.0 * required_m / std::max(plan.fit.v_max_mps, 1e-6);
  struct SlowDown {
    double factor;
    double resume_s;
    double arrival_s;
  };
  std::vector<SlowDown> slow_downs;
  for (const double f : options.slow_factors) {
    slow_downs.push_back({f, kInf, t_s + f * (t_end - t_s)});
    if (std::isfinite(resume_at_s)) {
      slow_downs.push_back(
          {f, resume_at_s, t_end + (f - 1.0) * (std::clamp(resume_at_s, t_s, t_end) - t_s)});
    }
  }
  std::stable_sort(slow_downs.begin(), slow_downs.end(),
                   [](const SlowDown& a, const SlowDown& b) { return a.arrival_s < b.arrival_s; });
  for (const SlowDown& sd : slow_downs) {
    if (sd.arrival_s <= after_s || sd.arrival_s > until_s) continue;
    if (in.outOfTime()) break;
    ReplanResult r = retimed(in, sd.factor, validity, plan, options, sd.resume_s);
    if (r.ok() && r.replan.curve.tEnd() > in.latest_end_s) {
      *too_late = true;
      continue;
    }
    if (r.ok() && trajectoryClear(r.replan.curve, in.start_sim_s, t_s, threats, validity)) {
      r.replan.note = "slowed by " + core::fmt(sd.factor) +
                      (std::isfinite(sd.resume_s) ? " until past the conflict" : "");
      return r;
    }
  }
  return {ReplanStatus::kNoClearDetour, {}, {}};
}

/// Makes `r` clear of the moving obstructions by the same-path slow-downs, if it is not already,
/// short of a crawl (ReplanOptions::max_slow_down_delay_fraction).
ReplanResult clearedByTiming(Replan r, const ReplanInput& in, const Threats& threats,
                             const ValidityChecker& validity, const PlanOptions& plan,
                             const ReplanOptions& options) {
  std::string blocker;
  if (trajectoryClear(r.curve, in.start_sim_s, in.splice_time_s, threats, validity, &blocker)) {
    return {ReplanStatus::kOk, std::move(r), {}};
  }
  ReplanInput again = in;
  again.current = &r.curve;
  // Only as slow as a stop and a later resume would be: a vehicle resuming stays parked instead.
  bool too_late = false;
  ReplanResult slow = slowedClear(again, threats, validity, plan, options, -kInf,
                                  crawlArrival_s(r.curve, in.splice_time_s, options), &too_late);
  if (slow.ok()) {
    slow.replan.kind = r.kind;
    slow.replan.note = r.note + ", " + slow.replan.note;
    return slow;
  }
  return {ReplanStatus::kStillObstructed, {}, std::move(blocker)};
}

}  // namespace

const char* toString(ReplanStatus s) {
  switch (s) {
    case ReplanStatus::kOk:
      return "ok";
    case ReplanStatus::kNothingAhead:
      return "nothing_ahead";
    case ReplanStatus::kLimitsUnreachable:
      return "limits_unreachable";
    case ReplanStatus::kSpliceNotFree:
      return "splice_not_free";
    case ReplanStatus::kNoClearDetour:
      return "no_clear_detour";
    case ReplanStatus::kRouteUnrepairable:
      return "route_unrepairable";
    case ReplanStatus::kStillObstructed:
      return "still_obstructed";
    case ReplanStatus::kAtGoal:
      return "at_goal";
  }
  return "?";
}

const char* toString(ReplanKind k) {
  switch (k) {
    case ReplanKind::kTimeScaled:
      return "time-scaled";
    case ReplanKind::kDetour:
      return "kinodynamic detour";
    case ReplanKind::kRoadmapDetour:
      return "roadmap detour";
    case ReplanKind::kStop:
      return "stop on path";
    case ReplanKind::kMakeWay:
      return "made way";
  }
  return "?";
}

CurveState stateAt(const spline::BSpline& curve, double t_s) {
  CurveState s;
  s.t_s = t_s;
  const double t = std::clamp(t_s, curve.tBegin(), curve.tEnd());
  s.p_m = curve.eval(t);
  if (t_s > curve.tBegin() && t_s < curve.tEnd()) {
    s.v_mps = curve.derivative(t, 1);
    s.a_mps2 = curve.derivative(t, 2);
  }
  return s;
}

bool trajectoryClear(const spline::BSpline& curve, double start_sim_s, double from_s,
                     const Threats& threats, const ValidityChecker& validity, std::string* why) {
  const spline::BSpline piece =
      from_s <= curve.tBegin()
          ? curve
          : (from_s < curve.tEnd()
                 ? curve.tailFrom(from_s)
                 : spline::BSpline::constant(curve.eval(curve.tEnd()), from_s, from_s + 1.0));
  if (!validity.curveFree(piece, {piece.tBegin(), piece.tEnd()})) {
    if (why) *why = "static obstacle";
    return false;
  }
  const double t0 = start_sim_s + piece.tBegin();
  std::vector<conflict::Obstruction> clipped;
  clipped.reserve(threats.moving.size());
  for (const conflict::Obstruction& o : threats.moving) clipped.push_back(clippedFrom(o, t0));
  const auto c = conflict::firstConflict(conflict::makeTimedCurve(piece, start_sim_s), clipped);
  if (c && why) {
    const double t = c->t_sim_s - start_sim_s;
    const Vec3 at = piece.eval(std::clamp(t, piece.tBegin(), piece.tEnd()));
    *why = "obstruction " + std::to_string(c->with.value()) + " at t " + core::fmt(t) + " (" +
           core::fmt(at.x()) + ", " + core::fmt(at.y()) + ", " + core::fmt(at.z()) + ")";
  }
  return !c;
}

double firstConflictTime(const spline::BSpline& curve, double start_sim_s, double from_s,
                         const Threats& threats, const ValidityChecker& validity) {
  const spline::BSpline piece =
      from_s <= curve.tBegin()
          ? curve
          : (from_s < curve.tEnd()
                 ? curve.tailFrom(from_s)
                 : spline::BSpline::constant(curve.eval(curve.tEnd()), from_s, from_s + 1.0));
  double first = std::numeric_limits<double>::infinity();
  const double v_bound = std::max(piece.derivativeCurve().hullNormBound(), 1e-9);
  for (double t = piece.tBegin(); t <= piece.tEnd(); t += 0.05 / v_bound + 1e-3) {
    if (!validity.pointFree(piece.eval(t))) {
      first = t;
      break;
    }
  }
  const double t0 = start_sim_s + piece.tBegin();
  std::vector<conflict::Obstruction> clipped;
  for (const conflict::Obstruction& o : threats.moving) clipped.push_back(clippedFrom(o, t0));
  if (const auto c =
          conflict::firstConflict(conflict::makeTimedCurve(piece, start_sim_s), clipped)) {
    first = std::min(first, c->t_sim_s - start_sim_s);
  }
  return first;
}

double spliceTimeOn(const spline::BSpline& current, double t_s) {
  const std::vector<double>& U = current.knots();
  const auto above = std::lower_bound(U.begin(), U.end(), t_s);
  double nearest = above != U.end() ? *above : U.back();
  if (above != U.begin() && t_s - *std::prev(above) < std::abs(nearest - t_s)) {
    nearest = *std::prev(above);
  }
  return std::abs(nearest - t_s) < kSpliceSnap_s ? nearest : t_s;
}

ReplanResult spliceThrough(const ReplanInput& in, std::vector<Vec3> route,
                           std::vector<double> min_durations_s, const ValidityChecker& validity,
                           const PlanOptions& plan) {
  const double t_s = in.splice_time_s;
  const CurveState st = stateAt(*in.current, t_s);
  route.front() = st.p_m;
  if (route.size() < 2) return {ReplanStatus::kLimitsUnreachable, {}, {}};
  const spline::BSpline head = headOf(*in.current, t_s);
  const spline::EndState start{st.v_mps, st.a_mps2};
  for (int round = 0; round <= plan.max_densify_rounds; ++round) {
    std::optional<spline::BSpline> tail =
        spline::fitTimedSplineWithDurations(route, min_durations_s, plan.fit, t_s, start, {});
    // After a densification the map is why: the halved intervals only became too short to time.
    if (!tail) {
      return {round == 0 ? ReplanStatus::kLimitsUnreachable : ReplanStatus::kSpliceNotFree, {}, {}};
    }
    const std::vector<double> times = waypointTimes(*tail);
    std::size_t bad = 0;
    if (validity.curveFree(*tail, times, &bad) &&
        validity.curveKeepsOut(*tail, route, times, &bad)) {
      ReplanResult r{ReplanStatus::kOk, {}, {}};
      r.replan.curve = head.joinedWith(*tail);
      r.replan.route = route;
      r.replan.route_times = times;
      r.replan.splice_time_s = t_s;
      return r;
    }
    // The polyline is free: halving the interval pulls the curve onto it.
    route.insert(route.begin() + static_cast<long>(bad) + 1, (route[bad] + route[bad + 1]) / 2.0);
    const double h = min_durations_s[bad] / 2.0;
    min_durations_s[bad] = h;
    min_durations_s.insert(min_durations_s.begin() + static_cast<long>(bad) + 1, h);
  }
  return {ReplanStatus::kSpliceNotFree, {}, {}};
}

ReplanResult retimed(const ReplanInput& in, double factor, const ValidityChecker& validity,
                     const PlanOptions& plan, const ReplanOptions& options, double resume_at_s) {
  const double t_s = in.splice_time_s;
  if (t_s >= in.current->tEnd()) return {ReplanStatus::kNothingAhead, {}, {}};
  const ArcSamples s = sampleArc(*in.current, t_s, options.resample_spacing_m);
  if (s.points.size() < 2) return {ReplanStatus::kNothingAhead, {}, {}};
  const CurveState st = stateAt(*in.current, t_s);
  const double v2 = std::max(
      st.v_mps.squaredNorm(),
      std::isfinite(resume_at_s) ? stateAt(*in.current, resume_at_s).v_mps.squaredNorm() : 0.0);
  const double ramp_m =
      std::max(options.resample_spacing_m,
               kBrakingMargin * v2 * (1.0 - 1.0 / (factor * factor)) / (2.0 * plan.fit.a_max_mps2));
  // Arc length at which the old timing resumes (infinity: never).
  double resume_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.times.size() && std::isfinite(resume_at_s); ++i) {
    if (s.times[i] >= resume_at_s) {
      resume_m = s.arc_m[i];
      break;
    }
  }
  std::vector<double> h(s.points.size() - 1);
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double down = std::min(1.0, s.arc_m[i + 1] / ramp_m);
    const double up = std::clamp((s.arc_m[i] - resume_m) / ramp_m, 0.0, 1.0);
    const double k = 1.0 + (factor - 1.0) * down * (1.0 - up);
    h[i] = (s.times[i + 1] - s.times[i]) * k;
  }
  ReplanResult r = spliceThrough(in, s.points, h, validity, plan);
  if (r.ok()) {
    r.replan.kind = ReplanKind::kTimeScaled;
    r.replan.factor = factor;
  }
  return r;
}

ReplanResult stopOnPath(const ReplanInput& in, const ValidityChecker& validity,
                        const PlanOptions& plan, const ReplanOptions& options) {
  const double t_s = in.splice_time_s;
  const CurveState st = stateAt(*in.current, t_s);
  const double speed = st.v_mps.norm();
  Replan r;
  r.kind = ReplanKind::kStop;
  r.splice_time_s = t_s;
  if (speed < 1e-6 || t_s >= in.current->tEnd()) {
    r.curve =
        headOf(*in.current, t_s).joinedWith(spline::BSpline::constant(st.p_m, t_s, t_s + 1.0));
    r.route = {st.p_m};
    r.route_times = {t_s};
    return {ReplanStatus::kOk, std::move(r), {}};
  }
  const double brake_m = kBrakingMargin * speed * speed / (2.0 * plan.fit.a_max_mps2) +
                         st.a_mps2.norm() * speed / plan.fit.a_max_mps2;
  const ArcSamples s = sampleArc(*in.current, t_s, options.resample_spacing_m / 2.0);
  // The hover is at the braking distance along the path (or the curve's end, if nearer): a body
  // just lifting off stops within millimetres, not at the next sample, which it would creep to.
  const std::size_t beyond = std::min(atArc(s, brake_m), s.points.size() - 1);
  std::vector<Vec3> route(s.points.begin(), s.points.begin() + static_cast<long>(beyond));
  std::vector<double> arc(s.arc_m.begin(), s.arc_m.begin() + static_cast<long>(beyond));
  if (s.arc_m[beyond] <= brake_m) {
    route.push_back(s.points[beyond]);
    arc.push_back(s.arc_m[beyond]);
  } else {
    const double w = (brake_m - s.arc_m[beyond - 1]) / (s.arc_m[beyond] - s.arc_m[beyond - 1]);
    route.push_back(s.points[beyond - 1] + w * (s.points[beyond] - s.points[beyond - 1]));
    arc.push_back(brake_m);
  }
  std::vector<double> h(route.size() - 1);
  for (std::size_t i = 0; i < h.size(); ++i) {
    // Average speed falling linearly from the flown speed to half of it over the braking distance.
    const double v = speed * (1.0 - 0.5 * std::min(1.0, arc[i + 1] / brake_m));
    h[i] = (arc[i + 1] - arc[i]) / v;
  }
  ReplanResult fit = spliceThrough(in, route, h, validity, plan);
  if (fit.ok()) fit.replan.kind = ReplanKind::kStop;
  return fit;
}

namespace {

/// Kinodynamic detour candidates about the first conflict: the lowest detour cost (see
/// ReplanOptions::w_length) within the smallest offset that has any clear candidate.
std::optional<Replan> bestDetour(const ReplanInput& in, const Threats& threats,
                                 const ValidityChecker& validity, const PlanOptions& plan,
                                 const ReplanOptions& options) {
  const spline::BSpline& cur = *in.current;
  const double t_s = in.splice_time_s;
  if (t_s >= cur.tEnd() || in.outOfTime()) return std::nullopt;
  const double t0_abs = in.start_sim_s + t_s;
  std::vector<conflict::Obstruction> clipped;
  for (const conflict::Obstruction& o : threats.moving) clipped.push_back(clippedFrom(o, t0_abs));
  const spline::BSpline rest = t_s <= cur.tBegin() ? cur : cur.tailFrom(t_s);
  const auto first =
      conflict::firstConflict(conflict::makeTimedCurve(rest, in.start_sim_s), clipped);
  if (!first) return std::nullopt;
  const conflict::Obstruction* o = nullptr;
  for (const conflict::Obstruction& c : clipped) {
    if (c.id == first->with) o = &c;
  }
  const double tc = std::clamp(first->t_sim_s - in.start_sim_s, t_s, cur.tEnd());
  const Vec3 qm = cur.eval(tc);
  const Vec3 qo = o->timed().positionAt(first->t_sim_s);
  Vec3 tau = cur.derivative(tc, 1);
  if (tau.norm() < 1e-6) tau = cur.eval(cur.tEnd()) - qm;
  if (tau.norm() < 1e-6) return std::nullopt;
  tau.normalize();
  Vec3 n1 = (qm - qo) - tau * tau.dot(qm - qo);
  if (n1.norm() < 1e-3) n1 = tau.cross(Vec3(Vec3::UnitZ()));
  if (n1.norm() < 1e-3) n1 = Vec3::UnitX();
  n1.normalize();
  const Vec3 n2 = tau.cross(n1).normalized();
  const ArcSamples s = sampleArc(cur, t_s, options.resample_spacing_m);
  double sc = s.arc_m.back();
  for (std::size_t i = 0; i < s.times.size(); ++i) {
    if (s.times[i] >= tc) {
      sc = s.arc_m[i];
      break;
    }
  }
  const double remaining_m = s.arc_m.back();
  const double remaining_s = cur.tEnd() - t_s;
  auto inside = [&](const Vec3& p) { return validity.inBounds(p) && validity.pointFree(p); };
  std::vector<double> factors{1.0};
  factors.insert(factors.end(), options.slow_factors.begin(), options.slow_factors.end());
  for (double off : options.detour_offsets) {
    const double D = off * o->required_m;
    std::optional<Replan> best;
    double best_cost = std::numeric_limits<double>::infinity();
    for (const Vec3& n : {n1, Vec3(-n1), n2, Vec3(-n2)}) {
      if (in.outOfTime()) break;
      const double L = std::max(2.0 * D, 2.0);
      std::vector<Vec3> route{s.points.front()};
      const std::size_t ia = atArc(s, sc - L);
      if (ia > 0 && ia < s.points.size() && s.arc_m[ia] < sc - D) route.push_back(s.points[ia]);
      const std::size_t i1 = std::min(atArc(s, sc - D), s.points.size() - 1);
      const std::size_t i2 = std::min(atArc(s, sc + D), s.points.size() - 1);
      const Vec3 b1 = s.points[i1] + n * D;
      const Vec3 b2 = s.points[i2] + n * D;
      if (!inside(b1) || !inside(b2)) continue;
      route.push_back(b1);
      route.push_back(b2);
      const std::size_t ic = atArc(s, sc + L);
      for (std::size_t i = ic; i < s.points.size(); i += 2) route.push_back(s.points[i]);
      if (route.back() != s.points.back()) route.push_back(s.points.back());
      dropNearDuplicates(route);
      if (route.size() < 2) continue;
      const ReplanResult geo =
          spliceThrough(in, route, std::vector<double>(route.size() - 1, 0.0), validity, plan);
      if (!geo.ok()) continue;
      for (double f : factors) {
        if (in.outOfTime()) break;
        std::optional<Replan> r = geo.replan;
        if (f != 1.0) {
          ReplanInput again = in;
          again.current = &geo.replan.curve;
          ReplanResult slow = retimed(again, f, validity, plan, options);
          r = slow.ok() ? std::optional<Replan>(std::move(slow.replan)) : std::nullopt;
        }
        if (!r || !trajectoryClear(r->curve, in.start_sim_s, t_s, threats, validity)) continue;
        // Detour cost over the tail: relative length, inverse clearance margin, relative delay.
        const spline::BSpline tail = r->curve.tailFrom(t_s);
        double min_margin = std::numeric_limits<double>::infinity();
        for (const conflict::Obstruction& c : clipped) {
          const auto rep =
              conflict::checkAgainst(conflict::makeTimedCurve(tail, in.start_sim_s), c);
          min_margin = std::min(min_margin, rep.min_separation_m - c.required_m);
        }
        const double length = polylineLength(sampleArc(tail, t_s, 0.25).points) / remaining_m;
        const double clearance = 1.0 / (std::max(min_margin, 0.0) + 0.1);
        const double delay = (r->curve.tEnd() - cur.tEnd()) / remaining_s;
        const double cost =
            options.w_length * length + options.w_clearance * clearance + options.w_delay * delay;
        if (cost < best_cost) {
          best_cost = cost;
          best = r;
          best->kind = ReplanKind::kDetour;
          best->factor = f;
          best->note =
              "offset " + core::fmt(D) + " m, factor " + core::fmt(f) + ", cost " + core::fmt(cost);
        }
        break;
      }
    }
    if (best) return best;
  }
  return std::nullopt;
}

}  // namespace

ReplanResult avoidMoving(const ReplanInput& in, const Threats& threats,
                         const ValidityChecker& validity, const PlanOptions& plan,
                         const ReplanOptions& options) {
  bool too_late = false;
  const double crawl_s = crawlArrival_s(*in.current, in.splice_time_s, options);
  ReplanResult slow = slowedClear(in, threats, validity, plan, options, -kInf, crawl_s, &too_late);
  if (slow.ok()) return slow;
  std::optional<Replan> d = bestDetour(in, threats, validity, plan, options);
  if (d && d->curve.tEnd() <= in.latest_end_s) return {ReplanStatus::kOk, std::move(*d), {}};
  too_late = too_late || d.has_value();
  ReplanResult stop = stopOnPath(in, validity, plan, options);
  if (stop.ok() &&
      trajectoryClear(stop.replan.curve, in.start_sim_s, in.splice_time_s, threats, validity)) {
    stop.replan.note = too_late ? "slowing further would arrive past the latest arrival"
                                : "nothing short of a crawl is clear";
    return stop;
  }
  // A crawl that clears is still better than a stop that does not.
  slow = slowedClear(in, threats, validity, plan, options, crawl_s, kInf, &too_late);
  if (slow.ok()) return slow;
  return {ReplanStatus::kNoClearDetour, {}, {}};
}

bool routeBlocked(const ReplanInput& in, const ValidityChecker& validity) {
  return !trajectoryClear(*in.current, in.start_sim_s, in.splice_time_s, Threats{}, validity);
}

ReplanResult avoidStatic(const ReplanInput& in, const Threats& threats,
                         const ValidityChecker& validity, const PlanOptions& plan,
                         const ReplanOptions& options) {
  const double t_s = in.splice_time_s;
  std::vector<Vec3> w{stateAt(*in.current, t_s).p_m};
  std::vector<double> w_times{t_s};
  for (std::size_t i = 0; i < in.route.size(); ++i) {
    if (in.route_times[i] > t_s + 1e-6) {
      w.push_back(in.route[i]);
      w_times.push_back(in.route_times[i]);
    }
  }
  if (w.size() < 2) w.push_back(in.goal_m);
  // Last waypoint before and first after the blocked part of the route (thesis §3.4).
  std::size_t first = w.size(), last = 0;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    if (!validity.segmentFree(w[i], w[i + 1])) {
      first = std::min(first, i);
      last = i + 1;
    }
  }
  std::vector<Vec3> route;
  // Index in `route` of the end of the detour's first leg (0: no detour), kept by the shortening
  // when that leg is a motion command (routeFromStartsWithCommand).
  std::size_t departure_end = 0;
  if (first < w.size()) {
    while (first > 0 && !validity.pointFree(w[first])) --first;
    while (last + 1 < w.size() && !validity.pointFree(w[last])) ++last;
    const Vec3 v_first = stateAt(*in.current, first < w_times.size() ? w_times[first] : t_s).v_mps;
    if (const auto detour = validity.routeFrom(w[first], v_first, w[last], w)) {
      route.assign(w.begin(), w.begin() + static_cast<long>(first) + 1);
      route.insert(route.end(), detour->begin() + 1, detour->end() - 1);
      route.insert(route.end(), w.begin() + static_cast<long>(last), w.end());
      departure_end = first + 1;
    }
  } else {
    route = w;  // the polyline is free; only the curve cut a corner: regenerate it
  }
  if (route.empty()) {
    const auto whole = validity.route(w.front(), in.goal_m);
    if (!whole) return {ReplanStatus::kRouteUnrepairable, {}, {}};
    route = *whole;
  }
  if (departure_end > 0 && validity.routeFromStartsWithCommand()) {
    // The detour's first leg leaves w[first] with the velocity routeFrom was given: for
    // dynamic JPS it is the chosen (v, ω) command, which is flown only if both its ends stay.
    // So the route is shortened up to the leg's start and from the leg's end on, never across.
    std::vector<Vec3> head = validity.shortened(
        std::vector<Vec3>(route.begin(), route.begin() + static_cast<long>(departure_end)));
    const std::vector<Vec3> tail = validity.shortened(
        std::vector<Vec3>(route.begin() + static_cast<long>(departure_end), route.end()));
    head.insert(head.end(), tail.begin(), tail.end());
    route = std::move(head);
  } else {
    route = validity.shortened(route);
  }
  dropNearDuplicates(route);
  ReplanResult r =
      spliceThrough(in, route, std::vector<double>(route.size() - 1, 0.0), validity, plan);
  if (!r.ok()) return r;
  r.replan.kind = ReplanKind::kRoadmapDetour;
  r.replan.note =
      "detour between route waypoints " + std::to_string(first) + " and " + std::to_string(last);
  return clearedByTiming(std::move(r.replan), in, threats, validity, plan, options);
}

bool insideAny(const Vec3& p, const std::vector<roadmap::KeepOut>& regions) {
  return std::any_of(regions.begin(), regions.end(), [&](const roadmap::KeepOut& k) {
    return (p - k.centre_m).squaredNorm() < k.radius_m * k.radius_m;
  });
}

ReplanResult makeWay(const ReplanInput& in, const Threats& threats,
                     const std::vector<roadmap::KeepOut>& needed, const ValidityChecker& validity,
                     const PlanOptions& plan, const MakeWayOptions& options) {
  const Vec3 here = stateAt(*in.current, in.splice_time_s).p_m;
  for (double r : options.radii_m) {
    for (int h = 0; h < options.headings; ++h) {
      const double a = 2.0 * kPi * h / options.headings;
      const Vec3 p = here + r * Vec3(std::cos(a), std::sin(a), 0.0);
      if (!validity.inBounds(p) || !validity.pointFree(p) || insideAny(p, needed) ||
          !validity.segmentFree(here, p)) {
        continue;
      }
      ReplanResult fit = spliceThrough(in, {here, p}, {0.0}, validity, plan);
      if (!fit.ok() || !std::isinf(firstConflictTime(fit.replan.curve, in.start_sim_s,
                                                     in.splice_time_s, threats, validity))) {
        continue;
      }
      fit.replan.kind = ReplanKind::kMakeWay;
      fit.replan.note = "waiting " + core::fmt(r) + " m aside, off the paths others still fly";
      return fit;
    }
  }
  return {ReplanStatus::kNoClearDetour, {}, {}};
}

ReplanResult resumeToGoal(const ReplanInput& in, const Threats& threats,
                          const ValidityChecker& validity, const PlanOptions& plan,
                          const ReplanOptions& options) {
  const Vec3 here = stateAt(*in.current, in.splice_time_s).p_m;
  if ((here - in.goal_m).norm() < kMinWaypointGapM) return {ReplanStatus::kAtGoal, {}, {}};
  const auto route = validity.route(here, in.goal_m);
  if (!route) return {ReplanStatus::kRouteUnrepairable, {}, {}};
  std::vector<Vec3> w = *route;
  dropNearDuplicates(w);
  if (w.size() < 2) return {ReplanStatus::kAtGoal, {}, {}};
  ReplanResult r = spliceThrough(in, w, std::vector<double>(w.size() - 1, 0.0), validity, plan);
  if (!r.ok()) return r;
  r.replan.kind = ReplanKind::kRoadmapDetour;
  r.replan.note = "resumed towards the goal";
  return clearedByTiming(std::move(r.replan), in, threats, validity, plan, options);
}

}  // namespace swarm::plan
