#include "swarm/conflict/negotiation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "swarm/core/hash.h"

namespace swarm::conflict {
namespace {

/// Arc lengths closer than this count as equal, so the id decides.
constexpr double kArcTieM = 1e-3;

/// True when p is within required_m of a sample of the path.
bool nearPath(const Vec3& p, const PathSamples& path, double required_m) {
  for (const Vec3& q : path.points) {
    if ((p - q).squaredNorm() < required_m * required_m) return true;
  }
  return false;
}

/// Index of pa's first sample within required_m of pb, or the number of samples.
std::size_t firstApproach(const PathSamples& pa, const PathSamples& pb, double required_m) {
  const double r2 = required_m * required_m;
  const Vec3 lo = pb.box_min - Vec3::Constant(required_m);
  const Vec3 hi = pb.box_max + Vec3::Constant(required_m);
  for (std::size_t i = 0; i < pa.points.size(); ++i) {
    const Vec3& p = pa.points[i];
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
    for (const Vec3& q : pb.points) {
      if ((p - q).squaredNorm() < r2) return i;
    }
  }
  return pa.points.size();
}

/// Fraction of the parameter domain at sample i of a path (samples are uniform in it).
double fractionAt(const PathSamples& p, std::size_t i) {
  return p.points.size() > 1 ? static_cast<double>(i) / static_cast<double>(p.points.size() - 1)
                             : 0.0;
}

/// The check window of the time `o` binds.
CheckOptions bindingWindow(const Obstruction& o) {
  CheckOptions window;
  window.from_sim_s = o.binds_from_sim_s;
  window.until_sim_s = o.binds_until_sim_s;
  return window;
}

/// `o` with the binding window of `from`.
Obstruction withBinding(Obstruction o, const Obstruction& from) {
  o.binds_from_sim_s = from.binds_from_sim_s;
  o.binds_until_sim_s = from.binds_until_sim_s;
  return o;
}

}  // namespace

PathSamples samplePath(const spline::BSpline& curve, double spacing_m) {
  PathSamples s;
  double polygon = 0.0;
  const auto& cp = curve.controlPoints();
  for (std::size_t i = 1; i < cp.size(); ++i) polygon += (cp[i] - cp[i - 1]).norm();
  const int n = std::max(8, static_cast<int>(std::ceil(polygon / spacing_m)));
  s.points.reserve(n + 1);
  s.arc_length_m.reserve(n + 1);
  for (int i = 0; i <= n; ++i) {
    const Vec3 p = curve.eval(curve.tBegin() + curve.duration() * i / n);
    s.arc_length_m.push_back(i == 0 ? 0.0 : s.arc_length_m.back() + (p - s.points.back()).norm());
    s.points.push_back(p);
  }
  s.box_min = s.box_max = s.points.front();
  Fnv1a64 h;
  for (const Vec3& p : s.points) {
    s.box_min = s.box_min.cwiseMin(p);
    s.box_max = s.box_max.cwiseMax(p);
    h.add(p.x());
    h.add(p.y());
    h.add(p.z());
  }
  s.digest = h.value();
  return s;
}

PairPriority pairPriority(VehicleId a, const PathSamples& pa, VehicleId b, const PathSamples& pb,
                          double required_m) {
  PairPriority r;
  if (Box{pa.box_min, pa.box_max}.gapTo(Box{pb.box_min, pb.box_max}) > required_m) return r;
  const std::size_t ia = firstApproach(pa, pb, required_m);
  if (ia == pa.points.size()) return r;
  const std::size_t ib = firstApproach(pb, pa, required_m);
  r.a_arc_m = pa.arc_length_m[ia];
  r.b_arc_m = pb.arc_length_m[ib];
  r.a_fraction = fractionAt(pa, ia);
  r.b_fraction = fractionAt(pb, ib);
  r.meets = true;
  // A vehicle waiting at a start on the other's path can only get out of the way by going
  // first; one whose goal lies on the other's path parks there, so it goes last.
  const bool a_start_blocks = r.a_arc_m == 0.0, b_start_blocks = r.b_arc_m == 0.0;
  const bool a_goal_blocks = nearPath(pa.points.back(), pb, required_m);
  const bool b_goal_blocks = nearPath(pb.points.back(), pa, required_m);
  if (a_start_blocks != b_start_blocks) {
    r.a_first = a_start_blocks;
  } else if (a_goal_blocks != b_goal_blocks) {
    r.a_first = b_goal_blocks;
  } else {
    r.a_first = std::abs(r.a_arc_m - r.b_arc_m) <= kArcTieM ? a < b : r.a_arc_m < r.b_arc_m;
  }
  return r;
}

std::optional<bool> passesFirstInFlight(VehicleId a, const PathSamples& pa, const TimedCurve& ta,
                                        VehicleId b, const PathSamples& pb, const TimedCurve& tb,
                                        double required_m, double tie_s) {
  const PairPriority p = pairPriority(a, pa, b, pb, required_m);
  if (!p.meets) return std::nullopt;
  const double t_a = ta.beginTime() + p.a_fraction * (ta.endTime() - ta.beginTime());
  const double t_b = tb.beginTime() + p.b_fraction * (tb.endTime() - tb.beginTime());
  if (std::abs(t_a - t_b) <= tie_s) return p.a_first;
  return t_a < t_b;
}

PairPriority PairPriorityCache::get(VehicleId a, const PathSamples& pa, VehicleId b,
                                    const PathSamples& pb, double required_m) {
  const Key key{a.value(), pa.digest, b.value(), pb.digest, required_m};
  const auto it = entries_.find(key);
  if (it != entries_.end()) return it->second;
  if (entries_.size() >= kMaxEntries) entries_.clear();
  const PairPriority p = pairPriority(a, pa, b, pb, required_m);
  entries_.emplace(key, p);
  return p;
}

std::vector<VehicleId> rankVehicles(std::vector<RankEntry> entries, double required_m,
                                    PairPriorityCache* cache) {
  std::sort(entries.begin(), entries.end(), [](const RankEntry& x, const RankEntry& y) {
    return x.tier != y.tier ? x.tier < y.tier : x.id < y.id;
  });
  std::vector<VehicleId> order;
  std::size_t group_begin = 0;
  while (group_begin < entries.size()) {
    std::size_t group_end = group_begin + 1;
    while (group_end < entries.size() && entries[group_end].tier == entries[group_begin].tier) {
      ++group_end;
    }
    const std::size_t n = group_end - group_begin;
    // yields[i][j]: i must let j pass first.
    std::vector<std::vector<char>> yields(n, std::vector<char>(n, 0));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const RankEntry& a = entries[group_begin + i];
        const RankEntry& b = entries[group_begin + j];
        if (!a.path || !b.path) continue;
        const PairPriority p = cache ? cache->get(a.id, *a.path, b.id, *b.path, required_m)
                                     : pairPriority(a.id, *a.path, b.id, *b.path, required_m);
        if (!p.meets) continue;
        (p.a_first ? yields[j][i] : yields[i][j]) = 1;
      }
    }
    std::vector<char> done(n, 0);
    for (std::size_t picked = 0; picked < n; ++picked) {
      std::size_t best = n;
      int best_count = std::numeric_limits<int>::max();
      for (std::size_t i = 0; i < n; ++i) {  // ascending id inside the group
        if (done[i]) continue;
        int count = 0;
        for (std::size_t j = 0; j < n; ++j) count += !done[j] && yields[i][j];
        if (count < best_count) {
          best = i;
          best_count = count;
        }
      }
      done[best] = 1;
      order.push_back(entries[group_begin + best].id);
    }
    group_begin = group_end;
  }
  return order;
}

