#pragma once
/// Options of the Fast DDS transport: one value struct, validated once at start-up.

#include <string>
#include <vector>

namespace swarm::dds {

/// How a vehicle (or the monitor) joins the DDS domain. Precedence with an XML profile file:
/// the file's participant profile "swarm_participant" (and entity profiles, see qos.h) is the
/// base; then every field below that names a setting explicitly overrides it. "default"
/// transport and "multicast" discovery mean "leave the profile's (or Fast DDS's) setting", so
/// an XML file can still choose e.g. a fault-injection transport. The lease fields always win.
struct DdsOptions {
  /// DDS domain; distinct domains never see each other (tests use 100+ to avoid cross-talk).
  int domain_id = 0;
  /// Participant name shown by DDS tools (e.g. "vehicle_3", "monitor").
  std::string participant_name;
  /// "udp": UDPv4 only, builtin transports off, data sharing off, so every sample really
  /// crosses the network stack. The default: with 64 participants on one host the shared-memory
  /// transport cost far more CPU, most of all after some had left (docs/benchmarks.md,
  /// "Transports").
  /// "builtin": Fast DDS's builtin transports (shared memory + UDPv4) and data sharing.
  std::string transport = "udp";
  /// "multicast": SIMPLE discovery with multicast announcements (Fast DDS default);
  /// "initial_peers": SIMPLE discovery announced only to `initial_peers` (unicast; the
  ///   participant still listens on the multicast port, but sends no multicast announcement);
  /// "discovery_server": the participant is a CLIENT of the server at `discovery_server`.
  std::string discovery = "multicast";
  /// Unicast discovery peers, "ip" or "ip:port". A bare "ip" expands to the metatraffic
  /// unicast ports of participant ids [0, initial_peer_participant_ids) on that host.
  std::vector<std::string> initial_peers;
  /// How many participant ids per host a bare-ip initial peer covers.
  int initial_peer_participant_ids = 8;
  /// "ip:port" of a `fastdds discovery -i 0` server (server id 0 fixes its GUID prefix).
  std::string discovery_server = "127.0.0.1:11811";
  /// Participant lease: a silent participant is dropped after this long (Fast DDS: 20 s).
  /// Long on purpose: a killed vehicle is found by its writer's liveliness (liveliness_lease_s)
  /// and its silent states, so a starved receiver need not drop live peers. Fast DDS 2.9 aborts
  /// a process (an assertion in PDP::check_remote_participant_liveliness) when a remote
  /// participant's lease timer fires while that participant is being removed, as when a vehicle
  /// that arrived leaves: the timer fires once per lease, so the chance of the race falls with
  /// the lease. At 10 s, one to three of 64 agents aborted per swarm64 run as the others left.
  double participant_lease_s = 120.0;
  /// Participant announcements: often, so a participant that missed another's first
  /// announcements (loss, a late start) discovers it within a second.
  double participant_announcement_s = 2.5 / 3.0;
  /// Trajectory writer AUTOMATIC liveliness lease: a killed vehicle is reported lost after it.
  /// Must be shorter than participant_lease_s. Readers request the same lease and Fast DDS
  /// only matches writers offering a lease <= the reader's: keep it equal across the swarm (its
  /// processes take the scenario's runtime.peer_silence_s, agent::ddsOptionsFor).
  double liveliness_lease_s = 1.0;
  /// Optional Fast DDS XML profile file (see configs/dds/); empty: none.
  std::string profiles_file;
  /// DDS Security: directory holding this participant's identity and the swarm's signed
  /// governance and permissions (layout: scripts/make_certs); empty: security off.
  std::string security_dir;
  /// Fault injection for tests: every RTPS message this participant receives is held back this
  /// long before delivery (a ChainingTransport over UDPv4); 0: off.
  double inject_delay_ms = 0.0;
  /// Subscribe to vehicle states (the monitor does; a vehicle may not need them).
  bool subscribe_states = true;

  /// Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
};

}  // namespace swarm::dds
