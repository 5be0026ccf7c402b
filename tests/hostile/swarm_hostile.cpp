/// swarm_hostile: a publisher that is not a member of the swarm, for the hostile-peer test
/// (issue 15). It joins the domain as an ordinary participant and, every tick for --duration-s
/// (or until SIGTERM or SIGINT), writes on the swarm's trajectory and state topics (wire types,
/// so it can break any field):
/// - malformed samples under id 77: NaN/Inf knots and control points, decreasing knots, a
///   wrong knot count, degree 0 and 200, format_version 0, status 7, phase 9, NaN positions,
///   unsorted heard lists;
/// - a flood of --flood-points-point trajectories under id 4242 at --flood-hz;
/// - vehicle 99 (not in the scenario) flying a plausible trajectory that parks at --park;
/// - ids 0 and 109 with format_version 999, parked at --stray;
/// - a spoof of --spoof-vehicle with revisions from kSpoofRevisionBase, its own knots (from
///   kSpoofKnotStart) and states at --spoof-at with revisions from kSpoofRevisionBase:
///   recognisable wherever they end up.
/// Output: one JSON line per event on stdout, the last {"event": "done", <counts>}.
/// Exit codes: 0 ran, 2 bad arguments, 3 a DDS entity was refused.

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "swarm.h"
#include "swarm/dds/fast_dds_transport.h"
#include "swarm/dds/qos.h"
#include "swarmPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

/// Spoofed revisions start here, far above any real vehicle's.
constexpr std::uint32_t kSpoofRevisionBase = 1000000;
/// The spoof's knots start at this simulated second (real plans start near 0).
constexpr double kSpoofKnotStart = 500.0;
constexpr std::uint32_t kMalformedId = 77;

/// Set by SIGTERM or SIGINT: stop publishing and report what was written, as at --duration-s.
std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop = true; }
constexpr std::uint32_t kFloodId = 4242;
constexpr std::uint32_t kStrangerId = 99;
/// The wire format the swarm speaks (agent/dds convert.cpp).
constexpr std::uint16_t kFormat = 3;

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

swarm_idl::Point point(double x, double y, double z) {
  swarm_idl::Point p;
  p.x(x);
  p.y(y);
  p.z(z);
  return p;
}

/// A clamped cubic along the segment a→b with n control points over duration_s (simulated),
/// knots from t0_s: uniform motion.
swarm_idl::Trajectory line(std::uint32_t id, const swarm_idl::Point& a, const swarm_idl::Point& b,
                           int n, double t0_s, double duration_s, double start_wall_s) {
  swarm_idl::Trajectory w;
  w.vehicle_id(id);
  w.format_version(kFormat);
  w.revision(1);
  w.launch_wall_s(start_wall_s);
  w.start_wall_s(start_wall_s);
  w.time_scale(5.0);
  w.roadmap_digest("hostile");
  w.degree(3);
  w.status(1);
  w.path_length_m(std::hypot(b.x() - a.x(), b.y() - a.y(), b.z() - a.z()));
  for (int i = 0; i < n; ++i) {
    const double f = static_cast<double>(i) / (n - 1);
    w.control_points().push_back(point(a.x() + f * (b.x() - a.x()), a.y() + f * (b.y() - a.y()),
                                       a.z() + f * (b.z() - a.z())));
  }
  const int spans = n - 3;
  for (int i = 0; i < 4; ++i) w.knots().push_back(t0_s);
  for (int i = 1; i < spans; ++i) w.knots().push_back(t0_s + duration_s * i / spans);
  for (int i = 0; i < 4; ++i) w.knots().push_back(t0_s + duration_s);
  return w;
}

swarm_idl::VehicleState state(std::uint32_t id, const swarm_idl::Point& p, std::uint8_t phase) {
  swarm_idl::VehicleState s;
  s.vehicle_id(id);
  s.format_version(kFormat);
  s.sent_wall_s(wallSeconds());
  s.position_m(p);
  s.velocity_mps(point(0, 0, 0));
  s.phase(phase);
  return s;
}

/// Parses "x,y,z".
swarm_idl::Point parsePoint(const std::string& text) {
  double x = 0, y = 0, z = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',') {
    throw std::invalid_argument("not a point x,y,z: '" + text + "'");
  }
  return point(x, y, z);
}

