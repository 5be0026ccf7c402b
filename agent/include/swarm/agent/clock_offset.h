#pragma once
/// A peer's clock offset from one-way delays, robust to load (shared by vehicles and monitor).

#include <cstddef>
#include <deque>
#include <optional>
#include <utility>

namespace swarm::agent {

/// Options of the clock-offset estimate.
struct ClockOffsetOptions {
  /// Beyond this (either sign, wall seconds) the estimate is a clock offset and the peer's times
  /// are read shifted by it; below it offset and delivery latency cannot be told apart, so the
  /// peer's times are read as they are and the separation is widened by the estimate instead.
  double tolerance_wall_s = 0.5;
  /// Samples older than this (wall seconds) leave the window.
  double window_wall_s = 10.0;
  /// Delivery takes this long without any evidence of an offset (wall seconds: a loop step and
  /// the lowest state period, 10 Hz); only the excess of an uncorrected estimate may be offset.
  double latency_floor_wall_s = 0.1;
  /// No estimate before this many samples are in the window.
  std::size_t min_samples = 10;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// A peer's clock offset from one-way delays. Each sample is receive − send time = offset +
/// latency, and latency is never negative, so the minimum over a sliding window is the offset
/// plus the smallest latency seen: a loaded machine, a stalled loop or injected delay only ever
/// add to samples and never move the minimum (a median follows them: under load it reported
/// 0.5–30 s offsets between processes of one host). A real offset moves every sample, and the
/// minimum with it. Positive: the peer's clock is behind this one. Not thread-safe.
class ClockOffsetEstimator {
 public:
  explicit ClockOffsetEstimator(ClockOffsetOptions options = {});

  /// Adds one sample: the peer stamped sent_wall_s (its clock), it arrived at received_wall_s.
  void add(double sent_wall_s, double received_wall_s);
  /// The windowed minimum, once min_samples are in the window.
  std::optional<double> estimate_s() const;
  /// What to add to the peer's wall times to read them on this clock: the estimate beyond the
  /// tolerance, else 0.
  double correction_s() const;
  /// How far the peer's times may still be off as read, wall seconds: an uncorrected estimate
  /// beyond the latency floor may be offset by its excess (0 for a corrected peer, read
  /// shifted; 0 without estimate).
  double uncertainty_s() const;
  /// True when the peer's times are read shifted.
  bool corrected() const { return correction_s() != 0.0; }
  std::size_t samples() const { return window_.size(); }

 private:
  ClockOffsetOptions options_;
  std::deque<std::pair<double, double>> window_;  ///< (received_wall_s, receive − send)
  /// Candidates for the minimum (a monotone queue): increasing sample value, in arrival order.
  std::deque<std::pair<double, double>> minima_;
};

}  // namespace swarm::agent
