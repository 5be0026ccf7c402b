/// StateBeacon: the heartbeat announces where the body is from the motion it was told, at the
/// state rate, and may be ticked from a second thread while the loop updates it.

#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "swarm/agent/state_beacon.h"
#include "swarm/spline/trajectory_fit.h"

namespace swarm::agent {
namespace {

/// Records the states published; thread-safe like FastDdsTransport's publishing.
class RecordingTransport : public Transport {
 public:
  void publishTrajectory(const msg::Trajectory&) override {}
  void publishState(const msg::VehicleState& s) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    states_.push_back(s);
  }
  void publishObstacle(const msg::Obstacle&) override {}
  Inbox poll() override { return {}; }
  bool rejoin() override { return false; }
  std::vector<msg::VehicleState> states() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return states_;
  }

 private:
  std::mutex mutex_;
  std::vector<msg::VehicleState> states_;
};

constexpr double kT0 = 1000.0;

spline::BSpline straight() {
  spline::FitOptions f;
  f.v_max_mps = 1.0;
  f.a_max_mps2 = 1.0;
  return *spline::fitTimedSpline({Vec3(0, 0, 1), Vec3(10, 0, 1)}, f);
}

TEST(StateBeacon, SilentUntilToldThenAtTheStateRate) {
  RecordingTransport bus;
  StateBeacon beacon(bus, VehicleId(4), 20.0, SimClock(2.0));
  beacon.tick(kT0);
  EXPECT_TRUE(bus.states().empty()) << "nothing is announced before the vehicle has planned";
  beacon.standAt(Vec3(1, 2, 3), {msg::Phase::kNegotiating, 7, {VehicleId(2), VehicleId(5)}});
  beacon.tick(kT0);
  beacon.tick(kT0 + 0.02);  // within the 50 ms period
  beacon.tick(kT0 + 0.05);
  const std::vector<msg::VehicleState> s = bus.states();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].vehicle, VehicleId(4));
  EXPECT_DOUBLE_EQ(s[0].sent_wall_s, kT0);
  EXPECT_DOUBLE_EQ(s[1].sent_wall_s, kT0 + 0.05);
  EXPECT_TRUE(s[0].position_m.isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(s[0].velocity_mps_wall.isZero());
  EXPECT_EQ(s[0].phase, msg::Phase::kNegotiating);
  EXPECT_EQ(s[0].revision, 7u);
  EXPECT_EQ(s[0].heard, (std::vector<VehicleId>{VehicleId(2), VehicleId(5)}));
}

TEST(StateBeacon, FlyingBodyFollowsTheCurveOnTheSimulatedClockAndRestsAtItsEnd) {
  RecordingTransport bus;
  const SimClock clock(2.0);
  StateBeacon beacon(bus, VehicleId(1), 20.0, clock);
  const spline::BSpline c = straight();
  beacon.fly(c, kT0, {msg::Phase::kFlying, 3, {}});
  beacon.tick(kT0 + 1.0);
  const double end_wall = kT0 + c.tEnd() / 2.0;
  beacon.tick(end_wall + 5.0);
  beacon.update({msg::Phase::kArrived, 3, {}});
  beacon.tick(end_wall + 5.01);  // a phase change is announced at once
  const std::vector<msg::VehicleState> s = bus.states();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].flight_sim_s, 2.0);
  EXPECT_TRUE(s[0].position_m.isApprox(c.eval(2.0)));
  // Metres per wall second: twice the simulated speed at time scale 2.
  EXPECT_TRUE(s[0].velocity_mps_wall.isApprox(c.derivative(2.0, 1) * 2.0));
  EXPECT_DOUBLE_EQ(s[1].flight_sim_s, c.tEnd());
  EXPECT_TRUE(s[1].position_m.isApprox(Vec3(10, 0, 1)));
  EXPECT_EQ(s[2].phase, msg::Phase::kArrived);
  EXPECT_TRUE(s[2].velocity_mps_wall.isZero());
  EXPECT_TRUE(bodyOnCurve(c, 2.0).isApprox(s[0].position_m));
}

TEST(StateBeacon, ALateTickPublishesOnlyAnOverdueState) {
  RecordingTransport bus;
  StateBeacon beacon(bus, VehicleId(3), 20.0, SimClock(1.0));
  beacon.standAt(Vec3(0, 0, 1), {msg::Phase::kNegotiating, 0, {}});
  beacon.tick(kT0);              // the loop: due every 50 ms
  beacon.tick(kT0 + 0.12, 0.1);  // 70 ms overdue: not yet the heartbeat's turn
  EXPECT_EQ(bus.states().size(), 1u);
  beacon.tick(kT0 + 0.16, 0.1);  // 110 ms overdue: the loop is stalled, the heartbeat fills in
  EXPECT_EQ(bus.states().size(), 2u);
}

TEST(StateBeacon, HeartbeatThreadTicksWhileTheLoopUpdates) {
  RecordingTransport bus;
  StateBeacon beacon(bus, VehicleId(2), 20.0, SimClock(1.0));
  beacon.standAt(Vec3(0, 0, 1), {msg::Phase::kNegotiating, 0, {}});
  const spline::BSpline c = straight();
  // The heartbeat's clock: 400 ticks 50 ms apart, each due.
  std::thread heartbeat([&] {
    for (int i = 0; i < 400; ++i) beacon.tick(kT0 + 0.05 * i);
  });
  for (int i = 0; i < 200; ++i) {
    if (i % 2 == 0) {
      beacon.standAt(Vec3(0, 0, 1), {msg::Phase::kNegotiating, 0, {VehicleId(1)}});
    } else {
      beacon.fly(c, kT0, {msg::Phase::kNegotiating, static_cast<std::uint32_t>(i), {}});
    }
  }
  heartbeat.join();
  const std::vector<msg::VehicleState> s = bus.states();
  EXPECT_EQ(s.size(), 400u) << "every due tick publishes, whatever the loop does meanwhile";
  for (const msg::VehicleState& state : s) EXPECT_NEAR(state.position_m.z(), 1.0, 1e-9);
}

TEST(StateBeacon, RateMustBePositive) {
  RecordingTransport bus;
  EXPECT_THROW(StateBeacon(bus, VehicleId(1), 0.0, SimClock(1.0)), std::invalid_argument);
  EXPECT_THROW(StateBeacon(bus, VehicleId(1), std::nan(""), SimClock(1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::agent
