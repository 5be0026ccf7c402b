#include "swarm/dds/qos.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>

#include "return_codes.h"
#include "swarm/dds/delay_transport.h"
#include "swarm/dds/security.h"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace swarm::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;
using frtps::rtps::IPLocator;
using frtps::rtps::Locator_t;

/// Fast DDS's own advice: announce well inside the lease (< 0.7 of it).
constexpr double kAnnouncementFraction = 1.0 / 3.0;
/// Pre-allocated trajectory samples per endpoint; trajectories are large, keep this small.
constexpr int kTrajectoryAllocatedSamples = 4;

/// "ip" or "ip:port" → (ip, port or 0). Throws std::invalid_argument on anything else.
std::pair<std::string, std::uint16_t> parseAddress(const std::string& text, const char* field) {
  std::string ip = text;
  long port = 0;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    ip = text.substr(0, colon);
    const std::string digits = text.substr(colon + 1);
    const bool numeric =
        !digits.empty() && digits.size() <= 5 &&
        std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
    port = numeric ? std::stol(digits) : -1;
    if (port < 1 || port > 65535) {
      throw std::invalid_argument(std::string("DdsOptions.") + field + " = '" + text +
                                  "': port must be in [1, 65535]");
    }
  }
  if (!IPLocator::isIPv4(ip)) {
    throw std::invalid_argument(std::string("DdsOptions.") + field + " = '" + text +
                                "': not an IPv4 address");
  }
  return {ip, static_cast<std::uint16_t>(port)};
}

Locator_t udpLocator(const std::string& ip, std::uint32_t port) {
  Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(loc, ip);
  loc.port = port;
  return loc;
}

frtps::Duration_t seconds(double s) { return frtps::Duration_t(static_cast<long double>(s)); }

/// Resource limits that let one endpoint hold `depth` samples of up to kMaxInstances keys.
void setLimits(fdds::ResourceLimitsQosPolicy& limits, int depth, int allocated) {
  limits.max_instances = kMaxInstances;
  limits.max_samples_per_instance = depth;
  limits.max_samples = kMaxInstances * depth;
  limits.allocated_samples = allocated;
}

void liveliness(const DdsOptions& options, fdds::LivelinessQosPolicy& policy) {
  policy.kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  policy.lease_duration = seconds(options.liveliness_lease_s);
  policy.announcement_period = seconds(options.liveliness_lease_s * kAnnouncementFraction);
}

template <typename Qos>
void reliableLatched(Qos& qos) {
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
}

/// A lost reliable sample is repaired only after the writer's next heartbeat, its reader's
/// negative acknowledgement and the resend. Fast DDS's default period (3 s) makes one repair
/// cost seconds; under 50 % loss a trajectory then needed ~24 s on average to arrive (three legs
/// of 1/2 each per period), longer than the launch guard. Heartbeats are sent only while a
/// sample is unacknowledged, so the short period costs nothing once the swarm has agreed.
void fastRepair(fdds::DataWriterQos& qos) {
  qos.reliable_writer_qos().times.heartbeatPeriod = seconds(kReliableHeartbeatPeriodS);
}

template <typename Qos>
void bestEffortState(Qos& qos) {
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = kStateDepth;
  setLimits(qos.resource_limits(), kStateDepth, kStateDepth * 4);
}

template <typename Qos>
void transportDependent(const DdsOptions& options, Qos& qos) {
  if (options.transport == "udp" || options.inject_delay_ms > 0.0) {
    qos.data_sharing().off();
  }
}

}  // namespace

