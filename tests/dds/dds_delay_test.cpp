/// The delaying transport (--inject-delay-ms): a participant that installs it hears every sample
/// at least the injected delay after it was written, in the order it was sent, while an
/// undelayed participant on the same domain hears the same sample far sooner.

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>
#include <vector>

#include "support/synthetic.h"
#include "swarm/dds/delay_transport.h"
#include "swarm/dds/fast_dds_transport.h"

namespace swarm::dds {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr double kInjectedDelayMs = 200.0;
/// Samples measured per run; the lower bound must hold for every one of them.
constexpr std::uint32_t kSamples = 6;

/// A participant of this test. Fast DDS hands samples between participants of one process
/// straight over, past every transport; the swarm runs one participant per process, so the test
/// turns that off to make its participants talk through their transports as vehicles do.
std::unique_ptr<agent::Transport> participant(int domain, double delay_ms) {
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  DdsOptions o;
  o.domain_id = domain;
  o.inject_delay_ms = delay_ms;
  return makeFastDdsTransport(o);
}

/// True once `inbox` holds a trajectory of `revision`.
bool hasRevision(const agent::Inbox& inbox, std::uint32_t revision) {
  return std::any_of(inbox.trajectories.begin(), inbox.trajectories.end(),
                     [revision](const msg::Trajectory& t) { return t.revision == revision; });
}

/// Publishes revision 1 until both readers hold it (discovery and matching are done, and the
/// delayed side's discovery is itself delayed). Returns false after `timeout`.
bool waitMatched(agent::Transport& writer, agent::Transport& a, agent::Transport& b,
                 std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  bool at_a = false;
  bool at_b = false;
  while (Clock::now() < deadline && !(at_a && at_b)) {
    writer.publishTrajectory(testing::syntheticTrajectory(1, 1));
    std::this_thread::sleep_for(50ms);
    at_a = at_a || hasRevision(a.poll(), 1);
    at_b = at_b || hasRevision(b.poll(), 1);
  }
  return at_a && at_b;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(DelayTransportDescriptor, RejectsBadArguments) {
  EXPECT_THROW(makeDelayedUdpv4Descriptor(-1.0), std::invalid_argument);
  EXPECT_THROW(DelayTransportDescriptor(nullptr, 1ms), std::invalid_argument);
  EXPECT_EQ(makeDelayedUdpv4Descriptor(2.5)->delay, 2500us);
}

TEST(DelayTransport, SampleArrivesNoSoonerThanTheInjectedDelay) {
  const int domain = 80;
  auto writer = participant(domain, 0.0);
  auto delayed = participant(domain, kInjectedDelayMs);
  auto direct = participant(domain, 0.0);
  ASSERT_TRUE(waitMatched(*writer, *delayed, *direct, 20s));

  std::vector<double> delayed_ms;
  std::vector<double> direct_ms;
  for (std::uint32_t revision = 2; revision < 2 + kSamples; ++revision) {
    const auto sent = Clock::now();
    writer->publishTrajectory(testing::syntheticTrajectory(1, revision));
    std::optional<Clock::time_point> at_delayed;
    std::optional<Clock::time_point> at_direct;
    const auto deadline = sent + 10s;
    while ((!at_delayed || !at_direct) && Clock::now() < deadline) {
      if (!at_delayed && hasRevision(delayed->poll(), revision)) at_delayed = Clock::now();
      if (!at_direct && hasRevision(direct->poll(), revision)) at_direct = Clock::now();
      std::this_thread::sleep_for(1ms);
    }
    ASSERT_TRUE(at_delayed && at_direct) << "revision " << revision << " was not delivered";
    delayed_ms.push_back(std::chrono::duration<double, std::milli>(*at_delayed - sent).count());
    direct_ms.push_back(std::chrono::duration<double, std::milli>(*at_direct - sent).count());
  }

  for (std::size_t i = 0; i < kSamples; ++i) {
    EXPECT_GE(delayed_ms[i], kInjectedDelayMs) << "sample " << i;
    std::cout << "sample " << i << ": delayed " << delayed_ms[i] << " ms, direct " << direct_ms[i]
              << " ms\n";
  }
  // The bound above comes from the shim, not from a slow machine: the same samples reach the
  // undelayed participant well inside the injected delay.
  EXPECT_LT(median(direct_ms), kInjectedDelayMs);
  ::testing::Test::RecordProperty("delayed_median_ms", std::to_string(median(delayed_ms)));
  ::testing::Test::RecordProperty("direct_median_ms", std::to_string(median(direct_ms)));
}

TEST(DelayTransport, HeldMessagesKeepTheirOrder) {
  const int domain = 81;
  auto writer = participant(domain, 0.0);
  auto delayed = participant(domain, 50.0);
  auto direct = participant(domain, 0.0);
  ASSERT_TRUE(waitMatched(*writer, *delayed, *direct, 20s));

  constexpr int kStates = 40;
  for (int i = 1; i <= kStates; ++i) {
    msg::VehicleState s;
    s.vehicle = VehicleId(1);
    s.sent_wall_s = 1.7e9 + i;
    writer->publishState(s);
    std::this_thread::sleep_for(2ms);
  }
  std::vector<double> times;
  const auto deadline = Clock::now() + 10s;
  while (Clock::now() < deadline && (times.empty() || times.back() < 1.7e9 + kStates)) {
    for (const auto& s : delayed->poll().states) times.push_back(s.sent_wall_s);
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_FALSE(times.empty());
  // Best effort may lose a state, but the shim must never reorder them.
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  EXPECT_EQ(std::adjacent_find(times.begin(), times.end()), times.end()) << "a state came twice";
  EXPECT_GE(times.size(), static_cast<std::size_t>(kStates / 2));
}

}  // namespace
}  // namespace swarm::dds
