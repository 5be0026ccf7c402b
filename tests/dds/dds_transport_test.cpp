/// FastDdsTransport in one process: option validation, and malformed wire samples injected by a
/// raw participant are counted as undecodable without crashing or being delivered.

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <algorithm>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstring>
#include <thread>

#include "support/synthetic.h"
#include "swarm/dds/convert.h"
#include "swarm/dds/fast_dds_transport.h"
#include "swarm/dds/qos.h"
#include "swarmPubSubTypes.h"

namespace swarm::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

TEST(DdsOptionsValidate, NamesTheBadField) {
  DdsOptions o;
  o.transport = "tcp";
  try {
    o.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DdsOptions.transport = 'tcp': must be 'udp' or 'builtin'");
  }
  o = DdsOptions{};
  o.discovery = "initial_peers";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = DdsOptions{};
  o.liveliness_lease_s = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = DdsOptions{};
  o.domain_id = 300;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = DdsOptions{};
  o.liveliness_lease_s = o.participant_lease_s;  // a killed vehicle must be lost before dropped
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = DdsOptions{};
  o.participant_announcement_s = o.participant_lease_s;  // announcements inside the lease
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = DdsOptions{};
  o.participant_announcement_s = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_NO_THROW(DdsOptions{}.validate());
}

TEST(DdsTransport, BadPeerAddressIsRejectedAtCreation) {
  DdsOptions o;
  o.domain_id = 120;
  o.discovery = "initial_peers";
  o.initial_peers = {"not-an-ip"};
  EXPECT_THROW(makeFastDdsTransport(o), std::invalid_argument);
  o.initial_peers = {"127.0.0.1:99999"};
  EXPECT_THROW(makeFastDdsTransport(o), std::invalid_argument);
}

TEST(DdsTransport, MissingProfilesFileFailsClearly) {
  DdsOptions o;
  o.domain_id = 121;
  o.profiles_file = "/nonexistent/profiles.xml";
  try {
    makeFastDdsTransport(o);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("loading XML profiles '/nonexistent/profiles.xml'"),
              std::string::npos)
        << e.what();
  }
}

/// A type that registers under the trajectory's name but writes arbitrary bytes: what a buggy
/// or hostile peer could put on the wire.
class GarbageType : public fdds::TopicDataType {
 public:
  GarbageType() {
    setName(swarm_idl::TrajectoryPubSubType().getName());
    m_typeSize = 256;
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* bytes = static_cast<const std::vector<unsigned char>*>(data);
    std::memcpy(payload->data, bytes->data(), bytes->size());
    payload->length = static_cast<std::uint32_t>(bytes->size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto* bytes = static_cast<const std::vector<unsigned char>*>(data);
    return [n = bytes->size()]() { return static_cast<std::uint32_t>(n); };
  }
  /// One instance per payload length, so KEEP_LAST 1 never replaces one test payload by another.
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    handle->value[0] = 0xAB;
    handle->value[1] =
        static_cast<unsigned char>(static_cast<const std::vector<unsigned char>*>(data)->size());
    return true;
  }
  void* createData() override { return new std::vector<unsigned char>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<unsigned char>*>(data); }
};

