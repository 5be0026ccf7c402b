#pragma once
/// Factory of the Fast DDS implementation of swarm::agent::Transport.

#include <memory>

#include "swarm/agent/transport.h"
#include "swarm/dds/options.h"

namespace swarm::dds {

/// Topic names; every process of a swarm must agree on them.
inline constexpr const char* kTrajectoryTopic = "swarm/trajectory";
inline constexpr const char* kStateTopic = "swarm/vehicle_state";
inline constexpr const char* kObstacleTopic = "swarm/obstacle";

/// Creates one DDS participant with a writer and a reader per topic (the state reader only if
/// options.subscribe_states). Throws std::invalid_argument for bad options and
/// std::runtime_error naming the failed step if Fast DDS refuses any setup call.
///
/// Behaviour of the returned transport:
/// - publish* converts and writes; throws std::invalid_argument if a message exceeds the wire
///   bounds and std::runtime_error if Fast DDS rejects the write. Call from one thread.
/// - Trajectories: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per vehicle; a late joiner receives
///   every vehicle's latest revision. States: BEST_EFFORT, KEEP_LAST 4. Obstacles: RELIABLE,
///   TRANSIENT_LOCAL, KEEP_LAST 1 per obstacle id.
/// - Samples this participant wrote itself are not delivered back.
/// - lost_vehicles: a vehicle appears once each time the AUTOMATIC liveliness of its
///   trajectory writer expires (process killed or disconnected); the vehicle id is learnt from
///   that writer's samples, so a writer that never delivered a trajectory cannot be reported.
///   A writer deleted cleanly (orderly exit) is not reported as lost.
/// - undecodable counts samples that failed CDR deserialization or structural decoding.
/// - With options.security_dir (docs/security.md): writers publish in the partition named
///   after the certificate's CN (vehicle_<id>), readers subscribe in every partition, and a
///   trajectory or state is delivered only if its writer was discovered in exactly its
///   vehicle's partition and has not moved since; any other is reported in
///   partition_mismatches and binds nothing.
/// - DDS listener threads only push into a mutex-protected mailbox; poll() drains it and may be
///   called from any single thread.
std::unique_ptr<agent::Transport> makeFastDdsTransport(const DdsOptions& options);

}  // namespace swarm::dds
