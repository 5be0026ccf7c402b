#include "swarm/dds/fast_dds_transport.h"

#include "return_codes.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "swarm.h"
#include "swarm/agent/sender_binding.h"
#include "swarm/dds/convert.h"
#include "swarm/dds/qos.h"
#include "swarm/dds/security.h"
#include "swarm/msg/validate.h"
#include "swarmPubSubTypes.h"

namespace swarm::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

using detail::check;
using detail::require;

/// The generated type, counting payloads whose CDR deserialization fails (such samples are
/// dropped by Fast DDS before the listener could see them).
template <typename Generated>
class CountingType : public Generated {
 public:
  explicit CountingType(std::atomic<std::uint64_t>* failures) : failures_(failures) {}
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = Generated::deserialize(payload, data);
    } catch (...) {
      ok = false;
    }
    if (!ok) {
      failures_->fetch_add(1, std::memory_order_relaxed);
    }
    return ok;
  }

 private:
  std::atomic<std::uint64_t>* failures_;
};

/// Text form of a GUID or GUID prefix, as Fast DDS prints it.
template <typename Id>
std::string nameOf(const Id& id) {
  std::ostringstream out;
  out << id;
  return out.str();
}

/// A bound participant silent this long (wall seconds) yields its vehicle id to another that
/// claims it: five times the liveliness lease, and at least 15 states at the lowest state rate.
constexpr double kSilentBinding_s = 5.0;

/// UNIX time now, seconds (the validators' plausibility window for start times).
double wallNow_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// Thread-safe store between DDS listener threads (push) and the vehicle loop (poll). Applies
/// the sender binding (agent/sender_binding.h: one participant per vehicle id) to every sample;
/// only a valid sample binds a free id, so garbage cannot take a vehicle's id before it speaks.
/// Under DDS Security it first checks that each trajectory and state comes from a writer whose
/// partition is the claimed vehicle's own (identityMayClaim); a sample that fails never binds.
class Mailbox {
 public:
  /// `partitioned`: security is on, so every trajectory and state needs its writer's partition.
  explicit Mailbox(bool partitioned) : partitioned_(partitioned) {}

