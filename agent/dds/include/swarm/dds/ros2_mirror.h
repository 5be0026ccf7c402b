#pragma once
/// Optional mirror of the swarm's state on ROS 2-named topics (issue 7), so ROS 2 users see the
/// swarm with their own tools (ros2 topic echo, RViz). Topics are unkeyed and follow the ROS 2
/// conventions: `rt/` prefix, types registered as ROS 2 names by `fastddsgen -typeros2`:
///   rt/swarm/vehicle_<id>/path  nav_msgs/Path         the vehicle's current trajectory
///   rt/swarm/vehicle_<id>/pose  geometry_msgs/PoseStamped  its latest flown state
///   rt/tf_static                tf2_msgs/TFMessage    map -> world (identity), so RViz's default
///                                                     fixed frame "map" shows the swarm
/// The generated ROS 2 types stay inside the implementation; the API takes domain types only.

#include <cstdint>
#include <memory>
#include <string>

#include "swarm/agent/transport.h"
#include "swarm/core/types.h"
#include "swarm/dds/options.h"

namespace swarm::dds {

/// Simulated seconds between two poses of a mirrored path.
inline constexpr double kRos2PathSampleStep_s = 0.5;
/// Most poses in one mirrored path; longer trajectories are sampled more coarsely.
inline constexpr int kRos2PathMaxPoses = 10000;
/// Coordinate frame of everything mirrored (the swarm's world frame).
inline constexpr const char* kRos2FrameId = "world";

/// Parent of kRos2FrameId in the mirror's static transform: RViz's default fixed frame.
inline constexpr const char* kRos2RootFrameId = "map";
/// The ROS 2 static transform topic, /tf_static on the wire.
inline constexpr const char* kRos2TfStaticTopic = "rt/tf_static";

/// ROS 2 topic of a vehicle's path, "rt/swarm/vehicle_<id>/path".
std::string ros2PathTopic(VehicleId vehicle);
/// ROS 2 topic of a vehicle's pose, "rt/swarm/vehicle_<id>/pose".
std::string ros2PoseTopic(VehicleId vehicle);

/// Republishes trajectories and states as ROS 2 messages on its own participant, which joins
/// the domain exactly as the swarm's transport does (same options, XML profile and
/// applyParticipantOptions). On creation it publishes tf_static once: kRos2RootFrameId ->
/// kRos2FrameId, identity, stamp 0 (static transforms hold at all times), RELIABLE,
/// TRANSIENT_LOCAL, KEEP_LAST 1 as ROS 2's static broadcaster, so late subscribers get it.
/// Writers are created lazily per vehicle. Paths are RELIABLE,
/// TRANSIENT_LOCAL, KEEP_LAST 1 (late ROS 2 subscribers asking for transient local get the
/// current path); poses RELIABLE, VOLATILE, KEEP_LAST 1 (match reliable and best-effort
/// readers). Not thread-safe: call publish() from one thread.
class Ros2Mirror {
 public:
  /// Creates the participant and publishes tf_static. Throws std::invalid_argument for invalid
  /// options and std::runtime_error naming the failing Fast DDS step.
  explicit Ros2Mirror(const DdsOptions& options);
  ~Ros2Mirror();
  Ros2Mirror(const Ros2Mirror&) = delete;
  Ros2Mirror& operator=(const Ros2Mirror&) = delete;

  /// Publishes each trajectory as a Path (the spline sampled every kRos2PathSampleStep_s
  /// simulated seconds plus its end point; header and pose stamps are the wall times the
  /// samples are flown, header stamp = start_wall_s; frame kRos2FrameId) and each state as a
  /// PoseStamped (stamp = sent_wall_s, identity orientation). Trajectories whose spline is invalid
  /// are skipped and counted. Throws std::runtime_error only if creating a vehicle's writer
  /// fails (middleware setup); failed writes are counted, never thrown.
  void publish(const agent::Inbox& in);

  /// Trajectories skipped because their spline data was invalid.
  std::uint64_t skippedTrajectories() const;
  /// Writes Fast DDS refused.
  std::uint64_t failedWrites() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::dds
