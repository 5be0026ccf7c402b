/// A plain Fast DDS subscriber, with its own participant and only ROS 2 topic and type names,
/// receives the Path, PoseStamped and tf_static a swarm::dds::Ros2Mirror publishes (issues 7, 17).

#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <optional>
#include <string>
#include <thread>

#include "ros2_msgs.h"
#include "ros2_msgsPubSubTypes.h"
#include "swarm/dds/ros2_mirror.h"
#include "swarm/spline/bspline.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

constexpr int kPathDomain = 163;
constexpr int kPoseDomain = 164;
constexpr int kTfDomain = 165;
constexpr auto kWait = std::chrono::seconds(10);

/// A subscriber that knows nothing of the swarm: own participant, one topic, one reader
/// (RELIABLE, KEEP_LAST 1; TRANSIENT_LOCAL as a latched ROS 2 subscription, else VOLATILE as
/// ROS 2's default subscription).
template <typename PubSubType>
class PlainReader {
 public:
  PlainReader(int domain, const std::string& topic_name, bool latched) : type_(new PubSubType()) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT);
    if (participant_ == nullptr) {
      ADD_FAILURE() << "creating the plain participant failed";
      return;
    }
    EXPECT_EQ(type_.register_type(participant_), ReturnCode::RETCODE_OK);
    topic_ = participant_->create_topic(topic_name, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (topic_ == nullptr || subscriber_ == nullptr) {
      ADD_FAILURE() << "creating the plain topic or subscriber failed";
      return;
    }
    fdds::DataReaderQos rqos = subscriber_->get_default_datareader_qos();
    rqos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    rqos.durability().kind =
        latched ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    rqos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rqos.history().depth = 1;
    reader_ = subscriber_->create_datareader(topic_, rqos);
    if (reader_ == nullptr) {
      ADD_FAILURE() << "creating the plain reader failed";
    }
  }

  ~PlainReader() {
    if (participant_ == nullptr) {
      return;
    }
    EXPECT_EQ(participant_->delete_contained_entities(), ReturnCode::RETCODE_OK);
    EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_),
              ReturnCode::RETCODE_OK);
  }

  PlainReader(const PlainReader&) = delete;
  PlainReader& operator=(const PlainReader&) = delete;

  std::string typeName() const { return type_.get_type_name(); }

  /// True once a writer matched, within `timeout`.
  bool waitMatched(std::chrono::steady_clock::duration timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      fdds::SubscriptionMatchedStatus status;
      if (reader_ != nullptr &&
          reader_->get_subscription_matched_status(status) == ReturnCode::RETCODE_OK &&
          status.current_count > 0) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  /// The first valid sample taken within `timeout`, if any.
  template <typename Message>
  std::optional<Message> take(std::chrono::steady_clock::duration timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (reader_ != nullptr && std::chrono::steady_clock::now() < deadline) {
      if (reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100000000))) {
        Message m;
        fdds::SampleInfo info;
        if (reader_->take_next_sample(&m, &info) == ReturnCode::RETCODE_OK && info.valid_data) {
          return m;
        }
      }
    }
    return std::nullopt;
  }

 private:
  fdds::TypeSupport type_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* topic_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

/// A cubic clamped trajectory of vehicle 3 over 4.2 simulated seconds (not a multiple of the
/// 0.5 s sampling step, so the end point is an extra sample).
swarm::msg::Trajectory syntheticTrajectory() {
  swarm::msg::Trajectory t;
  t.vehicle = swarm::VehicleId(3);
  t.revision = 2;
  t.degree = 3;
  t.control_points = {swarm::Vec3(0.0, 0.0, 1.0), swarm::Vec3(1.0, 2.0, 1.5),
                      swarm::Vec3(3.0, 2.5, 2.0), swarm::Vec3(4.0, 1.0, 2.0),
                      swarm::Vec3(6.0, 0.5, 1.0)};
  t.knots = {1.0, 1.0, 1.0, 1.0, 3.0, 5.2, 5.2, 5.2, 5.2};
  t.start_wall_s = 1700000000.25;
  t.time_scale = 2.0;
  return t;
}

swarm::Vec3 toVec(const geometry_msgs::msg::Point& p) { return swarm::Vec3(p.x(), p.y(), p.z()); }

