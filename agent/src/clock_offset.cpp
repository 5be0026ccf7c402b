#include "swarm/agent/clock_offset.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::agent {

void ClockOffsetOptions::validate() const {
  if (!(tolerance_wall_s > 0.0) || !std::isfinite(tolerance_wall_s)) {
    throw std::invalid_argument("clock.tolerance_wall_s must be positive and finite (" +
                                std::to_string(tolerance_wall_s) + ")");
  }
  if (!(window_wall_s > 0.0) || !std::isfinite(window_wall_s)) {
    throw std::invalid_argument("clock.window_wall_s must be positive and finite (" +
                                std::to_string(window_wall_s) + ")");
  }
  if (!(latency_floor_wall_s >= 0.0) || !(latency_floor_wall_s < tolerance_wall_s)) {
    throw std::invalid_argument("clock.latency_floor_wall_s must be in [0, tolerance_wall_s) (" +
                                std::to_string(latency_floor_wall_s) + ")");
  }
  if (min_samples < 1) {
    throw std::invalid_argument("clock.min_samples must be at least 1 (" +
                                std::to_string(min_samples) + ")");
  }
}

ClockOffsetEstimator::ClockOffsetEstimator(ClockOffsetOptions options) : options_(options) {
  options_.validate();
}

void ClockOffsetEstimator::add(double sent_wall_s, double received_wall_s) {
  const double sample = received_wall_s - sent_wall_s;
  if (!std::isfinite(sample)) return;
  window_.emplace_back(received_wall_s, sample);
  while (!minima_.empty() && minima_.back().second >= sample) minima_.pop_back();
  minima_.emplace_back(received_wall_s, sample);
  const double oldest = received_wall_s - options_.window_wall_s;
  while (!window_.empty() && window_.front().first < oldest) window_.pop_front();
  while (!minima_.empty() && minima_.front().first < oldest) minima_.pop_front();
}

std::optional<double> ClockOffsetEstimator::estimate_s() const {
  if (window_.size() < options_.min_samples || minima_.empty()) return std::nullopt;
  return minima_.front().second;
}

double ClockOffsetEstimator::correction_s() const {
  const std::optional<double> e = estimate_s();
  return e && std::abs(*e) > options_.tolerance_wall_s ? *e : 0.0;
}

double ClockOffsetEstimator::uncertainty_s() const {
  const std::optional<double> e = estimate_s();
  if (!e) return 0.0;
  // A corrected peer is off by the smallest latency at most (its clock is distrusted anyway); an
  // uncorrected one by as much as the whole estimate, if that was offset and not latency.
  return corrected() ? 0.0 : std::max(0.0, std::abs(*e) - options_.latency_floor_wall_s);
}

}  // namespace swarm::agent
