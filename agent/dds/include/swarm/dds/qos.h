#pragma once
/// QoS of the swarm's DDS entities, built in one place so the transport, the XML profiles in
/// configs/dds/ and the tests that check they agree all use the same definitions.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

#include "swarm/dds/options.h"

namespace swarm::dds {

/// Name of the participant profile read from DdsOptions::profiles_file.
inline constexpr const char* kParticipantProfile = "swarm_participant";
/// Names of the entity profiles read from the same file (optional base of each entity's QoS).
inline constexpr const char* kTrajectoryWriterProfile = "trajectory_writer";
inline constexpr const char* kTrajectoryReaderProfile = "trajectory_reader";
inline constexpr const char* kStateWriterProfile = "state_writer";
inline constexpr const char* kStateReaderProfile = "state_reader";
inline constexpr const char* kObstacleWriterProfile = "obstacle_writer";
inline constexpr const char* kObstacleReaderProfile = "obstacle_reader";

/// History depth per vehicle of the best-effort state topic.
inline constexpr int kStateDepth = 4;
/// Most vehicles (and obstacles) one reader keeps instances for; sizes resource limits, as
/// Fast DDS's default of 10 instances would silently cap the swarm.
inline constexpr int kMaxInstances = 1024;
/// Heartbeat period of the reliable (trajectory and obstacle) writers: how often a lost
/// sample's repair can start (see fastRepair in qos.cpp).
inline constexpr double kReliableHeartbeatPeriodS = 0.1;

/// Applies the options to a base participant QoS (from XML or Fast DDS defaults): name,
/// participant lease, transport and discovery (see DdsOptions for precedence). Throws
/// std::invalid_argument for unparsable peer or server addresses.
void applyParticipantOptions(const DdsOptions& options,
                             eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Sends every Fast DDS log line to stderr (once per process). Fast DDS 2.9's default consumer
/// writes them to stdout from its own thread, where they interleave mid-line with the JSON and
/// closing lines our tools print there.
void logFastDdsToStderr();

/// The participant QoS every swarm participant joins with: the file's participant profile when
/// options.profiles_file is set (loading it), else Fast DDS's default, then
/// applyParticipantOptions. Calls logFastDdsToStderr first. Throws std::runtime_error naming the
/// step Fast DDS refused.
eprosima::fastdds::dds::DomainParticipantQos participantQosFor(const DdsOptions& options);

/// Trajectory writer contract: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, AUTOMATIC liveliness,
/// heartbeats every kReliableHeartbeatPeriodS.
void applyTrajectoryWriterQos(const DdsOptions& options,
                              eprosima::fastdds::dds::DataWriterQos& qos);
/// Trajectory reader contract: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per vehicle.
void applyTrajectoryReaderQos(const DdsOptions& options,
                              eprosima::fastdds::dds::DataReaderQos& qos);
/// State writer: BEST_EFFORT, VOLATILE, KEEP_LAST kStateDepth.
void applyStateWriterQos(const DdsOptions& options, eprosima::fastdds::dds::DataWriterQos& qos);
/// State reader: BEST_EFFORT, VOLATILE, KEEP_LAST kStateDepth per vehicle.
void applyStateReaderQos(const DdsOptions& options, eprosima::fastdds::dds::DataReaderQos& qos);
/// Obstacle writer: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per obstacle id, heartbeats every
/// kReliableHeartbeatPeriodS.
void applyObstacleWriterQos(const DdsOptions& options, eprosima::fastdds::dds::DataWriterQos& qos);
/// Obstacle reader: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per obstacle id.
void applyObstacleReaderQos(const DdsOptions& options, eprosima::fastdds::dds::DataReaderQos& qos);

}  // namespace swarm::dds