TEST(Ros2Mirror, PlainSubscriberReceivesPathWithRosNames) {
  PlainReader<nav_msgs::msg::PathPubSubType> reader(kPathDomain, "rt/swarm/vehicle_3/path", true);
  EXPECT_EQ(reader.typeName(), "nav_msgs::msg::dds_::Path_");
  EXPECT_EQ(swarm::dds::ros2PathTopic(swarm::VehicleId(3)), "rt/swarm/vehicle_3/path");

  swarm::dds::DdsOptions options;
  options.domain_id = kPathDomain;
  options.participant_name = "ros2_mirror_test";
  swarm::dds::Ros2Mirror mirror(options);
  const swarm::msg::Trajectory t = syntheticTrajectory();
  swarm::agent::Inbox in;
  in.trajectories.push_back(t);
  mirror.publish(in);

  ASSERT_TRUE(reader.waitMatched(kWait)) << "the mirror's path writer never matched";
  const std::optional<nav_msgs::msg::Path> path = reader.take<nav_msgs::msg::Path>(kWait);
  ASSERT_TRUE(path.has_value()) << "no path received within the wait";
  EXPECT_EQ(mirror.failedWrites(), 0u);
  EXPECT_EQ(mirror.skippedTrajectories(), 0u);

  const swarm::spline::BSpline curve(3, t.control_points, t.knots);
  // 4.2 s sampled every 0.5 s: offsets 0, 0.5, ..., 4.0 and the end point 4.2.
  ASSERT_EQ(path->poses().size(), 10u);
  EXPECT_EQ(path->header().frame_id(), "world");
  EXPECT_EQ(path->header().stamp().sec(), 1700000000);
  EXPECT_EQ(path->header().stamp().nanosec(), 250000000u);
  const geometry_msgs::msg::PoseStamped& first = path->poses().front();
  const geometry_msgs::msg::PoseStamped& last = path->poses().back();
  EXPECT_TRUE(toVec(first.pose().position()).isApprox(curve.eval(curve.tBegin()), 1e-12));
  EXPECT_TRUE(toVec(last.pose().position()).isApprox(curve.eval(curve.tEnd()), 1e-12));
  EXPECT_TRUE(toVec(first.pose().position()).isApprox(t.control_points.front(), 1e-12));
  EXPECT_TRUE(toVec(last.pose().position()).isApprox(t.control_points.back(), 1e-12));
  EXPECT_EQ(last.pose().orientation().w(), 1.0);
  // The end is flown 4.2 simulated s = 2.1 wall s after the start.
  EXPECT_EQ(last.header().stamp().sec(), 1700000002);
  EXPECT_NEAR(last.header().stamp().nanosec(), 350000000u, 1000u);
}

TEST(Ros2Mirror, PlainSubscriberReceivesPoseWithRosNames) {
  PlainReader<geometry_msgs::msg::PoseStampedPubSubType> reader(kPoseDomain,
                                                                "rt/swarm/vehicle_3/pose", false);
  EXPECT_EQ(reader.typeName(), "geometry_msgs::msg::dds_::PoseStamped_");

  swarm::dds::DdsOptions options;
  options.domain_id = kPoseDomain;
  swarm::dds::Ros2Mirror mirror(options);
  swarm::msg::VehicleState s;
  s.vehicle = swarm::VehicleId(3);
  s.sent_wall_s = 1700000001.5;
  s.position_m = swarm::Vec3(1.0, -2.0, 3.5);
  swarm::agent::Inbox in;
  in.states.push_back(s);
  mirror.publish(in);  // creates the (volatile) writer; this first sample may predate the match
  ASSERT_TRUE(reader.waitMatched(kWait)) << "the mirror's pose writer never matched";
  std::optional<geometry_msgs::msg::PoseStamped> pose;
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while (!pose && std::chrono::steady_clock::now() < deadline) {
    mirror.publish(in);
    pose = reader.take<geometry_msgs::msg::PoseStamped>(std::chrono::milliseconds(500));
  }
  ASSERT_TRUE(pose.has_value()) << "no pose received within the wait";
  EXPECT_TRUE(toVec(pose->pose().position()).isApprox(s.position_m, 1e-12));
  EXPECT_EQ(pose->pose().orientation().w(), 1.0);
  EXPECT_EQ(pose->header().stamp().sec(), 1700000001);
  EXPECT_EQ(pose->header().stamp().nanosec(), 500000000u);
  EXPECT_EQ(pose->header().frame_id(), "world");
}

TEST(Ros2Mirror, LateSubscriberReceivesTfStaticMapToWorld) {
  swarm::dds::DdsOptions options;
  options.domain_id = kTfDomain;
  swarm::dds::Ros2Mirror mirror(options);  // publishes tf_static before anyone listens
  // A latched subscriber that joins afterwards, as RViz's tf listener does.
  PlainReader<tf2_msgs::msg::TFMessagePubSubType> reader(kTfDomain, "rt/tf_static", true);
  EXPECT_EQ(reader.typeName(), "tf2_msgs::msg::dds_::TFMessage_");
  ASSERT_TRUE(reader.waitMatched(kWait)) << "the mirror's tf_static writer never matched";
  const std::optional<tf2_msgs::msg::TFMessage> tf = reader.take<tf2_msgs::msg::TFMessage>(kWait);
  ASSERT_TRUE(tf.has_value()) << "no tf_static received within the wait";
  ASSERT_EQ(tf->transforms().size(), 1u);
  const geometry_msgs::msg::TransformStamped& t = tf->transforms().front();
  EXPECT_EQ(t.header().frame_id(), "map");
  EXPECT_EQ(t.child_frame_id(), "world");
  EXPECT_EQ(t.transform().translation().x(), 0.0);
  EXPECT_EQ(t.transform().translation().y(), 0.0);
  EXPECT_EQ(t.transform().translation().z(), 0.0);
  EXPECT_EQ(t.transform().rotation().w(), 1.0);
  EXPECT_EQ(t.transform().rotation().x(), 0.0);
  EXPECT_EQ(mirror.failedWrites(), 0u);
}

TEST(Ros2Mirror, InvalidTrajectoryIsSkippedNotThrown) {
  swarm::dds::DdsOptions options;
  options.domain_id = kPoseDomain;
  swarm::dds::Ros2Mirror mirror(options);
  swarm::msg::Trajectory t = syntheticTrajectory();
  t.knots.pop_back();
  swarm::agent::Inbox in;
  in.trajectories.push_back(t);
  EXPECT_NO_THROW(mirror.publish(in));
  EXPECT_EQ(mirror.skippedTrajectories(), 1u);
}

TEST(Ros2Mirror, InvalidOptionsThrow) {
  swarm::dds::DdsOptions options;
  options.domain_id = -1;
  EXPECT_ANY_THROW(swarm::dds::Ros2Mirror mirror(options));
}

}  // namespace
