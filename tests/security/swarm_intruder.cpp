/// swarm_intruder: a participant for the DDS Security tests. As a writer it publishes
/// trajectories on the swarm's trajectory topic claiming an existing vehicle's id (and with
/// --with-states states on the state topic, from the same publisher), with whatever identity it
/// is given (none, a foreign CA's, a read-only vehicle's), and reports how many readers it ever
/// matched. Its publisher may sit in a DDS partition (--partition), and move to
/// another a while after it matched (--move-to-partition, --move-after-s), as an identity trying to
/// speak for another vehicle would (docs/security.md); with --rejoin-after-s it joins afresh
/// while no reader matched it. As a listener (--listen) it reports every trajectory it receives.
/// Output: one JSON object per line on stdout. Exit codes: 0 ran for --duration-s, 2 bad
/// arguments, 3 the participant was refused, 4 a writer (or the reader) was refused.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include "swarm/cli/runtime.h"
#include "swarm/config/kinds.h"

#include "support/synthetic.h"
#include "swarm.h"
#include "swarm/dds/convert.h"
#include "swarm/dds/fast_dds_transport.h"
#include "swarm/dds/qos.h"
#include "swarmPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;

/// Revisions the intruder claims start here, far above any real vehicle's, so a forged
/// trajectory that got through would supersede the real one and is recognisable in records.
constexpr std::uint32_t kForgedRevisionBase = 1000000;

void emit(const nlohmann::json& j) { std::cout << j.dump() << std::endl; }

double wallSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Every DDS entity of the intruder; deletes them (contained entities first) on destruction.
struct Participant {
  fdds::DomainParticipant* participant = nullptr;
  ~Participant() {
    if (participant != nullptr) {
      participant->delete_contained_entities();
      fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
  }
};

/// Where the forged trajectories are published: a partition ("" the default one), and the one
/// the publisher moves to move_after_s after its writer first matched a reader ("" never: a
/// writer that moves before any reader matched it reaches none, see docs/security.md).
struct Placement {
  std::string partition;
  std::string move_to;
  double move_after_s = 5.0;
};

/// A forged state claiming `vehicle`, recognisable by its revision.
swarm_idl::VehicleState forgedState(std::uint32_t vehicle, std::uint32_t n) {
  swarm::msg::VehicleState s;
  s.vehicle = swarm::VehicleId(vehicle);
  s.sent_wall_s = wallSeconds();
  s.position_m = swarm::Vec3(20.0, 8.0, 3.0);
  s.phase = swarm::msg::Phase::kFlying;
  s.revision = kForgedRevisionBase + n;
  return swarm::dds::toWire(s);
}

/// What publishing wrote, across the participants a rejoin replaced.
struct Tally {
  int written = 0;
  int states_written = 0;
  int max_matched = 0;
};

/// Publishes forged trajectories (and states on `state_topic` unless it is null) until
/// `deadline`, or until `rejoin_after_s` (> 0) passed without any reader matched (Fast DDS 2.9
/// now and then never completes a participant's handshakes: the caller then joins afresh, as
/// the vehicles do). Adds to `tally`; returns the exit code, or -1 to rejoin.
int publish(Participant& p, fdds::Topic* topic, fdds::Topic* state_topic,
            const swarm::dds::DdsOptions& options, std::uint32_t vehicle,
            std::chrono::steady_clock::time_point deadline, double rejoin_after_s, int period_ms,
            const Placement& placement, Tally& tally) {
  fdds::PublisherQos publisher_qos = p.participant->get_default_publisher_qos();
  if (!placement.partition.empty())
    publisher_qos.partition().push_back(placement.partition.c_str());
  fdds::Publisher* publisher = p.participant->create_publisher(publisher_qos);
  fdds::DataWriter* writer = nullptr;
  if (publisher != nullptr) {
    fdds::DataWriterQos qos = publisher->get_default_datawriter_qos();
    swarm::dds::applyTrajectoryWriterQos(options, qos);
    writer = publisher->create_datawriter(topic, qos, nullptr);
  }
  emit({{"event", "writer"}, {"created", writer != nullptr}});
  if (writer == nullptr) return 4;
  fdds::DataWriter* state_writer = nullptr;
  if (state_topic != nullptr) {
    fdds::DataWriterQos qos = publisher->get_default_datawriter_qos();
    swarm::dds::applyStateWriterQos(options, qos);
    state_writer = publisher->create_datawriter(state_topic, qos, nullptr);
    emit({{"event", "state_writer"}, {"created", state_writer != nullptr}});
    if (state_writer == nullptr) return 4;
  }
  int max_matched = 0;
  const auto start = std::chrono::steady_clock::now();
  std::optional<std::chrono::steady_clock::time_point> move_at;
  bool moved = placement.move_to.empty();
  while (std::chrono::steady_clock::now() < deadline) {
    if (rejoin_after_s > 0 && max_matched == 0 &&
        std::chrono::steady_clock::now() - start > std::chrono::duration<double>(rejoin_after_s)) {
      return -1;
    }
    if (!moved && move_at && std::chrono::steady_clock::now() >= *move_at) {
      fdds::PublisherQos qos = publisher->get_qos();
      qos.partition().clear();
      qos.partition().push_back(placement.move_to.c_str());
      const bool ok =
          publisher->set_qos(qos) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
      emit({{"event", "moved"}, {"partition", placement.move_to}, {"ok", ok}});
      moved = true;
    }
    swarm::msg::Trajectory t = swarm::dds::testing::syntheticTrajectory(
        vehicle, kForgedRevisionBase + static_cast<std::uint32_t>(tally.written));
    t.start_wall_s = wallSeconds() + 1.0;
    swarm_idl::Trajectory w = swarm::dds::toWire(t);
    tally.written +=
        writer->write(&w, fdds::HANDLE_NIL) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
    if (state_writer != nullptr) {
      swarm_idl::VehicleState state =
          forgedState(vehicle, static_cast<std::uint32_t>(tally.written));
      tally.states_written += state_writer->write(&state, fdds::HANDLE_NIL) ==
                              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
    }
    fdds::PublicationMatchedStatus status;
    writer->get_publication_matched_status(status);
    if (status.current_count > max_matched) {
      if (max_matched == 0) {
        move_at = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(placement.move_after_s));
      }
      max_matched = status.current_count;
      tally.max_matched = std::max(tally.max_matched, max_matched);
      // Seconds from the writer's creation: discovery plus, when secured, the handshake.
      const double since_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      emit({{"event", "matched"}, {"current_count", status.current_count}, {"after_s", since_s}});
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
  }
  return 0;
}

/// Reports every trajectory received for `duration_s`; returns the exit code.
int listen(Participant& p, fdds::Topic* topic, const swarm::dds::DdsOptions& options,
           double duration_s, const std::string& partition) {
  fdds::SubscriberQos subscriber_qos = p.participant->get_default_subscriber_qos();
  if (!partition.empty()) subscriber_qos.partition().push_back(partition.c_str());
  fdds::Subscriber* subscriber = p.participant->create_subscriber(subscriber_qos);
  fdds::DataReader* reader = nullptr;
  if (subscriber != nullptr) {
    fdds::DataReaderQos qos = subscriber->get_default_datareader_qos();
    swarm::dds::applyTrajectoryReaderQos(options, qos);
    reader = subscriber->create_datareader(topic, qos, nullptr);
  }
  emit({{"event", "reader"}, {"created", reader != nullptr}});
  if (reader == nullptr) return 4;
  int received = 0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  while (std::chrono::steady_clock::now() < deadline) {
    swarm_idl::Trajectory w;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&w, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received;
      emit({{"event", "trajectory"}, {"vehicle", w.vehicle_id()}, {"revision", w.revision()}});
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  emit({{"event", "done"}, {"received", received}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm_intruder: forges trajectories (or listens) for the DDS Security tests"};
  swarm::dds::DdsOptions options;
  options.participant_name = "intruder";
  std::uint32_t vehicle = 3;
  double duration_s = 20.0;
  int period_ms = 100;
  bool listen_mode = false;
  Placement placement;
  app.add_option("--domain", options.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--transport", options.transport, "udp (default) or builtin")
      ->check(swarm::cli::namesOf<swarm::config::TransportKind>());
  app.add_option("--security-dir", options.security_dir,
                 "identity and permissions to use (scripts/make_certs); none: unsecured");
  app.add_option("--claim-vehicle", vehicle, "vehicle id the forged trajectories claim");
  app.add_option("--duration-s", duration_s, "seconds to keep publishing (or listening)")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--period-ms", period_ms, "pause between forged trajectories")
      ->check(CLI::Range(1, 10000));
  app.add_option("--partition", placement.partition,
                 "DDS partition (pattern) of the publisher, or of the listener's subscriber "
                 "(default: the default partition)");
  app.add_option("--move-to-partition", placement.move_to,
                 "move the publisher to this partition after --move-after-s (set_qos)");
  app.add_option("--move-after-s", placement.move_after_s,
                 "seconds from the writer's first match to the move")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_flag("--listen", listen_mode, "receive trajectories instead of forging them");
  double rejoin_after_s = 0.0;
  app.add_option("--rejoin-after-s", rejoin_after_s,
                 "join the domain afresh when no reader matched the writer for this long "
                 "(0: never)")
      ->check(CLI::Range(0.0, 3600.0));
  bool with_states = false;
  app.add_flag("--with-states", with_states,
               "also forge states claiming the vehicle, from the same publisher");
  CLI11_PARSE(app, argc, argv);
  try {
    options.validate();
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(duration_s));
    Tally tally;
    for (;;) {
      Participant p;
      auto* factory = fdds::DomainParticipantFactory::get_instance();
      p.participant = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain_id),
                                                  swarm::dds::participantQosFor(options));
      emit({{"event", "participant"}, {"created", p.participant != nullptr}});
      if (p.participant == nullptr) return 3;
      fdds::TypeSupport type(new swarm_idl::TrajectoryPubSubType());
      fdds::Topic* topic = nullptr;
      if (type.register_type(p.participant) ==
          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        topic = p.participant->create_topic(swarm::dds::kTrajectoryTopic, type.get_type_name(),
                                            fdds::TOPIC_QOS_DEFAULT);
      }
      emit({{"event", "topic"}, {"created", topic != nullptr}});
      if (topic == nullptr) return 4;
      fdds::TypeSupport state_type(new swarm_idl::VehicleStatePubSubType());
      fdds::Topic* state_topic = nullptr;
      if (with_states && !listen_mode) {
        if (state_type.register_type(p.participant) ==
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
          state_topic = p.participant->create_topic(
              swarm::dds::kStateTopic, state_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
        }
        emit({{"event", "state_topic"}, {"created", state_topic != nullptr}});
        if (state_topic == nullptr) return 4;
      }
      if (listen_mode) return listen(p, topic, options, duration_s, placement.partition);
      const int code = publish(p, topic, state_topic, options, vehicle, deadline, rejoin_after_s,
                               period_ms, placement, tally);
      if (code == -1) {
        emit({{"event", "rejoin"}, {"after_s", rejoin_after_s}});
        continue;
      }
      if (code == 0) {
        emit({{"event", "done"},
              {"max_matched", tally.max_matched},
              {"written", tally.written},
              {"states_written", tally.states_written}});
      }
      return code;
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "swarm_intruder: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "swarm_intruder: " << e.what() << std::endl;
    return 3;
  }
}
