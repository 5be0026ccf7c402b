/// ClockOffsetEstimator: latency (load, stalls, injected delay) raises no offset, a real offset
/// is found, and the options are validated.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "swarm/agent/clock_offset.h"

namespace swarm::agent {
namespace {

/// Feeds 20 Hz states for `seconds`, in the order they arrive: the peer's clock is `offset_s`
/// behind, each delivery takes a latency drawn by `latency`.
template <typename Latency>
void feed(ClockOffsetEstimator& e, double offset_s, double seconds, Latency latency) {
  std::vector<std::pair<double, double>> arrivals;  // (received, sent on the peer's clock)
  for (double t = 1000.0; t < 1000.0 + seconds; t += 0.05) {
    arrivals.emplace_back(t + latency(), t - offset_s);
  }
  std::sort(arrivals.begin(), arrivals.end());
  // Read while the peer is still sending (afterwards only the slowest deliveries would arrive).
  for (const auto& [received, sent] : arrivals) {
    if (received < 1000.0 + seconds) e.add(sent, received);
  }
}

TEST(ClockOffset, NoEstimateBeforeEnoughSamples) {
  ClockOffsetEstimator e;
  for (int i = 0; i < 9; ++i) e.add(i * 0.05, i * 0.05 + 0.001);
  EXPECT_FALSE(e.estimate_s());
  EXPECT_EQ(e.correction_s(), 0.0);
  e.add(0.5, 0.501);
  ASSERT_TRUE(e.estimate_s());
  EXPECT_NEAR(*e.estimate_s(), 0.001, 1e-12);
}

TEST(ClockOffset, LoadedMachineRaisesNoOffset) {
  // One host, one clock: most deliveries take milliseconds, under load many take seconds (the
  // median estimator reported 0.5–30 s here).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ClockOffsetEstimator e;
  feed(e, 0.0, 30.0, [&] { return u(rng) < 0.7 ? 5.0 + 25.0 * u(rng) : 0.002 + 0.01 * u(rng); });
  ASSERT_TRUE(e.estimate_s());
  EXPECT_LT(*e.estimate_s(), 0.02);
  EXPECT_FALSE(e.corrected());
  EXPECT_EQ(e.uncertainty_s(), 0.0);
}

TEST(ClockOffset, InjectedDelayRaisesNoOffsetButWidens) {
  // 300 ms on every delivery (the delay sweep's worst case), plus jitter.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(0.0, 0.05);
  ClockOffsetEstimator e;
  feed(e, 0.0, 20.0, [&] { return 0.3 + jitter(rng); });
  EXPECT_FALSE(e.corrected());
  // Unsure whether 0.3 s is offset or latency: the separation is widened by its excess over
  // the latency floor, not shifted.
  EXPECT_NEAR(e.uncertainty_s(), 0.2, 0.01);
}

TEST(ClockOffset, RealOffsetIsFoundEitherSignUnderLoad) {
  for (const double offset : {2.0, -2.0}) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    ClockOffsetEstimator e;
    feed(e, offset, 20.0, [&] { return u(rng) < 0.5 ? 3.0 * u(rng) : 0.002; });
    ASSERT_TRUE(e.corrected()) << offset;
    EXPECT_NEAR(e.correction_s(), offset, 0.01);
    EXPECT_EQ(e.uncertainty_s(), 0.0);
  }
}

TEST(ClockOffset, OldSamplesLeaveTheWindow) {
  ClockOffsetOptions o;
  o.window_wall_s = 5.0;
  ClockOffsetEstimator e(o);
  feed(e, 2.0, 10.0, [] { return 0.001; });
  EXPECT_TRUE(e.corrected());
  // The peer's clock was stepped back into agreement (NTP): after one window it agrees again.
  for (double t = 1010.0; t < 1016.0; t += 0.05) e.add(t, t + 0.001);
  EXPECT_FALSE(e.corrected());
  EXPECT_NEAR(*e.estimate_s(), 0.001, 1e-9);
}

TEST(ClockOffset, NonFiniteSamplesAreIgnored) {
  ClockOffsetEstimator e;
  feed(e, 0.0, 2.0, [] { return 0.001; });
  e.add(std::numeric_limits<double>::quiet_NaN(), 1.0);
  e.add(0.0, std::numeric_limits<double>::infinity());
  EXPECT_NEAR(*e.estimate_s(), 0.001, 1e-9);
}

TEST(ClockOffset, OptionsAreValidated) {
  ClockOffsetOptions o;
  o.tolerance_wall_s = 0.0;
  EXPECT_THROW(ClockOffsetEstimator{o}, std::invalid_argument);
  o = {};
  o.window_wall_s = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.min_samples = 0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("min_samples"), std::string::npos);
  }
}

}  // namespace
}  // namespace swarm::agent