/// A raw participant with one trajectory-topic writer of the given type.
class RawWriter {
 public:
  RawWriter(int domain, fdds::TypeSupport type) {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    participant_ = f->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT);
    EXPECT_NE(participant_, nullptr);
    EXPECT_EQ(type.register_type(participant_), ReturnCode::RETCODE_OK);
    topic_ =
        participant_->create_topic(kTrajectoryTopic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
    applyTrajectoryWriterQos(DdsOptions{}, qos);
    qos.resource_limits().max_samples_per_instance = 1;
    writer_ = publisher_->create_datawriter(topic_, qos, &listener_);
    EXPECT_NE(writer_, nullptr);
  }
  ~RawWriter() {
    publisher_->delete_datawriter(writer_);
    participant_->delete_publisher(publisher_);
    participant_->delete_topic(topic_);
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  /// Waits (bounded) until a reader matched this writer.
  bool waitMatched(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (listener_.matched.load() > 0) {
        return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  fdds::DataWriter* writer() { return writer_; }

 private:
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
  struct Listener : fdds::DataWriterListener {
    void on_publication_matched(fdds::DataWriter*,
                                const fdds::PublicationMatchedStatus& s) override {
      matched = s.current_count;
    }
    std::atomic<int> matched{0};
  };
  Listener listener_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* topic_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
};

/// Polls `t` until `done(accumulated)` or the timeout; returns the accumulated inbox.
agent::Inbox pollUntil(agent::Transport& t, const std::function<bool(const agent::Inbox&)>& done,
                       std::chrono::milliseconds timeout) {
  agent::Inbox all;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    agent::Inbox in = t.poll();
    all.undecodable += in.undecodable;
    for (auto& x : in.trajectories) all.trajectories.push_back(std::move(x));
    for (auto& x : in.states) all.states.push_back(x);
    for (auto& x : in.obstacles) all.obstacles.push_back(x);
    for (auto& x : in.lost_vehicles) all.lost_vehicles.push_back(x);
    for (auto& x : in.trajectory_writers) all.trajectory_writers.push_back(std::move(x));
    for (auto& x : in.duplicate_writers) all.duplicate_writers.push_back(std::move(x));
    if (done(all)) {
      break;
    }
    std::this_thread::sleep_for(5ms);
  }
  return all;
}

TEST(DdsTransport, StructurallyInvalidSampleIsCountedNotDelivered) {
  const int domain = 122;
  DdsOptions o;
  o.domain_id = domain;
  auto transport = makeFastDdsTransport(o);
  RawWriter raw(domain, fdds::TypeSupport(new swarm_idl::TrajectoryPubSubType()));
  ASSERT_TRUE(raw.waitMatched(10s));
  swarm_idl::Trajectory bad = toWire(testing::syntheticTrajectory(3, 1));
  bad.status(42);
  ASSERT_EQ(raw.writer()->write(&bad, fdds::HANDLE_NIL),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  swarm_idl::Trajectory good = toWire(testing::syntheticTrajectory(4, 1));
  ASSERT_EQ(raw.writer()->write(&good, fdds::HANDLE_NIL),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  const agent::Inbox in = pollUntil(
      *transport,
      [](const agent::Inbox& i) { return i.undecodable >= 1 && !i.trajectories.empty(); }, 10s);
  EXPECT_EQ(in.undecodable, 1u);
  ASSERT_EQ(in.trajectories.size(), 1u);
  EXPECT_EQ(in.trajectories[0].vehicle, VehicleId(4));
}

TEST(DdsTransport, GarbageBytesAreCountedAndTheTransportKeepsWorking) {
  const int domain = 123;
  DdsOptions o;
  o.domain_id = domain;
  auto transport = makeFastDdsTransport(o);
  {
    RawWriter raw(domain, fdds::TypeSupport(new GarbageType()));
    ASSERT_TRUE(raw.waitMatched(10s));
    // CDR little-endian encapsulation, vehicle id, then a sequence length of 2^32-1.
    std::vector<unsigned char> huge_length = {0x00, 0x01, 0x00, 0x00, 7,    0,    0,    0,
                                              1,    0,    0,    0,    1,    0,    0,    0,
                                              0,    0,    0,    0,    0xFF, 0xFF, 0xFF, 0xFF};
    std::vector<unsigned char> truncated = {0x00, 0x01, 0x00, 0x00, 7, 0};
    ASSERT_EQ(raw.writer()->write(&huge_length, fdds::HANDLE_NIL),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    ASSERT_EQ(raw.writer()->write(&truncated, fdds::HANDLE_NIL),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    const agent::Inbox in = pollUntil(
        *transport, [](const agent::Inbox& i) { return i.undecodable >= 2; }, 10s);
    EXPECT_EQ(in.undecodable, 2u);
    EXPECT_TRUE(in.trajectories.empty());
  }
  // A well-formed writer afterwards is still received.
  RawWriter raw(domain, fdds::TypeSupport(new swarm_idl::TrajectoryPubSubType()));
  ASSERT_TRUE(raw.waitMatched(10s));
  swarm_idl::Trajectory good = toWire(testing::syntheticTrajectory(5, 2));
  ASSERT_EQ(raw.writer()->write(&good, fdds::HANDLE_NIL),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  const agent::Inbox in = pollUntil(
      *transport, [](const agent::Inbox& i) { return !i.trajectories.empty(); }, 10s);
  ASSERT_EQ(in.trajectories.size(), 1u);
  EXPECT_TRUE(testing::sameTrajectory(in.trajectories[0], testing::syntheticTrajectory(5, 2)));
}

TEST(DdsTransport, OwnSamplesAreNotDeliveredBack) {
  DdsOptions o;
  o.domain_id = 124;
  auto a = makeFastDdsTransport(o);
  auto b = makeFastDdsTransport(o);
  a->publishTrajectory(testing::syntheticTrajectory(1, 1));
  const agent::Inbox at_b = pollUntil(
      *b, [](const agent::Inbox& i) { return !i.trajectories.empty(); }, 10s);
  ASSERT_EQ(at_b.trajectories.size(), 1u);
  EXPECT_TRUE(a->poll().trajectories.empty());
}

/// Unsecured, Fast DDS retries discovery by itself: rejoin declines and the transport is unchanged
/// (the secured rejoin is tested in tests/security).
TEST(DdsTransport, UnsecuredRejoinDeclinesAndKeepsDelivering) {
  DdsOptions o;
  o.domain_id = 126;
  auto a = makeFastDdsTransport(o);
  auto b = makeFastDdsTransport(o);
  EXPECT_FALSE(a->rejoin());
  a->publishTrajectory(testing::syntheticTrajectory(1, 1));
  const agent::Inbox at_b = pollUntil(
      *b, [](const agent::Inbox& i) { return !i.trajectories.empty(); }, 10s);
  ASSERT_EQ(at_b.trajectories.size(), 1u);
}

TEST(DdsTransport, StatesAndObstaclesArriveAndStatesCanBeSkipped) {
  DdsOptions o;
  o.domain_id = 125;
  auto a = makeFastDdsTransport(o);
  auto b = makeFastDdsTransport(o);
  o.subscribe_states = false;
  auto c = makeFastDdsTransport(o);
  msg::Obstacle obstacle;
  obstacle.id = 31;
  obstacle.shape = msg::ObstacleShape::kBox;
  a->publishObstacle(obstacle);
  msg::VehicleState state;
  state.vehicle = VehicleId(2);
  state.phase = msg::Phase::kFlying;
  state.heard = {VehicleId(1), VehicleId(3), VehicleId(7)};
  // Best effort: keep publishing until the state arrives (discovery may still be running).
  agent::Inbox at_b;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (at_b.states.empty() && std::chrono::steady_clock::now() < deadline) {
    a->publishState(state);
    at_b = pollUntil(
        *b, [](const agent::Inbox& i) { return !i.states.empty(); }, 50ms);
  }
  ASSERT_FALSE(at_b.states.empty());
  EXPECT_EQ(at_b.states[0].phase, msg::Phase::kFlying);
  EXPECT_EQ(at_b.states[0].heard, state.heard);
  const agent::Inbox at_c = pollUntil(
      *c, [](const agent::Inbox& i) { return !i.obstacles.empty(); }, 10s);
  ASSERT_EQ(at_c.obstacles.size(), 1u);
  EXPECT_EQ(at_c.obstacles[0].id, 31u);
  EXPECT_EQ(at_c.obstacles[0].shape, msg::ObstacleShape::kBox);
  EXPECT_TRUE(at_c.states.empty());
}

/// A state's age counts from its arrival at the transport, not from the poll: a loop that
/// stalls before polling (issue 12: a 53 s re-route under load made peers that had left look
/// 37 s off the clock) still reads when each state arrived.
TEST(DdsTransport, StateAgesCountFromArrivalNotFromThePoll) {
  DdsOptions o;
  o.domain_id = 128;
  auto a = makeFastDdsTransport(o);
  auto b = makeFastDdsTransport(o);
  msg::VehicleState state;
  state.vehicle = VehicleId(2);
  state.phase = msg::Phase::kFlying;
  agent::Inbox warm;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (warm.states.empty() && std::chrono::steady_clock::now() < deadline) {
    a->publishState(state);
    warm = pollUntil(
        *b, [](const agent::Inbox& i) { return !i.states.empty(); }, 50ms);
  }
  ASSERT_FALSE(warm.states.empty()) << "discovery did not complete";
  agent::Inbox late;
  for (int attempt = 0; attempt < 5 && late.states.empty(); ++attempt) {
    a->publishState(state);
    std::this_thread::sleep_for(1200ms);  // the reader's loop is busy elsewhere
    late = b->poll();
  }
  ASSERT_FALSE(late.states.empty());
  ASSERT_EQ(late.state_ages_wall_s.size(), late.states.size());
  const double oldest =
      *std::max_element(late.state_ages_wall_s.begin(), late.state_ages_wall_s.end());
  EXPECT_GE(oldest, 1.0) << "the state arrived just after it was sent, 1.2 s before the poll";
  EXPECT_LT(oldest, 5.0);
  const double now = 1000.0;
  EXPECT_DOUBLE_EQ(late.stateReceivedWall_s(0, now), now - late.state_ages_wall_s[0]);
}

/// One participant per vehicle id (agent/sender_binding.h): a second participant publishing as
/// vehicle 3 is refused and reported with its writer's GUID; once the first leaves without having
/// said it finished (a rejoin), the second one's latest trajectory is delivered at once.
/// A synthetic trajectory that starts now (only a valid sample binds an id).
msg::Trajectory liveTrajectory(std::uint32_t vehicle, std::uint32_t revision) {
  msg::Trajectory t = testing::syntheticTrajectory(vehicle, revision);
  const double now =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  t.launch_wall_s = now;
  t.start_wall_s = now;
  return t;
}

TEST(DdsTransport, SecondWriterForABoundVehicleIsRefusedUntilTheFirstLeaves) {
  DdsOptions o;
  o.domain_id = 127;
  auto real = makeFastDdsTransport(o);
  auto spoof = makeFastDdsTransport(o);
  auto reader = makeFastDdsTransport(o);
  real->publishTrajectory(liveTrajectory(3, 1));
  const agent::Inbox first = pollUntil(
      *reader, [](const agent::Inbox& i) { return !i.trajectories.empty(); }, 10s);
  ASSERT_EQ(first.trajectories.size(), 1u);
  ASSERT_EQ(first.trajectory_writers.size(), 1u);
  EXPECT_FALSE(first.trajectory_writers[0].empty());
  spoof->publishTrajectory(liveTrajectory(3, 9));
  const agent::Inbox refused = pollUntil(
      *reader, [](const agent::Inbox& i) { return !i.duplicate_writers.empty(); }, 10s);
  ASSERT_EQ(refused.duplicate_writers.size(), 1u);
  EXPECT_TRUE(refused.trajectories.empty()) << "the spoof's revision 9 is not delivered";
  const agent::DuplicateWriterSample& d = refused.duplicate_writers[0];
  EXPECT_EQ(d.vehicle, VehicleId(3));
  EXPECT_EQ(d.kind, "trajectory");
  EXPECT_NE(d.sender, first.trajectory_writers[0]);
  EXPECT_EQ(first.trajectory_writers[0].rfind(d.bound_sender, 0), 0u)
      << "bound to the real writer's participant";
  real.reset();
  const agent::Inbox after = pollUntil(
      *reader, [](const agent::Inbox& i) { return !i.trajectories.empty(); }, 10s);
  ASSERT_EQ(after.trajectories.size(), 1u);
  EXPECT_EQ(after.trajectories[0].revision, 9u);
  EXPECT_TRUE(after.lost_vehicles.empty()) << "an orderly leave is not a loss";
}

}  // namespace
}  // namespace swarm::dds
