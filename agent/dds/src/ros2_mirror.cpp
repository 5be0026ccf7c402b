#include "swarm/dds/ros2_mirror.h"

#include "return_codes.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "ros2_msgs.h"
#include "ros2_msgsPubSubTypes.h"
#include "swarm/core/sim_clock.h"
#include "swarm/dds/qos.h"
#include "swarm/spline/bspline.h"

namespace swarm::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

using detail::check;
using detail::require;
const auto report = detail::reportTeardown;

/// builtin_interfaces/Time of a UNIX time in seconds (nanoseconds rounded, carried into sec).
builtin_interfaces::msg::Time toRosTime(double unix_s) {
  double sec = std::floor(unix_s);
  auto nanosec = static_cast<std::int64_t>(std::llround((unix_s - sec) * 1e9));
  if (nanosec >= 1000000000) {
    sec += 1.0;
    nanosec -= 1000000000;
  }
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(sec));
  t.nanosec(static_cast<std::uint32_t>(nanosec));
  return t;
}

/// A stamped pose in the world frame with identity orientation.
geometry_msgs::msg::PoseStamped toRosPose(const Vec3& p_world, double unix_s) {
  geometry_msgs::msg::PoseStamped ps;
  ps.header().stamp(toRosTime(unix_s));
  ps.header().frame_id(kRos2FrameId);
  ps.pose().position().x(p_world.x());
  ps.pose().position().y(p_world.y());
  ps.pose().position().z(p_world.z());
  ps.pose().orientation().x(0.0);
  ps.pose().orientation().y(0.0);
  ps.pose().orientation().z(0.0);
  ps.pose().orientation().w(1.0);
  return ps;
}

/// The trajectory's spline sampled every kRos2PathSampleStep_s simulated seconds (coarser if
/// that would exceed kRos2PathMaxPoses) plus its end point, stamped with wall flight times.
nav_msgs::msg::Path toRosPath(const msg::Trajectory& t, const spline::BSpline& curve) {
  nav_msgs::msg::Path path;
  path.header().stamp(toRosTime(t.start_wall_s));
  path.header().frame_id(kRos2FrameId);
  const double duration_s = curve.duration();
  const double step_s =
      std::max(kRos2PathSampleStep_s, duration_s / static_cast<double>(kRos2PathMaxPoses - 1));
  const auto intervals = static_cast<std::size_t>(std::ceil(duration_s / step_s));
  const double scale = t.time_scale > 0.0 ? t.time_scale : 1.0;
  path.poses().reserve(intervals + 1);
  for (std::size_t i = 0; i <= intervals; ++i) {
    const double offset_s = std::min(static_cast<double>(i) * step_s, duration_s);
    const double u = curve.tBegin() + offset_s;
    path.poses().push_back(
        toRosPose(curve.eval(u), t.start_wall_s + SimClock(scale).toWall_s(offset_s)));
  }
  return path;
}

/// The mirror's one static transform: root -> world, identity, stamp 0.
tf2_msgs::msg::TFMessage staticTransform() {
  geometry_msgs::msg::TransformStamped t;
  t.header().stamp(toRosTime(0.0));
  t.header().frame_id(kRos2RootFrameId);
  t.child_frame_id(kRos2FrameId);
  t.transform().rotation().w(1.0);
  tf2_msgs::msg::TFMessage m;
  m.transforms().push_back(t);
  return m;
}

}  // namespace

std::string ros2PathTopic(VehicleId vehicle) {
  return "rt/swarm/vehicle_" + std::to_string(vehicle.value()) + "/path";
}

std::string ros2PoseTopic(VehicleId vehicle) {
  return "rt/swarm/vehicle_" + std::to_string(vehicle.value()) + "/pose";
}

