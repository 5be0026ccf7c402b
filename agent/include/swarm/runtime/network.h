#pragma once
/// Maps a scenario's network section and the command line to the DDS transport's options.

#include <string>
#include <vector>

#include "swarm/config/scenario.h"
#include "swarm/dds/options.h"

namespace CLI {
class App;
}

namespace swarm::agent {

/// Network flags shared by swarm_agent, swarm_monitor and swarm_obstacles; each, when given,
/// overrides the scenario's network section.
struct NetworkFlags {
  std::string discovery;           ///< --discovery multicast|initial_peers|discovery_server
  std::vector<std::string> peers;  ///< --peer IP[:PORT] (repeatable)
  std::string discovery_server;    ///< --discovery-server IP:PORT
  std::string transport;           ///< --transport udp|builtin
  int domain_id = -1;              ///< --domain N
  std::string profiles_file;       ///< --dds-profiles FILE
  std::string security_dir;        ///< --security-dir DIR (DDS Security; see scripts/make_certs)
  double inject_delay_ms = 0.0;    ///< --inject-delay-ms MS (fault injection, tests only)

  /// Registers the flags on an app.
  void addTo(CLI::App& app);
};

/// DDS options for a participant named `name`: scenario values, then flag overrides.
dds::DdsOptions ddsOptionsFor(const config::Scenario& scenario, const NetworkFlags& flags,
                              const std::string& name);

}  // namespace swarm::agent