/// The participant and its two writers; deletes them on destruction.
class Hostile {
 public:
  explicit Hostile(const swarm::dds::DdsOptions& options) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain_id),
                                               swarm::dds::participantQosFor(options));
    if (participant_ == nullptr) throw std::runtime_error("the participant was refused");
    fdds::TypeSupport trajectory_type(new swarm_idl::TrajectoryPubSubType());
    fdds::TypeSupport state_type(new swarm_idl::VehicleStatePubSubType());
    if (trajectory_type.register_type(participant_) != ReturnCode::RETCODE_OK ||
        state_type.register_type(participant_) != ReturnCode::RETCODE_OK) {
      throw std::runtime_error("registering the types failed");
    }
    fdds::Topic* tt = participant_->create_topic(
        swarm::dds::kTrajectoryTopic, trajectory_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Topic* st = participant_->create_topic(
        swarm::dds::kStateTopic, state_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Publisher* pub = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (tt == nullptr || st == nullptr || pub == nullptr) {
      throw std::runtime_error("creating a topic or the publisher failed");
    }
    fdds::DataWriterQos tq = pub->get_default_datawriter_qos();
    swarm::dds::applyTrajectoryWriterQos(options, tq);
    fdds::DataWriterQos sq = pub->get_default_datawriter_qos();
    swarm::dds::applyStateWriterQos(options, sq);
    trajectories_ = pub->create_datawriter(tt, tq, nullptr);
    states_ = pub->create_datawriter(st, sq, nullptr);
    if (trajectories_ == nullptr || states_ == nullptr) {
      throw std::runtime_error("creating a writer failed");
    }
  }
  ~Hostile() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Hostile(const Hostile&) = delete;
  Hostile& operator=(const Hostile&) = delete;

  void write(swarm_idl::Trajectory w, const std::string& what) {
    count(trajectories_->write(&w, fdds::HANDLE_NIL), what);
  }
  void write(swarm_idl::VehicleState s, const std::string& what) {
    count(states_->write(&s, fdds::HANDLE_NIL), what);
  }
  const std::map<std::string, int>& written() const { return written_; }

 private:
  void count(const ReturnCode& rc, const std::string& what) {
    if (rc == ReturnCode::RETCODE_OK) ++written_[what];
  }

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::DataWriter* trajectories_ = nullptr;
  fdds::DataWriter* states_ = nullptr;
  std::map<std::string, int> written_;
};

