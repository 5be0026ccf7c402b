#include "swarm/spline/time_scaling.h"

#include <stdexcept>

namespace swarm::spline {

double stretchFactorFor(const BSpline& s, double t_point, double delay_s) {
  const double elapsed = t_point - s.tBegin();
  if (!(elapsed > 0.0) || !(delay_s >= 0.0)) {
    throw std::invalid_argument("delayPassage: need t_point > tBegin and delay_s >= 0");
  }
  return (elapsed + delay_s) / elapsed;
}

BSpline delayPassage(const BSpline& s, double t_point, double delay_s) {
  return s.scaledInTime(s.tBegin(), stretchFactorFor(s, t_point, delay_s));
}

}  // namespace swarm::spline