  /// Records a decoded trajectory from `writer`, or reports it refused when another
  /// participant is bound to its vehicle.
  void pushTrajectory(msg::Trajectory t, const GUID_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!mayClaim(t.vehicle, "trajectory", writer)) return;
    const std::string participant = nameOf(writer.guidPrefix);
    const double now_s = steadySeconds(std::chrono::steady_clock::now());
    releaseIfSilent(t.vehicle, participant, now_s);
    if (!binding_.boundTo(t.vehicle) && !msg::validateTrajectory(t, wallNow_s()).empty()) {
      // An invalid sample binds nothing: the receiver rejects and counts it.
      deliver(std::move(t), writer, nameOf(writer));
      return;
    }
    if (!admit(t.vehicle, participant)) {
      if (!binding_.superseded(t.vehicle, participant)) {
        binding_.keepRefused(t, participant, nameOf(writer));
      }
      refuse(t.vehicle, "trajectory", writer);
      return;
    }
    binding_.heard(t.vehicle, now_s);
    deliver(std::move(t), writer, nameOf(writer));
  }
  /// Records a decoded state, or reports it refused as pushTrajectory does.
  void pushState(msg::VehicleState s, const GUID_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!mayClaim(s.vehicle, "state", writer)) return;
    const bool binds = binding_.boundTo(s.vehicle) || msg::validateState(s).empty();
    const std::string participant = nameOf(writer.guidPrefix);
    const auto arrived = std::chrono::steady_clock::now();
    const double now_s = steadySeconds(arrived);
    if (binds) releaseIfSilent(s.vehicle, participant, now_s);
    if (binds && !admit(s.vehicle, participant)) {
      refuse(s.vehicle, "state", writer);
      return;
    }
    if (binds) binding_.heard(s.vehicle, now_s);
    if (binds && (s.phase == msg::Phase::kArrived || s.phase == msg::Phase::kFailed)) {
      binding_.markFinished(s.vehicle);
    }
    inbox_.states.push_back(std::move(s));
    inbox_.state_writers.push_back(nameOf(writer));
    state_arrivals_.push_back(arrived);
  }
  /// Records a decoded obstacle.
  void pushObstacle(msg::Obstacle o, const GUID_t&) {
    std::lock_guard<std::mutex> lock(mutex_);
    inbox_.obstacles.push_back(std::move(o));
  }
  /// Counts a sample that deserialized but failed structural decoding.
  void countUndecodable() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++inbox_.undecodable;
  }
  /// A trajectory writer's liveliness expired: its participant's vehicles are lost, or heard
  /// from their restarted process at once if it already published.
  void writerLost(const GUID_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = writers_.find(writer);
    if (it == writers_.end() || it->second.lost) return;
    it->second.lost = true;
    const std::set<VehicleId> released = release(writer, false);
    // Ids it published only invalid samples for were never bound: lost all the same.
    for (VehicleId v : it->second.vehicles) {
      if (!released.count(v) && !binding_.boundTo(v)) inbox_.lost_vehicles.push_back(v);
    }
  }
  /// A trajectory writer is alive again (or for the first time).
  void writerAlive(const GUID_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = writers_.find(writer);
    if (it != writers_.end() && it->second.lost) {
      it->second.lost = false;
      const std::string participant = nameOf(writer.guidPrefix);
      for (VehicleId v : it->second.vehicles) {
        const std::optional<std::string> bound = binding_.boundTo(v);
        if (!bound || *bound == participant) inbox_.recovered_vehicles.push_back(v);
      }
    }
  }
  /// A writer unmatched (deleted or its participant dropped): forget it.
  void writerGone(const GUID_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = writers_.find(writer);
    if (it == writers_.end()) return;
    const bool lost = it->second.lost;
    writers_.erase(it);
    if (!lost) release(writer, true);
  }
  /// A remote trajectory or state writer was discovered, changed its QoS or was removed, with
  /// `partitions` (see WriterPartitions). Fast DDS reports a discovery before it matches the
  /// writer, so the partitions are known before its first sample.
  void writerDiscovered(const GUID_t& writer, WriterDiscoveryInfo::DISCOVERY_STATUS status,
                        const std::vector<std::string>& partitions) {
    std::lock_guard<std::mutex> lock(mutex_);
    using Event = WriterPartitions::Event;
    const Event event = status == WriterDiscoveryInfo::DISCOVERED_WRITER ? Event::kDiscovered
                        : status == WriterDiscoveryInfo::REMOVED_WRITER  ? Event::kRemoved
                                                                         : Event::kChanged;
    partitions_.report(nameOf(writer), event, partitions);
  }
  /// Moves out everything received so far; adds the wire-level deserialization failures.
  agent::Inbox drain(std::uint64_t wire_failures) {
    std::lock_guard<std::mutex> lock(mutex_);
    agent::Inbox out = std::move(inbox_);
    inbox_ = agent::Inbox{};
    const auto now = std::chrono::steady_clock::now();
    out.state_ages_wall_s.reserve(state_arrivals_.size());
    for (const auto& arrived : state_arrivals_) {
      out.state_ages_wall_s.push_back(std::chrono::duration<double>(now - arrived).count());
    }
    state_arrivals_.clear();
    out.undecodable += wire_failures;
    return out;
  }

 private:
  /// Arrival of each state in inbox_.states (a steady clock: ages do not depend on the wall
  /// clock's setting).
  std::vector<std::chrono::steady_clock::time_point> state_arrivals_;
  /// The vehicles a trajectory writer published (one per vehicle process; tools may publish
  /// several).
  struct WriterRecord {
    std::set<VehicleId> vehicles;
    bool lost = false;
  };

  /// True when security is off, or `writer`'s partition binds it to `vehicle`; otherwise
  /// reports the sample as a partition mismatch.
  bool mayClaim(VehicleId vehicle, const char* kind, const GUID_t& writer) {
    if (!partitioned_) return true;
    std::optional<std::string> refusal = partitions_.refusal(nameOf(writer), vehicle);
    if (!refusal) return true;
    inbox_.partition_mismatches.push_back({vehicle, kind, nameOf(writer), std::move(*refusal)});
    return false;
  }

  /// True when `participant` may speak for `vehicle` (SenderBinding::claim). Under security a
  /// claimant that passed mayClaim is the vehicle's identity, so it takes a bound id over at
  /// once (SenderBinding::handOver): a vehicle that rejoined is heard from its new participant
  /// while the old one lingers until its lease.
  bool admit(VehicleId vehicle, const std::string& participant) {
    if (binding_.claim(vehicle, participant)) return true;
    return partitioned_ && binding_.handOver(vehicle, participant);
  }

  void deliver(msg::Trajectory t, const GUID_t& writer, std::string writer_name) {
    WriterRecord& record = writers_[writer];
    record.vehicles.insert(t.vehicle);
    record.lost = false;
    inbox_.trajectories.push_back(std::move(t));
    inbox_.trajectory_writers.push_back(std::move(writer_name));
  }

  void refuse(VehicleId vehicle, const char* kind, const GUID_t& writer) {
    inbox_.duplicate_writers.push_back(
        {vehicle, kind, nameOf(writer), binding_.boundTo(vehicle).value_or("")});
  }

  /// Another participant claims `vehicle` while its bound one has been silent for
  /// kSilentBinding_s: the bound one is released as lost (its successor's latest trajectory is
  /// delivered), so a restarted vehicle is heard without waiting for the dead participant's lease.
  void releaseIfSilent(VehicleId vehicle, const std::string& claimant, double now_s) {
    const std::optional<std::string> silent =
        binding_.silentSender(vehicle, now_s, kSilentBinding_s);
    if (silent && *silent != claimant) releaseSender(*silent, false);
  }

  /// A steady-clock time point in seconds, the binding's clock.
  static double steadySeconds(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(t.time_since_epoch()).count();
  }

  /// Frees the ids bound to writer's participant (see SenderBinding::release); a successor's
  /// trajectory is delivered, a vehicle without one is reported lost unless it left in order.
  /// Returns the vehicles released.
  std::set<VehicleId> release(const GUID_t& writer, bool orderly) {
    return releaseSender(nameOf(writer.guidPrefix), orderly);
  }
  std::set<VehicleId> releaseSender(const std::string& participant, bool orderly) {
    std::set<VehicleId> released;
    for (agent::SenderBinding::Release& r : binding_.release(participant, orderly)) {
      released.insert(r.vehicle);
      if (r.successor) {
        GUID_t successor;
        std::istringstream(r.successor_writer) >> successor;
        deliver(std::move(*r.successor), successor, std::move(r.successor_writer));
      } else if (!orderly) {
        inbox_.lost_vehicles.push_back(r.vehicle);
      }
    }
    return released;
  }

  std::mutex mutex_;
  agent::Inbox inbox_;
  std::map<GUID_t, WriterRecord> writers_;
  agent::SenderBinding binding_;
  const bool partitioned_;
  WriterPartitions partitions_;
};