/// Owns the participant, publisher, the two registered types and per-vehicle topics/writers.
class Ros2Mirror::Impl {
 public:
  explicit Impl(const DdsOptions& options) : options_(options) {
    try {
      setUp();
    } catch (...) {
      tearDown();
      throw;
    }
  }
  ~Impl() { tearDown(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void publish(const agent::Inbox& in) {
    for (const msg::Trajectory& t : in.trajectories) {
      if (!spline::BSpline::validate(t.degree, t.control_points, t.knots).empty() ||
          !std::isfinite(t.start_wall_s) || !std::isfinite(t.time_scale)) {
        ++skipped_trajectories_;
        continue;
      }
      const spline::BSpline curve(t.degree, t.control_points, t.knots);
      nav_msgs::msg::Path path = toRosPath(t, curve);
      write(writerFor(path_writers_, ros2PathTopic(t.vehicle), path_type_, true), &path);
    }
    for (const msg::VehicleState& s : in.states) {
      geometry_msgs::msg::PoseStamped pose = toRosPose(s.position_m, s.sent_wall_s);
      write(writerFor(pose_writers_, ros2PoseTopic(s.vehicle), pose_type_, false), &pose);
    }
  }

  std::uint64_t skipped_trajectories_ = 0;
  std::uint64_t failed_writes_ = 0;

 private:
  /// A vehicle's topic and its writer.
  struct Endpoint {
    fdds::Topic* topic = nullptr;
    fdds::DataWriter* writer = nullptr;
  };

  void setUp() {
    options_.validate();
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    DdsOptions joined = options_;
    joined.participant_name =
        options_.participant_name.empty() ? "ros2_mirror" : options_.participant_name;
    const fdds::DomainParticipantQos pqos = participantQosFor(joined);
    participant_ = require(
        factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain_id), pqos),
        "creating the participant on domain " + std::to_string(options_.domain_id));
    path_type_ = fdds::TypeSupport(new nav_msgs::msg::PathPubSubType());
    pose_type_ = fdds::TypeSupport(new geometry_msgs::msg::PoseStampedPubSubType());
    check(path_type_.register_type(participant_), "registering nav_msgs/Path");
    check(pose_type_.register_type(participant_), "registering geometry_msgs/PoseStamped");
    publisher_ = require(participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT),
                         "creating the publisher");
    tf_type_ = fdds::TypeSupport(new tf2_msgs::msg::TFMessagePubSubType());
    check(tf_type_.register_type(participant_), "registering tf2_msgs/TFMessage");
    tf2_msgs::msg::TFMessage tf = staticTransform();
    write(writerFor(tf_writers_, kRos2TfStaticTopic, tf_type_, true), &tf);
  }

  /// The writer of `topic_name`, created on first use: RELIABLE, KEEP_LAST 1, TRANSIENT_LOCAL
  /// if `latched` else VOLATILE.
  fdds::DataWriter* writerFor(std::map<std::string, Endpoint>& endpoints,
                              const std::string& topic_name, const fdds::TypeSupport& type,
                              bool latched) {
    auto it = endpoints.find(topic_name);
    if (it != endpoints.end()) {
      return it->second.writer;
    }
    Endpoint& e = endpoints[topic_name];
    e.topic = require(
        participant_->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT),
        "creating topic '" + topic_name + "'");
    fdds::DataWriterQos wqos = publisher_->get_default_datawriter_qos();
    wqos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wqos.durability().kind =
        latched ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    wqos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wqos.history().depth = 1;
    e.writer = require(publisher_->create_datawriter(e.topic, wqos),
                       "creating the writer of '" + topic_name + "'");
    return e.writer;
  }

  void write(fdds::DataWriter* writer, void* sample) {
    if (writer->write(sample, fdds::HANDLE_NIL) != ReturnCode::RETCODE_OK) {
      ++failed_writes_;
    }
  }

  void tearDown() {
    if (participant_ == nullptr) {
      return;
    }
    for (auto* endpoints : {&path_writers_, &pose_writers_, &tf_writers_}) {
      for (auto& [name, e] : *endpoints) {
        if (e.writer != nullptr) {
          report(publisher_->delete_datawriter(e.writer), "a writer");
        }
        if (e.topic != nullptr) {
          report(participant_->delete_topic(e.topic), "a topic");
        }
      }
      endpoints->clear();
    }
    if (publisher_ != nullptr) {
      report(participant_->delete_publisher(publisher_), "the publisher");
      publisher_ = nullptr;
    }
    report(fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_),
           "the participant");
    participant_ = nullptr;
  }

  DdsOptions options_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::TypeSupport path_type_;
  fdds::TypeSupport pose_type_;
  fdds::TypeSupport tf_type_;
  std::map<std::string, Endpoint> path_writers_;
  std::map<std::string, Endpoint> pose_writers_;
  std::map<std::string, Endpoint> tf_writers_;  ///< the one tf_static writer
};

Ros2Mirror::Ros2Mirror(const DdsOptions& options) : impl_(std::make_unique<Impl>(options)) {}

Ros2Mirror::~Ros2Mirror() = default;

void Ros2Mirror::publish(const agent::Inbox& in) { impl_->publish(in); }

std::uint64_t Ros2Mirror::skippedTrajectories() const { return impl_->skipped_trajectories_; }

std::uint64_t Ros2Mirror::failedWrites() const { return impl_->failed_writes_; }

}  // namespace swarm::dds
