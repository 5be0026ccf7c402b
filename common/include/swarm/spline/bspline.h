#pragma once
/// Clamped B-splines of any degree: evaluation (de Boor), derivatives and convex-hull bounds.

#include <vector>

#include "swarm/core/types.h"

namespace swarm::spline {

/// A B-spline curve C(t) = Σ N_{i,p}(t)·P_i over a non-decreasing knot vector, t in seconds.
/// Only the control points and the knot vector describe the motion: they are what the swarm
/// publishes. Value type; immutable operations return new splines.
class BSpline {
 public:
  BSpline() = default;
  /// Requires knots.size() == control_points.size() + degree + 1 and non-decreasing knots;
  /// throws std::invalid_argument otherwise (use validate() for untrusted data).
  BSpline(int degree, std::vector<Vec3> control_points, std::vector<double> knots);

  /// A cubic standing still at p over [t0_s, t1_s] (t0_s < t1_s): the one way to build a
  /// hover, a resting peer or a curve clipped past its end.
  static BSpline constant(const Vec3& p, double t0_s = 0.0, double t1_s = 1.0);
  /// Empty string when (degree, points, knots) form a usable clamped spline, else the reason.
  static std::string validate(int degree, const std::vector<Vec3>& control_points,
                              const std::vector<double>& knots);

  int degree() const { return degree_; }
  const std::vector<Vec3>& controlPoints() const { return control_points_; }
  const std::vector<double>& knots() const { return knots_; }
  /// First and last parameter of the curve's domain [u_p, u_{m-p}].
  double tBegin() const { return knots_[degree_]; }
  double tEnd() const { return knots_[knots_.size() - 1 - degree_]; }
  double duration() const { return tEnd() - tBegin(); }

  /// Position at t (clamped to the domain), by de Boor's algorithm.
  Vec3 eval(double t) const;
  /// The k-th derivative at t (k = 0 is eval); zero beyond the degree.
  Vec3 derivative(double t, int k) const;
  /// The derivative curve, a B-spline of degree p−1 with control points
  /// Q_i = p·(P_{i+1} − P_i)/(u_{i+p+1} − u_{i+1}) (hodograph).
  BSpline derivativeCurve() const;
  /// max_i ‖P_i‖: by the convex-hull property, a bound on ‖C(t)‖ over the whole domain.
  double hullNormBound() const;

  /// An upper bound on ‖C(t)‖ over one knot span [t_begin_s, t_end_s].
  struct SpanBound {
    double t_begin_s = 0.0;
    double t_end_s = 0.0;
    double bound = 0.0;
  };
  /// Per non-empty knot span, a bound on ‖C(t)‖ that is still guaranteed (convex hull of the
  /// control points) but tight: every interior knot is raised to multiplicity p (knot insertion,
  /// which splits the curve into its Bézier pieces) and a piece is halved (de Casteljau) until its
  /// control-point bound is within relative_tolerance of the largest ‖C‖ found at a piece end, on
  /// this span or anywhere on the curve. Unclamped curves get the plain hullNormBound().
  std::vector<SpanBound> spanNormBounds(double relative_tolerance) const;
  /// max over spanNormBounds: ≥ max_t ‖C(t)‖ and ≤ (1 + relative_tolerance) times it (up to a
  /// subdivision depth limit, past which it is still a bound).
  double refinedHullNormBound(double relative_tolerance) const;

  /// Same curve geometry, new timing: u' = pivot + factor·(u − pivot) for every knot
  /// (a uniform retiming, not the thesis's knot edit). factor ≥ 1 slows the vehicle down; speeds
  /// scale by 1/factor and accelerations by 1/factor².
  BSpline scaledInTime(double pivot, double factor) const;
  /// Same curve, every knot moved by delta_s.
  BSpline shiftedInTime(double delta_s) const;
  /// The thesis's time scaling (Ch. 4, Table 4-1): every knot after the leading p + 1 moved by
  /// delta_s ≥ 0. Only the first span [u_p, u_{p+1}] gets longer (by delta_s), but the p + 1
  /// basis functions N_{0..p} span both unmoved and moved knots and change shape; they are
  /// non-zero up to u_{2p+1}, so over the first p + 1 spans the geometry moves slightly (within
  /// the hull of P_0..P_{2p}; a caller checks the result, not the original). From u_{2p+1} on
  /// the curve is the same motion delta_s later. Knot spacings only grow, so the hodograph's
  /// control points (and the speed bound) never grow; the launch speed, p·|P_1 − P_0| over the
  /// first span's length, drops but stays a step from rest unless P_1 = P_0.
  BSpline withKnotsShiftedAfterStart(double delta_s) const;
  /// The same curve with knot t inserted `times` more times (Boehm's algorithm, Piegl &
  /// Tiller A5.1 applied once per insertion); the geometry and timing do not change.
  BSpline withKnotInserted(double t, int times) const;
  /// The part of the curve over [tBegin, t] as a clamped spline of its own (knot t raised to
  /// full multiplicity), for t strictly inside the domain.
  BSpline headUntil(double t) const;
  /// The part over [t, tEnd] as a clamped spline of its own, for t strictly inside the domain.
  BSpline tailFrom(double t) const;
  /// This curve followed by `tail`, which must start where and when this one ends (same degree,
  /// tail.tBegin() == tEnd(), same point). The joint knot gets multiplicity p: the result is as
  /// smooth at the joint as the two pieces' derivatives agree there (C² when the tail was fitted
  /// to this curve's end velocity and acceleration).
  BSpline joinedWith(const BSpline& tail) const;

 private:
  std::size_t findSpan(double t) const;
  /// The curve with knot t at full multiplicity (t strictly inside the domain) and, in *first,
  /// the index of its first copy of t: the pieces before and after it share control point
  /// first − 1 = C(t).
  BSpline splitAt(double t, std::size_t* first) const;
  int degree_ = 0;
  std::vector<Vec3> control_points_;
  std::vector<double> knots_;
};

/// Values of the p+1 non-zero basis functions and their first `n_derivs` derivatives at t
/// in knot span `span` (Piegl & Tiller, The NURBS Book, A2.3). Row k holds the k-th derivative.
std::vector<std::vector<double>> basisFunctionDerivatives(const std::vector<double>& knots,
                                                          int degree, std::size_t span, double t,
                                                          int n_derivs);

}  // namespace swarm::spline
