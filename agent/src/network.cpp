#include "swarm/runtime/network.h"

#include <CLI/CLI.hpp>

namespace swarm::agent {

void NetworkFlags::addTo(CLI::App& app) {
  app.add_option("--discovery", discovery, "multicast, initial_peers or discovery_server")
      ->check(CLI::IsMember({"multicast", "initial_peers", "discovery_server"}));
  app.add_option("--peer", peers, "initial peer IP[:PORT] (repeatable)");
  app.add_option("--discovery-server", discovery_server, "discovery server IP:PORT");
  app.add_option("--transport", transport, "default (shared memory + UDP) or udp")
      ->check(CLI::IsMember({"default", "udp"}));
  app.add_option("--domain", domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", profiles_file, "Fast DDS XML profiles file (configs/dds/)")
      ->check(CLI::ExistingFile);
  app.add_option("--security-dir", security_dir,
                 "directory of this participant's DDS Security files (scripts/make_certs)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--inject-delay-ms", inject_delay_ms,
                 "fault injection: delay every received RTPS message by MS milliseconds")
      ->check(CLI::Range(0.0, 10000.0));
}

dds::DdsOptions ddsOptionsFor(const config::Scenario& s, const NetworkFlags& f,
                              const std::string& name) {
  dds::DdsOptions o;
  o.participant_name = name;
  o.domain_id = f.domain_id >= 0 ? f.domain_id : s.network.domain_id;
  o.transport =
      f.transport.empty() ? std::string(config::toString(s.network.transport)) : f.transport;
  o.discovery =
      f.discovery.empty() ? std::string(config::toString(s.network.discovery)) : f.discovery;
  o.initial_peers = f.peers.empty() ? s.network.initial_peers : f.peers;
  o.discovery_server = f.discovery_server.empty() ? s.network.discovery_server : f.discovery_server;
  o.profiles_file = f.profiles_file;
  o.security_dir = f.security_dir;
  o.inject_delay_ms = f.inject_delay_ms;
  o.validate();
  return o;
}

}  // namespace swarm::agent
