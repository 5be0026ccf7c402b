#include <cmath>
#include <stdexcept>

#include "swarm/dds/options.h"
#include "swarm/dds/security.h"

namespace swarm::dds {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& value, const char* why) {
  throw std::invalid_argument("DdsOptions." + field + " = '" + value + "': " + why);
}

}  // namespace

void DdsOptions::validate() const {
  // Fast DDS maps domains to UDP ports; 232 is the largest id whose ports fit in 16 bits.
  if (domain_id < 0 || domain_id > 232) {
    fail("domain_id", std::to_string(domain_id), "must be in [0, 232]");
  }
  if (transport != "udp" && transport != "builtin") {
    fail("transport", transport, "must be 'udp' or 'builtin'");
  }
  if (discovery != "multicast" && discovery != "initial_peers" && discovery != "discovery_server") {
    fail("discovery", discovery, "must be 'multicast', 'initial_peers' or 'discovery_server'");
  }
  if (discovery == "initial_peers" && initial_peers.empty()) {
    fail("initial_peers", "", "must not be empty when discovery is 'initial_peers'");
  }
  if (initial_peer_participant_ids < 1 || initial_peer_participant_ids > 120) {
    fail("initial_peer_participant_ids", std::to_string(initial_peer_participant_ids),
         "must be in [1, 120]");
  }
  if (discovery == "discovery_server" && discovery_server.empty()) {
    fail("discovery_server", "", "must be 'ip:port' when discovery is 'discovery_server'");
  }
  if (!std::isfinite(participant_lease_s) || participant_lease_s <= 0.0) {
    fail("participant_lease_s", std::to_string(participant_lease_s), "must be finite and > 0");
  }
  if (!std::isfinite(participant_announcement_s) || participant_announcement_s <= 0.0 ||
      participant_announcement_s >= participant_lease_s) {
    fail("participant_announcement_s", std::to_string(participant_announcement_s),
         "must be finite, > 0 and shorter than participant_lease_s");
  }
  if (!std::isfinite(liveliness_lease_s) || liveliness_lease_s <= 0.0) {
    fail("liveliness_lease_s", std::to_string(liveliness_lease_s), "must be finite and > 0");
  }
  if (!std::isfinite(inject_delay_ms) || inject_delay_ms < 0.0 || inject_delay_ms > 10000.0) {
    fail("inject_delay_ms", std::to_string(inject_delay_ms), "must be in [0, 10000]");
  }
  if (!security_dir.empty()) {
    validateSecurityDir(security_dir);
  }
  // A killed vehicle must be reported by its writer's liveliness before its participant is
  // dropped: an unmatched writer is indistinguishable from an orderly exit.
  if (liveliness_lease_s >= participant_lease_s) {
    fail("liveliness_lease_s", std::to_string(liveliness_lease_s),
         "must be shorter than participant_lease_s");
  }
}

}  // namespace swarm::dds