bool hullsApart(const spline::BSpline& a, const spline::BSpline& b, double required_m) {
  const std::size_t na = a.controlPoints().size(), nb = b.controlPoints().size();
  return controlPointBox(a, 0, na).gapTo(controlPointBox(b, 0, nb)) > required_m;
}

namespace {

/// The box of each window of p + 1 consecutive control points (one per span).
std::vector<Box> windowBoxes(const spline::BSpline& c) {
  const std::size_t w = static_cast<std::size_t>(c.degree()) + 1;
  std::vector<Box> out;
  for (std::size_t k = 0; k + w <= c.controlPoints().size(); ++k) {
    out.push_back(controlPointBox(c, k, k + w));
  }
  return out;
}

}  // namespace

bool neverMeet(const spline::BSpline& a, const spline::BSpline& b, double required_m) {
  if (hullsApart(a, b, required_m)) return true;
  const std::vector<Box> wa = windowBoxes(a), wb = windowBoxes(b);
  for (const Box& x : wa) {
    for (const Box& y : wb) {
      if (!(x.gapTo(y) > required_m)) return false;
    }
  }
  return true;
}

Obstruction makeObstruction(VehicleId id, spline::BSpline curve, double start_sim_s,
                            double required_m) {
  const double bound = curve.derivativeCurve().hullNormBound();
  return Obstruction{id, std::move(curve), start_sim_s, required_m, bound};
}

Obstruction clippedFrom(const Obstruction& o, double t0) {
  const double rel = t0 - o.start_sim_s;
  const auto seen = [&]() -> Obstruction {
    if (rel <= o.curve.tBegin()) return o;
    spline::BSpline rest = rel < o.curve.tEnd() ? o.curve.tailFrom(rel)
                                                : spline::BSpline::constant(
                                                      o.curve.eval(o.curve.tEnd()), rel, rel + 1);
    return withBinding(makeObstruction(o.id, std::move(rest), o.start_sim_s, o.required_m), o);
  };
  Obstruction out = seen();
  // Seen from t0 on, it binds from t0 at the earliest. Otherwise a window that closed before t0
  // was checked at t0 (both curves start there, and the check spans at least an instant): a
  // peer's doubt-widened region on its way in went on binding at its goal for ever (swarm16 at
  // 300 ms: a vehicle parked 2.6 m from a neighbour's goal, 1 m apart at rest, never resumed).
  out.binds_from_sim_s = std::max(out.binds_from_sim_s, t0);
  return out;
}

SeparationReport checkAgainst(const TimedCurve& mine, const Obstruction& o) {
  return checkSeparation(mine, o.timed(), o.required_m, bindingWindow(o));
}