/// Every malformed case of the table, one of each.
void writeMalformed(Hostile& h, double now) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto good = [&] {
    return line(kMalformedId, point(1, 1, 1), point(2, 2, 2), 6, 0.0, 10.0, now);
  };
  swarm_idl::Trajectory w = good();
  w.knots()[5] = nan;
  h.write(w, "nan_knot");
  w = good();
  w.control_points()[2].y(inf);
  h.write(w, "inf_control_point");
  w = good();
  w.knots()[5] = 1.0;
  w.knots()[6] = 0.5;
  h.write(w, "decreasing_knots");
  w = good();
  w.knots().pop_back();
  h.write(w, "wrong_knot_count");
  w = good();
  w.degree(0);
  h.write(w, "degree_0");
  w = good();
  w.degree(200);
  h.write(w, "degree_200");
  w = good();
  w.format_version(0);
  h.write(w, "trajectory_format_version_0");
  w = good();
  w.status(7);
  h.write(w, "status_7");
  h.write(state(kMalformedId, point(1, 1, 1), 9), "phase_9");
  h.write(state(kMalformedId, point(nan, 1, 1), 2), "nan_position");
  swarm_idl::VehicleState s = state(kMalformedId, point(1, 1, 1), 2);
  s.heard_vehicles({5, 2, 3});
  h.write(s, "unsorted_heard");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarm_hostile: a non-member publisher sending malformed, flooding, unknown-id "
      "and spoofed samples (the hostile-peer test)"};
  swarm::dds::DdsOptions options;
  options.participant_name = "hostile";
  double duration_s = 20.0;
  double rate_hz = 20.0;
  double flood_hz = 100.0;
  int flood_points = 4096;
  std::uint32_t spoof = 3;
  std::string park = "29,14,3", stray = "28,2,3", spoof_at = "10,8,5.5";
  app.add_option("--domain", options.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--duration-s", duration_s, "seconds to keep publishing")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--rate-hz", rate_hz, "ticks per second")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--flood-hz", flood_hz, "flood trajectories per second (0: none)")
      ->check(CLI::Range(0.0, 5000.0));
  app.add_option("--flood-points", flood_points, "control points per flood trajectory")
      ->check(CLI::Range(4, 4096));
  app.add_option("--spoof-vehicle", spoof, "the vehicle id the spoof claims");
  app.add_option("--park", park, "x,y,z where vehicle 99 parks");
  app.add_option("--stray", stray, "x,y,z where ids 0 and 109 stand");
  app.add_option("--spoof-at", spoof_at, "x,y,z the spoof's states report");
  CLI11_PARSE(app, argc, argv);
  try {
    options.validate();
    const swarm_idl::Point park_at = parsePoint(park);
    const swarm_idl::Point stray_at = parsePoint(stray);
    const swarm_idl::Point spoof_pos = parsePoint(spoof_at);
    std::signal(SIGTERM, onStopSignal);
    std::signal(SIGINT, onStopSignal);
    Hostile h(options);
    std::cout << nlohmann::json{{"event", "started"}}.dump() << std::endl;
    const double t0 = wallSeconds();
    // 99 comes out of the tunnel's exit and parks: 4 m in 10 simulated s (2 wall s at scale 5).
    const swarm_idl::Point exit_at = point(park_at.x() - 3.0, park_at.y() - 2.0, park_at.z());
    swarm_idl::Trajectory stranger = line(kStrangerId, exit_at, park_at, 6, 0.0, 10.0, t0);
    const auto start = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    double flood_due = 0.0;
    for (std::uint32_t tick = 0;; ++tick) {
      const auto tick_at =
          start + tick * std::chrono::duration_cast<std::chrono::nanoseconds>(period);
      std::this_thread::sleep_until(tick_at);
      const double elapsed = std::chrono::duration<double>(tick_at - start).count();
      if (elapsed > duration_s || g_stop) break;
      const double now = wallSeconds();
      writeMalformed(h, now);
      stranger.revision(tick + 1);
      h.write(stranger, "stranger_99_trajectory");
      const double f = std::min(1.0, (now - t0) * 5.0 / 10.0);
      h.write(state(kStrangerId,
                    point(exit_at.x() + f * (park_at.x() - exit_at.x()),
                          exit_at.y() + f * (park_at.y() - exit_at.y()), park_at.z()),
                    2),
              "stranger_99_state");
      for (std::uint32_t id : {0u, 109u}) {
        swarm_idl::Trajectory w = line(id, stray_at, stray_at, 4, 0.0, 5.0, now);
        w.format_version(999);
        w.revision(tick + 1);
        const std::string name = "id_" + std::to_string(id);
        h.write(w, name + "_trajectory");
        swarm_idl::VehicleState s = state(id, stray_at, 1);
        s.format_version(999);
        h.write(s, name + "_state");
      }
      swarm_idl::Trajectory forged =
          line(spoof, point(2, 8, 3), point(33, 8, 3), 8, kSpoofKnotStart, 40.0, now + 1.0);
      forged.revision(kSpoofRevisionBase + tick);
      forged.status(0);
      h.write(forged, "spoof_trajectory");
      swarm_idl::VehicleState spoofed = state(spoof, spoof_pos, 2);
      spoofed.revision(static_cast<std::uint32_t>(kSpoofRevisionBase + tick));
      h.write(spoofed, "spoof_state");
      for (flood_due += flood_hz / rate_hz; flood_due >= 1.0; flood_due -= 1.0) {
        swarm_idl::Trajectory w =
            line(kFloodId, point(1, 1, 1), point(35, 15, 5), flood_points, 0.0, 60.0, now);
        w.revision(tick);
        h.write(w, "flood");
      }
    }
    nlohmann::json done{{"event", "done"}};
    for (const auto& [what, n] : h.written()) done[what] = n;
    std::cout << done.dump() << std::endl;
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "swarm_hostile: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "swarm_hostile: " << e.what() << std::endl;
    return 3;
  }
}
