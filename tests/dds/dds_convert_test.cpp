/// Conversion between domain and wire types: round trip through real CDR bytes, and
/// structural rejection of malformed wire samples (never an exception).

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "support/synthetic.h"
#include "swarm/dds/convert.h"
#include "swarm/dds/wire_size.h"
#include "swarmPubSubTypes.h"

namespace swarm::dds {
namespace {

/// Serializes a wire value into CDR bytes exactly as the DataWriter does, then back.
template <typename Wire, typename PubSub>
Wire throughCdr(const Wire& in) {
  PubSub type;
  Wire copy = in;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  EXPECT_TRUE(type.serialize(&copy, &payload));
  Wire out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

TEST(DdsConvert, TrajectoryRoundTripsThroughCdrBytes) {
  const msg::Trajectory t = testing::syntheticTrajectory(7, 3, 40);
  const auto wire = throughCdr<swarm_idl::Trajectory, swarm_idl::TrajectoryPubSubType>(toWire(t));
  const auto back = fromWire(wire);
  ASSERT_TRUE(back) << back.error;
  EXPECT_TRUE(testing::sameTrajectory(t, *back.value));
}

TEST(DdsConvert, StateRoundTripsThroughCdrBytes) {
  msg::VehicleState s;
  s.vehicle = VehicleId(4);
  s.sent_wall_s = 1.7e9 + 0.125;
  s.flight_sim_s = 12.5;
  s.position_m = Vec3(1.0, -2.0, 3.5);
  s.velocity_mps_wall = Vec3(0.1, 0.2, -0.3);
  s.phase = msg::Phase::kHolding;
  s.revision = 9;
  const auto wire =
      throughCdr<swarm_idl::VehicleState, swarm_idl::VehicleStatePubSubType>(toWire(s));
  const auto back = fromWire(wire);
  ASSERT_TRUE(back) << back.error;
  EXPECT_EQ(back.value->vehicle, s.vehicle);
  EXPECT_EQ(back.value->sent_wall_s, s.sent_wall_s);
  EXPECT_EQ(back.value->flight_sim_s, s.flight_sim_s);
  EXPECT_EQ(back.value->position_m, s.position_m);
  EXPECT_EQ(back.value->velocity_mps_wall, s.velocity_mps_wall);
  EXPECT_EQ(back.value->phase, s.phase);
  EXPECT_EQ(back.value->revision, s.revision);
}

TEST(DdsConvert, ObstacleRoundTripsThroughCdrBytes) {
  msg::Obstacle o;
  o.id = 77;
  o.kind = msg::ObstacleKind::kDynamic;
  o.shape = msg::ObstacleShape::kCylinder;
  o.position_m = Vec3(5, 6, 0);
  o.size_m = Vec3(0.5, 0, 3);
  o.velocity_mps = Vec3(0.5, 0, 0);
  o.observed_wall_s = 1.7e9;
  o.lifetime_wall_s = 4.0;
  o.withdrawn = true;
  const auto wire = throughCdr<swarm_idl::Obstacle, swarm_idl::ObstaclePubSubType>(toWire(o));
  const auto back = fromWire(wire);
  ASSERT_TRUE(back) << back.error;
  EXPECT_EQ(back.value->id, o.id);
  EXPECT_EQ(back.value->kind, o.kind);
  EXPECT_EQ(back.value->shape, o.shape);
  EXPECT_EQ(back.value->position_m, o.position_m);
  EXPECT_EQ(back.value->size_m, o.size_m);
  EXPECT_EQ(back.value->velocity_mps, o.velocity_mps);
  EXPECT_EQ(back.value->observed_wall_s, o.observed_wall_s);
  EXPECT_EQ(back.value->lifetime_wall_s, o.lifetime_wall_s);
  EXPECT_EQ(back.value->withdrawn, o.withdrawn);
}

TEST(DdsConvert, NonFiniteValuesPassStructuralDecodingUnchanged) {
  // Semantic validation is the validator's job: the converter must not hide or alter NaN.
  msg::Trajectory t = testing::syntheticTrajectory(1, 1);
  t.knots[2] = std::numeric_limits<double>::quiet_NaN();
  const auto back = fromWire(toWire(t));
  ASSERT_TRUE(back) << back.error;
  EXPECT_TRUE(std::isnan(back.value->knots[2]));
}

TEST(DdsConvert, RejectsUnsetFormatVersion) {
  swarm_idl::Trajectory w = toWire(testing::syntheticTrajectory(1, 1));
  w.format_version(0);
  const auto d = fromWire(w);
  EXPECT_FALSE(d);
  EXPECT_EQ(d.error, "format_version 0");
}

TEST(DdsConvert, RejectsOutOfRangeEnums) {
  swarm_idl::Trajectory t = toWire(testing::syntheticTrajectory(1, 1));
  t.status(99);
  EXPECT_EQ(fromWire(t).error, "status 99 out of range");

  swarm_idl::VehicleState s = toWire(msg::VehicleState{});
  s.phase(6);
  EXPECT_EQ(fromWire(s).error, "phase 6 out of range");

  swarm_idl::Obstacle o = toWire(msg::Obstacle{});
  o.kind(2);
  EXPECT_EQ(fromWire(o).error, "kind 2 out of range");
  o.kind(0);
  o.shape(3);
  EXPECT_EQ(fromWire(o).error, "shape 3 out of range");
}

TEST(DdsConvert, RejectsOversizeSequencesFromTheWire) {
  swarm_idl::Trajectory w = toWire(testing::syntheticTrajectory(1, 1));
  w.control_points().resize(swarm_idl::kMaxControlPoints + 1);
  EXPECT_EQ(fromWire(w).error, "4097 control points exceed 4096");
  w = toWire(testing::syntheticTrajectory(1, 1));
  w.roadmap_digest(std::string(kMaxDigestChars + 1, 'a'));
  EXPECT_EQ(fromWire(w).error, "roadmap digest longer than 128");
}

TEST(DdsConvert, EncodingOversizeTrajectoryIsMisuse) {
  msg::Trajectory t = testing::syntheticTrajectory(3, 1);
  t.control_points.resize(swarm_idl::kMaxControlPoints + 1, Vec3::Zero());
  EXPECT_THROW(toWire(t), std::invalid_argument);
}

TEST(DdsConvert, TruncatedCdrPayloadFailsWithoutThrowing) {
  swarm_idl::TrajectoryPubSubType type;
  swarm_idl::Trajectory w = toWire(testing::syntheticTrajectory(2, 1, 30));
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&w)());
  ASSERT_TRUE(type.serialize(&w, &payload));
  payload.length = payload.length / 2;
  swarm_idl::Trajectory out;
  EXPECT_FALSE(type.deserialize(&payload, &out));
}

TEST(DdsConvert, SerializedSizeCountsHeaderAndBody) {
  // 4 encapsulation bytes + CDR body; the body grows by 24 bytes per control point and
  // 8 per knot, so one more control point (and knot) adds exactly 32 bytes.
  const std::size_t a = serializedSize(testing::syntheticTrajectory(1, 1, 20));
  const std::size_t b = serializedSize(testing::syntheticTrajectory(1, 1, 21));
  EXPECT_EQ(b - a, 32u);
  swarm_idl::Trajectory w = toWire(testing::syntheticTrajectory(1, 1, 20));
  EXPECT_EQ(a, 4 + swarm_idl::Trajectory::getCdrSerializedSize(w));
}

}  // namespace
}  // namespace swarm::dds