std::optional<FirstConflict> firstConflict(const TimedCurve& mine,
                                           const std::vector<Obstruction>& higher) {
  std::optional<FirstConflict> first;
  const std::vector<SpacetimeBox> mine_boxes = spacetimeBoxes(mine);
  for (const Obstruction& o : higher) {
    if (hullsApart(*mine.curve, o.curve, o.required_m)) continue;
    // Only a conflict earlier than the earliest found so far matters: check up to it.
    CheckOptions window = bindingWindow(o);
    if (first) window.until_sim_s = std::min(window.until_sim_s, first->t_sim_s);
    window.first_conflict_only = true;
    if (window.until_sim_s < window.from_sim_s) continue;
    const TimedCurve theirs = o.timed();
    const SeparationReport s =
        checkSeparation(mine, mine_boxes, theirs, spacetimeBoxes(theirs), o.required_m, window);
    if (s.inConflict() && (!first || *s.t_conflict_s < first->t_sim_s)) {
      first = FirstConflict{o.id, *s.t_conflict_s};
    }
  }
  return first;
}

namespace {

/// One search family: `next` proposes the following timing from the conflict, or false when
/// timing cannot help.
template <typename Next>
RescaleResult search(const spline::BSpline& base, double start_sim_s,
                     const std::vector<Obstruction>& higher, const RescaleOptions& options,
                     Next next) {
  RescaleResult r;
  for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
    const spline::BSpline curve = r.apply(base);
    const std::optional<FirstConflict> first =
        firstConflict(makeTimedCurve(curve, start_sim_s), higher);
    if (!first) {
      r.resolved = true;
      return r;
    }
    r.blocker = first->with;
    const double required = std::find_if(higher.begin(), higher.end(), [&](const Obstruction& o) {
                              return o.id == first->with;
                            })->required_m;
    // Whether the blocker still moves then: one that passes by this vehicle's parked end is
    // passed by arriving later, one parked beside it never.
    const bool moving = std::any_of(higher.begin(), higher.end(), [&](const Obstruction& o) {
      return o.id == first->with && o.curve.duration() > 0.0 &&
             first->t_sim_s < o.start_sim_s + o.curve.tEnd() &&
             first->t_sim_s < o.binds_until_sim_s;
    });
    if (!next(r, curve, first->t_sim_s - start_sim_s, required, moving)) return r;  // knot time
  }
  return r;
}

}  // namespace

RescaleResult rescaleToPassAfter(const spline::BSpline& base, double start_sim_s,
                                 const std::vector<Obstruction>& all_higher,
                                 const RescaleOptions& options) {
  std::vector<Obstruction> higher;
  for (const Obstruction& o : all_higher) {
    if (!neverMeet(base, o.curve, o.required_m)) higher.push_back(o);
  }
  if (options.mode == config::RescalingMode::kThesis) {
    RescaleResult r;
    for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
      r.knot_shift_s = r.iterations * options.thesis_step_s;
      if (r.knot_shift_s > options.max_delay_s) break;
      const spline::BSpline curve = r.apply(base);
      if (options.admissible && !options.admissible(curve)) continue;
      const std::optional<FirstConflict> first =
          firstConflict(makeTimedCurve(curve, start_sim_s), higher);
      if (!first) {
        r.resolved = true;
        r.blocker.reset();
        return r;
      }
      r.blocker = first->with;
    }
    r.knot_shift_s = 0.0;
    return r;
  }
  const double v_bar = std::max(base.derivativeCurve().hullNormBound(), 1e-6);
  auto stepFor = [&](double required) { return std::max(options.min_step_s, required / v_bar); };
  // t_knot: knot time of the conflict on the current curve.
  const RescaleResult stretched =
      search(base, start_sim_s, higher, options,
             [&](RescaleResult& r, const spline::BSpline& curve, double t_knot, double required,
                 bool moving) {
               if (t_knot >= curve.tEnd() && !moving) return false;
               const double elapsed = std::min(t_knot, curve.tEnd()) - curve.tBegin();
               if (elapsed <= 1e-9) return false;
               const double factor = r.factor * (1.0 + stepFor(required) / elapsed);
               if ((factor - 1.0) * base.duration() > options.max_delay_s ||
                   factor > options.max_stretch) {
                 return false;
               }
               r.factor = factor;
               return true;
             });
  const RescaleResult shifted =
      search(base, start_sim_s, higher, options,
             [&](RescaleResult& r, const spline::BSpline& curve, double t_knot, double required,
                 bool moving) {
               if (t_knot <= curve.tBegin() + 1e-9 || (t_knot >= curve.tEnd() && !moving)) {
                 return false;
               }
               const double delay = r.delay_s + stepFor(required);
               if (delay > options.max_delay_s) return false;
               r.delay_s = delay;
               return true;
             });
  if (stretched.resolved && shifted.resolved) {
    return stretched.apply(base).tEnd() <= shifted.apply(base).tEnd() ? stretched : shifted;
  }
  return shifted.resolved ? shifted : stretched;
}

}  // namespace swarm::conflict
