#include "swarm/runtime/network.h"

#include <CLI/CLI.hpp>

#include "swarm/cli/runtime.h"
#include "swarm/config/kinds.h"

namespace swarm::agent {

void NetworkFlags::addTo(CLI::App& app) {
  app.add_option("--discovery", discovery, "multicast, initial_peers or discovery_server")
      ->check(cli::namesOf<config::DiscoveryMode>());
  app.add_option("--peer", peers, "initial peer IP[:PORT] (repeatable)");
  app.add_option("--discovery-server", discovery_server, "discovery server IP:PORT");
  app.add_option("--transport", transport, "udp (the default) or builtin (shared memory + UDP)")
      ->check(cli::namesOf<config::TransportKind>());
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
  // One rule for a silent peer: lost after the scenario's peer silence, whether its states stop
  // or its writer's liveliness lapses. Every process of a swarm reads the same scenario, so the
  // lease is equal across it, as Fast DDS's matching needs (DdsOptions::liveliness_lease_s). A
  // 1 s lease on a loaded machine "lost" dozens of live peers at once (swarm64, 65 processes on
  // 2 cores), and its assertions, three a second to every peer, were part of the load.
  o.liveliness_lease_s = s.runtime.peer_silence_wall_s;
  o.validate();
  return o;
}

}  // namespace swarm::agent