/// Participant listener of a secured transport: hands each remote trajectory and state writer's
/// partitions to the mailbox. Never throws: Fast DDS calls it on its own threads.
class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(Mailbox* mailbox) : mailbox_(mailbox) {}

  void on_publisher_discovery(fdds::DomainParticipant*, WriterDiscoveryInfo&& info) override {
    try {
      const std::string topic = info.info.topicName().to_string();
      if (topic != kTrajectoryTopic && topic != kStateTopic) return;
      mailbox_->writerDiscovered(info.info.guid(), info.status,
                                 info.info.m_qos.m_partition.getNames());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "swarm_dds: discovery listener error: %s\n", e.what());
    }
  }

 private:
  Mailbox* mailbox_;
};

/// Takes every available sample of IDL type Wire, decodes it and hands it to the mailbox.
/// Never throws: Fast DDS calls it on its own threads.
template <typename Wire>
class SampleListener : public fdds::DataReaderListener {
 public:
  SampleListener(Mailbox* mailbox, const GuidPrefix_t* own_prefix)
      : mailbox_(mailbox), own_prefix_(own_prefix) {}

  void on_data_available(fdds::DataReader* reader) override {
    try {
      Wire sample;
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
        if (!info.valid_data) {
          continue;
        }
        const GUID_t writer = info.sample_identity.writer_guid();
        if (writer.guidPrefix == *own_prefix_) {
          continue;
        }
        deliver(sample, writer);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "swarm_dds: listener error: %s\n", e.what());
    }
  }

 protected:
  Mailbox* mailbox_;

 private:
  void deliver(const Wire& sample, const GUID_t& writer) {
    auto decoded = fromWire(sample);
    if (!decoded) {
      mailbox_->countUndecodable();
      return;
    }
    if constexpr (std::is_same_v<Wire, swarm_idl::Trajectory>) {
      mailbox_->pushTrajectory(std::move(*decoded.value), writer);
    } else if constexpr (std::is_same_v<Wire, swarm_idl::VehicleState>) {
      mailbox_->pushState(std::move(*decoded.value), writer);
    } else {
      mailbox_->pushObstacle(std::move(*decoded.value), writer);
    }
  }

  const GuidPrefix_t* own_prefix_;
};

