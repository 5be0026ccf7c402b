/// dds_probe: a minimal DDS participant for the adapter's multi-process tests.
/// It publishes synthetic trajectories (tests/dds/support/synthetic.h), prints every reception
/// as one JSON object per line on stdout, and exits when its exit condition is met or its
/// timeout expires. Exit codes: 0 done, 2 bad arguments or setup failure, 3 timed out waiting.

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "support/synthetic.h"
#include "swarm/cli/runtime.h"
#include "swarm/dds/fast_dds_transport.h"
#include "swarm/dds/wire_size.h"

namespace {

using swarm::dds::testing::sameTrajectory;
using swarm::dds::testing::syntheticTrajectory;

double wallSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void emit(const nlohmann::json& j) { std::cout << j.dump() << std::endl; }

/// Parses "ID:REV" into its two numbers; throws std::invalid_argument otherwise.
std::pair<std::uint32_t, std::uint32_t> parsePair(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument("expected ID:N, got '" + text + "'");
  }
  return {static_cast<std::uint32_t>(std::stoul(text.substr(0, colon))),
          static_cast<std::uint32_t>(std::stoul(text.substr(colon + 1)))};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS probe for the swarm adapter tests"};
  swarm::dds::DdsOptions options;
  std::vector<std::string> publish;
  std::string series;
  int series_interval_ms = 50;
  double series_start_s = 0.0;
  int points = 12;
  int exit_after_trajectories = 0;
  int exit_after_lost = 0;
  double timeout_s = 20.0;
  double linger_s = 0.0;
  int poll_ms = 1;
  app.add_option("--domain", options.domain_id, "DDS domain id");
  app.add_option("--name", options.participant_name, "participant name");
  app.add_option("--transport", options.transport, "udp | builtin");
  app.add_option("--discovery", options.discovery, "multicast | initial_peers | discovery_server");
  app.add_option("--peer", options.initial_peers, "initial peer ip or ip:port (repeatable)");
  app.add_option("--server", options.discovery_server, "discovery server ip:port");
  app.add_option("--profiles", options.profiles_file, "Fast DDS XML profiles file");
  app.add_option("--liveliness-lease", options.liveliness_lease_s, "writer liveliness lease, s");
  app.add_option("--participant-lease", options.participant_lease_s, "participant lease, s");
  app.add_option("--participant-announcement", options.participant_announcement_s,
                 "participant announcement period, s");
  app.add_option("--poll-ms", poll_ms, "pause between polls of the transport, ms")
      ->check(CLI::Range(1, 1000));
  app.add_option("--publish", publish,
                 "publish synthetic trajectory ID:REV, in order (repeatable)");
  app.add_option("--series", series, "after --publish, publish ID:COUNT revisions 1..COUNT");
  app.add_option("--series-interval-ms", series_interval_ms, "pause between series revisions");
  app.add_option("--series-start-s", series_start_s, "delay before the series starts");
  app.add_option("--points", points, "control points per synthetic trajectory");
  app.add_option("--exit-after-trajectories", exit_after_trajectories,
                 "exit 0 after receiving this many trajectories");
  app.add_option("--exit-after-lost", exit_after_lost, "exit 0 after this many lost vehicles");
  app.add_option("--linger", linger_s, "seconds to keep running after the exit condition");
  app.add_option("--timeout", timeout_s, "seconds before giving up (exit 3 if waiting)");
  CLI11_PARSE(app, argc, argv);

  try {
    auto transport = swarm::dds::makeFastDdsTransport(options);
    for (const auto& p : publish) {
      const auto [id, rev] = parsePair(p);
      const auto t = syntheticTrajectory(id, rev, points);
      transport->publishTrajectory(t);
      emit({{"event", "published"},
            {"vehicle", id},
            {"revision", rev},
            {"bytes", swarm::dds::serializedSize(t)},
            {"wall_s", wallSeconds()}});
    }
    emit({{"event", "ready"}, {"pid", getpid()}});

    std::uint32_t series_id = 0;
    std::uint32_t series_count = 0;
    std::uint32_t series_next = 1;
    if (!series.empty()) {
      std::tie(series_id, series_count) = parsePair(series);
    }
    auto next_series_time = std::chrono::steady_clock::now() +
                            std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(series_start_s));

    const auto start = std::chrono::steady_clock::now();
    const auto deadline = start + std::chrono::duration<double>(timeout_s);
    int trajectories = 0;
    int lost = 0;
    std::uint64_t undecodable = 0;
    bool waiting = exit_after_trajectories > 0 || exit_after_lost > 0;
    std::optional<std::chrono::steady_clock::time_point> linger_until;
    while (std::chrono::steady_clock::now() < deadline) {
      if (series_next <= series_count && std::chrono::steady_clock::now() >= next_series_time) {
        const auto t = syntheticTrajectory(series_id, series_next, points);
        const double wall = wallSeconds();
        transport->publishTrajectory(t);
        emit({{"event", "published"},
              {"vehicle", series_id},
              {"revision", series_next},
              {"wall_s", wall}});
        ++series_next;
        next_series_time += std::chrono::milliseconds(series_interval_ms);
      }
      swarm::agent::Inbox inbox = transport->poll();
      const double now = wallSeconds();
      for (const auto& t : inbox.trajectories) {
        ++trajectories;
        const auto expected = syntheticTrajectory(t.vehicle.value(), t.revision,
                                                  static_cast<int>(t.control_points.size()));
        emit({{"event", "trajectory"},
              {"vehicle", t.vehicle.value()},
              {"revision", t.revision},
              {"points", t.control_points.size()},
              {"matches", sameTrajectory(t, expected)},
              {"wall_s", now}});
      }
      for (const auto& s : inbox.states) {
        emit({{"event", "state"}, {"vehicle", s.vehicle.value()}});
      }
      for (const auto& v : inbox.lost_vehicles) {
        ++lost;
        emit({{"event", "lost"}, {"vehicle", v.value()}, {"wall_s", now}});
      }
      if (inbox.undecodable > 0) {
        undecodable += inbox.undecodable;
        emit({{"event", "undecodable"}, {"count", undecodable}});
      }
      const bool met = (exit_after_trajectories > 0 && trajectories >= exit_after_trajectories) ||
                       (exit_after_lost > 0 && lost >= exit_after_lost);
      if (waiting && met) {
        waiting = false;
        linger_until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(linger_s));
      }
      if (linger_until && std::chrono::steady_clock::now() >= *linger_until) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
    }
    emit({{"event", "done"}, {"trajectories", trajectories}, {"lost", lost}});
    return swarm::cli::leaveWithin("dds_probe", swarm::cli::kLeaveLimitS, waiting ? 3 : 0,
                                   [&] { transport.reset(); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_probe: %s\n", e.what());
    return 2;
  }
}
