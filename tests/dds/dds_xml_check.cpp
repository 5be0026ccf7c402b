/// dds_xml_check FILE: loads a Fast DDS XML profile file the way FastDdsTransport does and
/// checks that its profiles agree with the QoS the code applies (agent/dds/src/qos.cpp).
/// Prints one line per disagreement; exit 0 when the file loads and agrees, 1 otherwise.
/// A separate process per file, because Fast DDS keeps loaded profile names process-wide.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "swarm/dds/qos.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

int g_failures = 0;

void expect(bool ok, const std::string& what) {
  if (!ok) {
    ++g_failures;
    std::printf("MISMATCH %s\n", what.c_str());
  }
}

bool near(const eprosima::fastrtps::Duration_t& a, const eprosima::fastrtps::Duration_t& b) {
  if (a == eprosima::fastrtps::c_TimeInfinite || b == eprosima::fastrtps::c_TimeInfinite) {
    return a == b;
  }
  return std::fabs(a.to_ns() - b.to_ns()) < 1e3;
}

/// The policies the code owns must be unchanged by re-applying the code's QoS.
template <typename Qos>
void compareEntity(const std::string& name, const Qos& xml, const Qos& code) {
  expect(xml.reliability().kind == code.reliability().kind, name + " reliability");
  expect(xml.durability().kind == code.durability().kind, name + " durability");
  expect(xml.history().kind == code.history().kind, name + " history kind");
  expect(xml.history().depth == code.history().depth, name + " history depth");
  expect(xml.liveliness().kind == code.liveliness().kind, name + " liveliness kind");
  expect(near(xml.liveliness().lease_duration, code.liveliness().lease_duration),
         name + " liveliness lease");
  expect(xml.resource_limits().max_instances == code.resource_limits().max_instances,
         name + " max_instances");
  expect(xml.resource_limits().max_samples == code.resource_limits().max_samples,
         name + " max_samples");
  expect(xml.resource_limits().max_samples_per_instance ==
             code.resource_limits().max_samples_per_instance,
         name + " max_samples_per_instance");
  expect(xml.endpoint().history_memory_policy == code.endpoint().history_memory_policy,
         name + " history memory policy");
  expect(xml.data_sharing().kind() == code.data_sharing().kind(), name + " data sharing");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dds_xml_check FILE\n");
    return 2;
  }
  const std::string file = argv[1];
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != ReturnCode::RETCODE_OK) {
    std::printf("LOAD FAILED %s\n", file.c_str());
    return 1;
  }
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile(swarm::dds::kParticipantProfile, pqos) !=
      ReturnCode::RETCODE_OK) {
    std::printf("MISSING participant profile %s\n", swarm::dds::kParticipantProfile);
    return 1;
  }
  // The mode the file describes decides which options it must agree with.
  swarm::dds::DdsOptions options;
  options.transport = pqos.transport().use_builtin_transports ? "builtin" : "udp";
  const auto& disc = pqos.wire_protocol().builtin.discovery_config;
  fdds::DomainParticipantQos code_pqos = pqos;
  swarm::dds::applyParticipantOptions(options, code_pqos);
  expect(near(disc.leaseDuration, code_pqos.wire_protocol().builtin.discovery_config.leaseDuration),
         "participant lease");
  expect(near(disc.leaseDuration_announcementperiod,
              code_pqos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod),
         "participant lease announcement");
  if (disc.discoveryProtocol == eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT) {
    eprosima::fastrtps::rtps::GuidPrefix_t id0;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, id0);
    expect(disc.m_DiscoveryServers.size() == 1 && disc.m_DiscoveryServers.front().guidPrefix == id0,
           "discovery server is server id 0");
  }

  // Entity profiles need a participant to be read; a disabled-by-domain one is enough.
  fdds::DomainParticipant* participant = factory->create_participant(
      230, fdds::PARTICIPANT_QOS_DEFAULT, nullptr, fdds::StatusMask::none());
  if (participant == nullptr) {
    std::printf("cannot create a participant\n");
    return 1;
  }
  fdds::Publisher* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  auto writer = [&](const char* profile, auto apply) {
    fdds::DataWriterQos xml;
    if (pub->get_datawriter_qos_from_profile(profile, xml) != ReturnCode::RETCODE_OK) {
      expect(false, std::string("profile ") + profile + " present");
      return;
    }
    fdds::DataWriterQos code = xml;
    apply(options, code);
    compareEntity(profile, xml, code);
    expect(near(xml.reliable_writer_qos().times.heartbeatPeriod,
                code.reliable_writer_qos().times.heartbeatPeriod),
           std::string(profile) + " heartbeat period");
  };
  auto reader = [&](const char* profile, auto apply) {
    fdds::DataReaderQos xml;
    if (sub->get_datareader_qos_from_profile(profile, xml) != ReturnCode::RETCODE_OK) {
      expect(false, std::string("profile ") + profile + " present");
      return;
    }
    fdds::DataReaderQos code = xml;
    apply(options, code);
    compareEntity(profile, xml, code);
  };
  writer(swarm::dds::kTrajectoryWriterProfile, swarm::dds::applyTrajectoryWriterQos);
  reader(swarm::dds::kTrajectoryReaderProfile, swarm::dds::applyTrajectoryReaderQos);
  writer(swarm::dds::kStateWriterProfile, swarm::dds::applyStateWriterQos);
  reader(swarm::dds::kStateReaderProfile, swarm::dds::applyStateReaderQos);
  writer(swarm::dds::kObstacleWriterProfile, swarm::dds::applyObstacleWriterQos);
  reader(swarm::dds::kObstacleReaderProfile, swarm::dds::applyObstacleReaderQos);
  participant->delete_subscriber(sub);
  participant->delete_publisher(pub);
  factory->delete_participant(participant);
  std::printf("%s: %s\n", file.c_str(), g_failures == 0 ? "OK" : "DISAGREES");
  return g_failures == 0 ? 0 : 1;
}