/// Trajectory reader listener: samples plus writer liveliness → lost vehicles.
class TrajectoryListener : public SampleListener<swarm_idl::Trajectory> {
 public:
  using SampleListener::SampleListener;

  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    const GUID_t writer = eprosima::fastrtps::rtps::iHandle2GUID(status.last_publication_handle);
    if (status.not_alive_count_change > 0) {
      mailbox_->writerLost(writer);
    } else if (status.alive_count_change > 0) {
      mailbox_->writerAlive(writer);
    }
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    if (status.current_count_change < 0) {
      mailbox_->writerGone(eprosima::fastrtps::rtps::iHandle2GUID(status.last_publication_handle));
    }
  }
};

/// One participant with one writer and (up to) one reader per topic. Owns every entity and
/// deletes them in reverse order of creation.
class FastDdsTransport final : public agent::Transport {
 public:
  explicit FastDdsTransport(const DdsOptions& options)
      : options_(options),
        mailbox_(!options.security_dir.empty()),
        discovery_listener_(&mailbox_),
        trajectory_listener_(&mailbox_, &own_prefix_),
        state_listener_(&mailbox_, &own_prefix_),
        obstacle_listener_(&mailbox_, &own_prefix_) {
    try {
      setUp();
    } catch (...) {
      tearDown();
      throw;
    }
  }

  ~FastDdsTransport() override { tearDown(); }

  FastDdsTransport(const FastDdsTransport&) = delete;
  FastDdsTransport& operator=(const FastDdsTransport&) = delete;

  void publishTrajectory(const msg::Trajectory& t) override {
    swarm_idl::Trajectory w = toWire(t);
    const std::lock_guard<std::mutex> lock(entities_mutex_);
    check(trajectory_writer_->write(&w, fdds::HANDLE_NIL), "writing a trajectory");
  }

  void publishState(const msg::VehicleState& s) override {
    swarm_idl::VehicleState w = toWire(s);
    const std::lock_guard<std::mutex> lock(entities_mutex_);
    check(state_writer_->write(&w, fdds::HANDLE_NIL), "writing a vehicle state");
  }

  void publishObstacle(const msg::Obstacle& o) override {
    swarm_idl::Obstacle w = toWire(o);
    const std::lock_guard<std::mutex> lock(entities_mutex_);
    check(obstacle_writer_->write(&w, fdds::HANDLE_NIL), "writing an obstacle");
  }