void applyParticipantOptions(const DdsOptions& options, fdds::DomainParticipantQos& qos) {
  qos.name(options.participant_name);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = seconds(options.participant_lease_s);
  discovery.leaseDuration_announcementperiod = seconds(options.participant_announcement_s);

  if (options.transport == "udp") {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }

  if (options.discovery == "initial_peers") {
    auto& peers = qos.wire_protocol().builtin.initialPeersList;
    peers.clear();
    for (const auto& text : options.initial_peers) {
      const auto [ip, port] = parseAddress(text, "initial_peers");
      if (port != 0) {
        peers.push_back(udpLocator(ip, port));
        continue;
      }
      for (int pid = 0; pid < options.initial_peer_participant_ids; ++pid) {
        peers.push_back(udpLocator(ip, qos.wire_protocol().port.getUnicastPort(
                                           static_cast<std::uint32_t>(options.domain_id),
                                           static_cast<std::uint32_t>(pid))));
      }
    }
  } else if (options.discovery == "discovery_server") {
    const auto [ip, port] = parseAddress(options.discovery_server, "discovery_server");
    if (port == 0) {
      throw std::invalid_argument("DdsOptions.discovery_server = '" + options.discovery_server +
                                  "': needs 'ip:port'");
    }
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix)) {
      throw std::runtime_error("Fast DDS refused the GUID prefix of discovery server id 0");
    }
    server.metatrafficUnicastLocatorList.push_back(udpLocator(ip, port));
    discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    discovery.m_DiscoveryServers.clear();
    discovery.m_DiscoveryServers.push_back(server);
  }
}

void applyTrajectoryWriterQos(const DdsOptions& options, fdds::DataWriterQos& qos) {
  reliableLatched(qos);
  fastRepair(qos);
  liveliness(options, qos.liveliness());
  setLimits(qos.resource_limits(), 1, kTrajectoryAllocatedSamples);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  transportDependent(options, qos);
}

void applyTrajectoryReaderQos(const DdsOptions& options, fdds::DataReaderQos& qos) {
  reliableLatched(qos);
  // Fast DDS 2.9 tracks a matched writer's liveliness with the READER's requested lease, and
  // only when that lease is finite (checked: an infinite one never reports a loss). DDS
  // matching requires requested >= offered, so every process must use a liveliness lease no
  // longer than this reader's: keep liveliness_lease_s equal across the swarm.
  liveliness(options, qos.liveliness());
  setLimits(qos.resource_limits(), 1, kTrajectoryAllocatedSamples);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  transportDependent(options, qos);
}

void applyStateWriterQos(const DdsOptions& options, fdds::DataWriterQos& qos) {
  bestEffortState(qos);
  transportDependent(options, qos);
}

void applyStateReaderQos(const DdsOptions& options, fdds::DataReaderQos& qos) {
  bestEffortState(qos);
  transportDependent(options, qos);
}

void applyObstacleWriterQos(const DdsOptions& options, fdds::DataWriterQos& qos) {
  reliableLatched(qos);
  fastRepair(qos);
  setLimits(qos.resource_limits(), 1, 16);
  transportDependent(options, qos);
}

void applyObstacleReaderQos(const DdsOptions& options, fdds::DataReaderQos& qos) {
  reliableLatched(qos);
  setLimits(qos.resource_limits(), 1, 16);
  transportDependent(options, qos);
}

void logFastDdsToStderr() {
  static std::once_flag once;
  std::call_once(once, [] {
    auto consumer = std::make_unique<fdds::StdoutErrConsumer>();
    consumer->stderr_threshold(fdds::Log::Kind::Info);
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::move(consumer));
  });
}

fdds::DomainParticipantQos participantQosFor(const DdsOptions& options) {
  logFastDdsToStderr();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (!options.profiles_file.empty()) {
    detail::check(factory->load_XML_profiles_file(options.profiles_file),
                  "loading XML profiles '" + options.profiles_file + "'");
    detail::check(factory->get_participant_qos_from_profile(kParticipantProfile, qos),
                  std::string("reading participant profile '") + kParticipantProfile + "' from '" +
                      options.profiles_file + "'");
  }
  applyParticipantOptions(options, qos);
  if (options.inject_delay_ms > 0.0) {
    // Only the delaying UDPv4 transport (no shared memory, data sharing off in the endpoint QoS),
    // so no message reaches this participant without being held back.
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    qos.transport().user_transports.push_back(makeDelayedUdpv4Descriptor(options.inject_delay_ms));
  }
  if (!options.security_dir.empty()) {
    addSecurityProperties(options.security_dir, qos.properties());
  }
  return qos;
}

}  // namespace swarm::dds
