#include "swarm/dds/fast_dds_transport.h"

#include "return_codes.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

#include "swarm.h"
#include "swarm/dds/convert.h"
#include "swarm/dds/qos.h"
#include "swarmPubSubTypes.h"

namespace swarm::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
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

/// Thread-safe store between DDS listener threads (push) and the vehicle loop (poll).
class Mailbox {
 public:
  /// Records a decoded trajectory and which writer (vehicle) sent it.
  void pushTrajectory(msg::Trajectory t, const GUID_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    WriterRecord& record = writers_[writer];
    record.vehicles.insert(t.vehicle);
    record.lost = false;
    latest_writer_[t.vehicle] = writer;
    inbox_.trajectories.push_back(std::move(t));
  }
  /// Records a decoded state.
  void pushState(msg::VehicleState s) {
    std::lock_guard<std::mutex> lock(mutex_);
    inbox_.states.push_back(std::move(s));
  }
  /// Records a decoded obstacle.
  void pushObstacle(msg::Obstacle o) {
    std::lock_guard<std::mutex> lock(mutex_);
    inbox_.obstacles.push_back(std::move(o));
  }
  /// Counts a sample that deserialized but failed structural decoding.
  void countUndecodable() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++inbox_.undecodable;
  }
  /// A trajectory writer's liveliness expired: report its vehicle once per loss.
  void writerLost(const GUID_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = writers_.find(writer);
    if (it != writers_.end() && !it->second.lost) {
      it->second.lost = true;
      // A restarted vehicle publishes from a new writer: the old one's loss is not its loss.
      for (VehicleId v : it->second.vehicles) {
        if (latest_writer_[v] == writer) inbox_.lost_vehicles.push_back(v);
      }
    }
  }
  /// A trajectory writer is alive again (or for the first time).
  void writerAlive(const GUID_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = writers_.find(writer);
    if (it != writers_.end() && it->second.lost) {
      it->second.lost = false;
      inbox_.recovered_vehicles.insert(inbox_.recovered_vehicles.end(), it->second.vehicles.begin(),
                                       it->second.vehicles.end());
    }
  }
  /// A writer unmatched (deleted or its participant dropped): forget it.
  void writerGone(const GUID_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    writers_.erase(writer);
  }
  /// Moves out everything received so far; adds the wire-level deserialization failures.
  agent::Inbox drain(std::uint64_t wire_failures) {
    std::lock_guard<std::mutex> lock(mutex_);
    agent::Inbox out = std::move(inbox_);
    inbox_ = agent::Inbox{};
    out.undecodable += wire_failures;
    return out;
  }

 private:
  /// The vehicles a writer published (one per vehicle process; tools may publish several).
  struct WriterRecord {
    std::set<VehicleId> vehicles;
    bool lost = false;
  };
  std::mutex mutex_;
  agent::Inbox inbox_;
  std::map<GUID_t, WriterRecord> writers_;
  std::map<VehicleId, GUID_t> latest_writer_;  ///< the writer of each vehicle's latest sample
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
      mailbox_->pushState(std::move(*decoded.value));
    } else {
      mailbox_->pushObstacle(std::move(*decoded.value));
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
    check(trajectory_writer_->write(&w, fdds::HANDLE_NIL), "writing a trajectory");
  }

  void publishState(const msg::VehicleState& s) override {
    swarm_idl::VehicleState w = toWire(s);
    check(state_writer_->write(&w, fdds::HANDLE_NIL), "writing a vehicle state");
  }

  void publishObstacle(const msg::Obstacle& o) override {
    swarm_idl::Obstacle w = toWire(o);
    check(obstacle_writer_->write(&w, fdds::HANDLE_NIL), "writing an obstacle");
  }

  agent::Inbox poll() override {
    return mailbox_.drain(wire_failures_.exchange(0, std::memory_order_relaxed));
  }

  /// Only a secured participant rejoins: Fast DDS 2.9 never retries a failed PKI-DH handshake.
  bool rejoin() override {
    if (options_.security_dir.empty()) return false;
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
    participant_ = require(
        factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain_id), pqos),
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

    publisher_ = require(participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT),
                         "creating the publisher");
    subscriber_ = require(participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT),
                          "creating the subscriber");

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
    return require(publisher_->create_datawriter(topic, qos, nullptr),
                   "creating the writer of " + topic->get_name());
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
  Mailbox mailbox_;
  std::atomic<std::uint64_t> wire_failures_{0};
  GuidPrefix_t own_prefix_;
  TrajectoryListener trajectory_listener_;
  SampleListener<swarm_idl::VehicleState> state_listener_;
  SampleListener<swarm_idl::Obstacle> obstacle_listener_;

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