  agent::Inbox poll() override {
    return mailbox_.drain(wire_failures_.exchange(0, std::memory_order_relaxed));
  }

  /// Only a secured participant rejoins: Fast DDS 2.9 never retries a failed PKI-DH handshake.
  bool rejoin() override {
    if (options_.security_dir.empty()) return false;
    const std::lock_guard<std::mutex> lock(entities_mutex_);
    tearDown();
    try {
      setUp();
    } catch (...) {
      tearDown();
      throw;
    }
    return true;
  }

 private:
  void setUp() {
    options_.validate();
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    const fdds::DomainParticipantQos pqos = participantQosFor(options_);
    const bool secured = !options_.security_dir.empty();
    // Secured: writers publish in the partition of this participant's identity, readers
    // subscribe in every partition and check each sample's writer (docs/security.md).
    publish_partition_ = secured ? identityName(options_.security_dir) : "";
    // The status mask leaves every entity callback to the entities' own listeners; the
    // discovery callbacks are not masked.
    participant_ =
        require(factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain_id), pqos,
                                            secured ? &discovery_listener_ : nullptr,
                                            fdds::StatusMask::none()),
                "creating the participant on domain " + std::to_string(options_.domain_id));
    own_prefix_ = participant_->guid().guidPrefix;

    fdds::TypeSupport trajectory_type(
        new CountingType<swarm_idl::TrajectoryPubSubType>(&wire_failures_));
    fdds::TypeSupport state_type(
        new CountingType<swarm_idl::VehicleStatePubSubType>(&wire_failures_));
    fdds::TypeSupport obstacle_type(
        new CountingType<swarm_idl::ObstaclePubSubType>(&wire_failures_));
    check(trajectory_type.register_type(participant_), "registering the trajectory type");
    check(state_type.register_type(participant_), "registering the vehicle state type");
    check(obstacle_type.register_type(participant_), "registering the obstacle type");

    trajectory_topic_ = makeTopic(kTrajectoryTopic, trajectory_type.get_type_name());
    state_topic_ = makeTopic(kStateTopic, state_type.get_type_name());
    obstacle_topic_ = makeTopic(kObstacleTopic, obstacle_type.get_type_name());

    fdds::PublisherQos publisher_qos = participant_->get_default_publisher_qos();
    fdds::SubscriberQos subscriber_qos = participant_->get_default_subscriber_qos();
    if (secured) {
      publisher_qos.partition().push_back(publish_partition_.c_str());
      subscriber_qos.partition().push_back(kAnyPartition);
    }
    publisher_ = require(participant_->create_publisher(publisher_qos), "creating the publisher");
    subscriber_ =
        require(participant_->create_subscriber(subscriber_qos), "creating the subscriber");

    trajectory_writer_ =
        makeWriter(trajectory_topic_, kTrajectoryWriterProfile, applyTrajectoryWriterQos);
    state_writer_ = makeWriter(state_topic_, kStateWriterProfile, applyStateWriterQos);
    obstacle_writer_ = makeWriter(obstacle_topic_, kObstacleWriterProfile, applyObstacleWriterQos);

    trajectory_reader_ = makeReader(trajectory_topic_, kTrajectoryReaderProfile,
                                    applyTrajectoryReaderQos, &trajectory_listener_);
    if (options_.subscribe_states) {
      state_reader_ =
          makeReader(state_topic_, kStateReaderProfile, applyStateReaderQos, &state_listener_);
    }
    obstacle_reader_ = makeReader(obstacle_topic_, kObstacleReaderProfile, applyObstacleReaderQos,
                                  &obstacle_listener_);
  }

  fdds::Topic* makeTopic(const char* name, const std::string& type) {
    return require(participant_->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT),
                   std::string("creating topic ") + name);
  }

  template <typename Apply>
  fdds::DataWriter* makeWriter(fdds::Topic* topic, const char* profile, Apply apply) {
    fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
    if (!options_.profiles_file.empty()) {
      // The entity profile is optional: without it the Fast DDS defaults are the base.
      publisher_->get_datawriter_qos_from_profile(profile, qos);
    }
    apply(options_, qos);
    // Access control refuses a writer in a partition the permissions do not grant.
    const std::string where =
        publish_partition_.empty() ? "" : " in partition " + publish_partition_;
    return require(publisher_->create_datawriter(topic, qos, nullptr),
                   "creating the writer of " + topic->get_name() + where);
  }

  template <typename Apply>
  fdds::DataReader* makeReader(fdds::Topic* topic, const char* profile, Apply apply,
                               fdds::DataReaderListener* listener) {
    fdds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
    if (!options_.profiles_file.empty()) {
      // The entity profile is optional: without it the Fast DDS defaults are the base.
      subscriber_->get_datareader_qos_from_profile(profile, qos);
    }
    apply(options_, qos);
    return require(subscriber_->create_datareader(topic, qos, listener),
                   "creating the reader of " + topic->get_name());
  }

  /// Deletes whatever was created, readers first so no listener runs during the rest.
  /// Never throws; failures are reported on stderr (a destructor has nobody to tell).
  void tearDown() noexcept {
    const auto report = detail::reportTeardown;
    if (participant_ == nullptr) {
      return;
    }
    for (fdds::DataReader** r : {&obstacle_reader_, &state_reader_, &trajectory_reader_}) {
      if (*r != nullptr) {
        report(subscriber_->delete_datareader(*r), "a reader");
        *r = nullptr;
      }
    }
    for (fdds::DataWriter** w : {&obstacle_writer_, &state_writer_, &trajectory_writer_}) {
      if (*w != nullptr) {
        report(publisher_->delete_datawriter(*w), "a writer");
        *w = nullptr;
      }
    }
    if (subscriber_ != nullptr) {
      report(participant_->delete_subscriber(subscriber_), "the subscriber");
      subscriber_ = nullptr;
    }
    if (publisher_ != nullptr) {
      report(participant_->delete_publisher(publisher_), "the publisher");
      publisher_ = nullptr;
    }
    for (fdds::Topic** t : {&obstacle_topic_, &state_topic_, &trajectory_topic_}) {
      if (*t != nullptr) {
        report(participant_->delete_topic(*t), "a topic");
        *t = nullptr;
      }
    }
    report(fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_),
           "the participant");
    participant_ = nullptr;
  }

  DdsOptions options_;
  /// Secured: the common name of this participant's certificate; empty: the default partition.
  std::string publish_partition_;
  Mailbox mailbox_;
  DiscoveryListener discovery_listener_;
  std::atomic<std::uint64_t> wire_failures_{0};
  GuidPrefix_t own_prefix_;
  TrajectoryListener trajectory_listener_;
  SampleListener<swarm_idl::VehicleState> state_listener_;
  SampleListener<swarm_idl::Obstacle> obstacle_listener_;

  /// Held while writing and while rejoin replaces the entities (the heartbeat thread writes).
  std::mutex entities_mutex_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* trajectory_topic_ = nullptr;
  fdds::Topic* state_topic_ = nullptr;
  fdds::Topic* obstacle_topic_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataWriter* trajectory_writer_ = nullptr;
  fdds::DataWriter* state_writer_ = nullptr;
  fdds::DataWriter* obstacle_writer_ = nullptr;
  fdds::DataReader* trajectory_reader_ = nullptr;
  fdds::DataReader* state_reader_ = nullptr;
  fdds::DataReader* obstacle_reader_ = nullptr;
};

}  // namespace

std::unique_ptr<agent::Transport> makeFastDdsTransport(const DdsOptions& options) {
  return std::make_unique<FastDdsTransport>(options);
}

}  // namespace swarm::dds
