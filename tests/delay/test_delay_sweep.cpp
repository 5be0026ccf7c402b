/// Issue 6, "Delay": randomized variants of corridor5 flown by real processes through
/// `swarm_launch --inject-delay-ms D`, scored like the robust-MADER paper: a run is collision-free
/// when the monitor saw no collision and no separation violation. `Sample` (default suite) flies
/// two variants at 300 ms; `Full` (label `long`) flies 20 variants at each of 50, 100, 200 and
/// 300 ms and prints the table of docs/reliability.md. Both require every run collision-free and
/// every vehicle of every run arrived: a swarm that stays safe by never launching has failed
/// (the fifth sweep: pairs relaunched for ever at 200 and 300 ms, collision-free).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "corridor5_variants.h"
#include "swarm/monitor/run_report.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::process::ChildProcess;
using Clock = std::chrono::steady_clock;

const std::string kBin = SWARM_BIN_DIR;
const std::string kBaseScenario =
    std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/corridor5.yaml";

/// Launches flying at once: each is 5 vehicles and a monitor, and the machine has 2 cores.
constexpr int kConcurrentLaunches = 2;
/// Wall-clock bound on one launch (corridor5 at time_scale 5 flies ~20 s; planning and the
/// delayed negotiation add to it); swarm_launch's own timeout is the scenario's + 30 s.
constexpr double kLaunchTimeoutS = 300.0;

using swarm::testing::corridorVariant;

/// One launch of the sweep and, once it ended, what its report says.
struct SweepRun {
  int variant = 0;
  double delay_ms = 0.0;
  int domain = 0;
  std::string dir;
  int exit_status = -1;
  bool has_report = false;
  int collisions = -1;
  int violations = -1;
  int arrived = 0;
  int vehicles = 0;
  /// Negative when the report has none.
  double agreement_s = -1.0;
  double min_separation_m = 0.0;
  std::string closest;

  bool collisionFree() const { return has_report && collisions == 0 && violations == 0; }
  bool arrivedInFull() const { return has_report && vehicles > 0 && arrived == vehicles; }
};

/// Reads the run's report.json into r; a launch that ended before the monitor wrote one leaves
/// has_report false, a report that does not read is a test failure.
void readReport(SweepRun& r) {
  const std::string path = r.dir + "/report.json";
  if (!std::filesystem::exists(path)) return;
  swarm::monitor::RunReport j;
  try {
    j = swarm::monitor::loadRunReport(path);
  } catch (const swarm::monitor::RunReportError& e) {
    ADD_FAILURE() << e.what();
    return;
  }
  r.has_report = true;
  r.collisions = j.collisions;
  r.violations = j.separation_violations;
  r.arrived = j.arrived;
  r.vehicles = static_cast<int>(j.vehicles);
  r.agreement_s = j.agreement_time_s.value_or(-1.0);
  // No pair of tracks gives no minimum: counted as the worst (0) in the table.
  r.min_separation_m = j.min_separation_m.value_or(0.0);
  if (j.min_separation_at) {
    r.closest = "vehicles " + std::to_string(j.min_separation_at->vehicles[0].value()) + " and " +
                std::to_string(j.min_separation_at->vehicles[1].value()) + " at " +
                std::to_string(j.min_separation_at->time_s) + " s";
  }
}

/// Flies every run, at most kConcurrentLaunches at a time; slot s uses domains from
/// `first_domain + s * domains_per_slot`, in turn, so concurrent launches never share one.
void flyAll(std::vector<SweepRun>& runs, const std::string& root, int first_domain,
            int domains_per_slot) {
  const YAML::Node base = YAML::LoadFile(kBaseScenario);
  struct Slot {
    std::unique_ptr<ChildProcess> process;
    SweepRun* run = nullptr;
    Clock::time_point started;
    int launches = 0;
  };
  std::vector<Slot> slots(kConcurrentLaunches);
  std::size_t next = 0;
  std::size_t done = 0;
  while (done < runs.size()) {
    for (std::size_t s = 0; s < slots.size(); ++s) {
      Slot& slot = slots[s];
      if (slot.run != nullptr) {
        std::optional<int> status = slot.process->poll();
        const double elapsed = std::chrono::duration<double>(Clock::now() - slot.started).count();
        if (!status && elapsed > kLaunchTimeoutS) {
          ADD_FAILURE() << "swarm_launch in " << slot.run->dir << " ran over " << kLaunchTimeoutS
                        << " s";
          status = slot.process->terminate(5.0);
        }
        if (!status) continue;
        slot.run->exit_status = *status;
        readReport(*slot.run);
        const SweepRun& r = *slot.run;
        std::cout << "variant " << r.variant << " delay " << r.delay_ms << " ms: exit "
                  << r.exit_status << ", collisions " << r.collisions << ", violations "
                  << r.violations << ", arrived " << r.arrived << "/" << r.vehicles
                  << ", agreement " << r.agreement_s << " s, min sep " << r.min_separation_m
                  << " m (" << elapsed << " s wall)" << std::endl;
        slot.process.reset();
        slot.run = nullptr;
        ++done;
      }
      if (slot.run == nullptr && next < runs.size()) {
        SweepRun& r = runs[next++];
        r.domain = first_domain + static_cast<int>(s) * domains_per_slot +
                   slot.launches++ % domains_per_slot;
        std::ostringstream name;
        name << "d" << r.delay_ms << "_v" << std::setw(2) << std::setfill('0') << r.variant;
        r.dir = root + "/" + name.str();
        r.vehicles = static_cast<int>(base["vehicles"].size());
        std::filesystem::create_directories(r.dir);
        const std::string scenario = r.dir + "/scenario.yaml";
        {
          std::ofstream out(scenario);
          out << YAML::Dump(corridorVariant(base, r.variant)) << "\n";
        }
        slot.process = std::make_unique<ChildProcess>(
            std::vector<std::string>{kBin + "/swarm_launch", scenario, "--out", r.dir, "--domain",
                                     std::to_string(r.domain), "--inject-delay-ms",
                                     std::to_string(r.delay_ms), "--plain"},
            swarm::process::ChildOptions{r.dir + "/launch.out", r.dir + "/launch.err"});
        slot.run = &r;
        slot.started = Clock::now();
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ChildProcess clean(
      {"/usr/bin/fastdds", "shm", "clean"},
      swarm::process::ChildOptions{root + "/shm_clean.out", root + "/shm_clean.err"});
  while (!clean.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

std::string freshRoot(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/swarm_delay_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<SweepRun> plan(const std::vector<double>& delays_ms, int variants) {
  std::vector<SweepRun> runs;
  for (double d : delays_ms) {
    for (int v = 0; v < variants; ++v) {
      SweepRun r;
      r.variant = v;
      r.delay_ms = d;
      runs.push_back(r);
    }
  }
  return runs;
}

/// Prints one table row per delay and fails for every run that was not collision-free or did not
/// arrive in full.
void summarise(const std::vector<SweepRun>& runs, const std::vector<double>& delays_ms,
               const std::string& root) {
  std::ostringstream table;
  table
      << "| delay | runs | collision-free | arrived in full | vehicles arrived | agreement mean | "
         "agreement max | min sep |\n"
      << "|---|---|---|---|---|---|---|---|\n";
  for (double d : delays_ms) {
    int n = 0, free = 0, full = 0, arrived = 0, vehicles = 0, agreed = 0;
    double agree_sum = 0.0, agree_max = 0.0, min_sep = 1e9;
    for (const SweepRun& r : runs) {
      if (r.delay_ms != d) continue;
      ++n;
      free += r.collisionFree();
      full += r.arrivedInFull();
      arrived += r.arrived;
      vehicles += r.vehicles;
      if (r.agreement_s >= 0.0) {
        ++agreed;
        agree_sum += r.agreement_s;
        agree_max = std::max(agree_max, r.agreement_s);
      }
      if (r.has_report) min_sep = std::min(min_sep, r.min_separation_m);
    }
    table << std::fixed << std::setprecision(1) << "| " << d << " ms | " << n << " | " << free
          << "/" << n << " (" << 100.0 * free / n << " %) | " << full << "/" << n << " | "
          << arrived << "/" << vehicles << " (" << 100.0 * arrived / vehicles << " %) | "
          << std::setprecision(2) << (agreed > 0 ? agree_sum / agreed : 0.0) << " s | " << agree_max
          << " s | " << std::setprecision(3) << min_sep << " m |\n";
  }
  std::cout << "\n" << table.str() << std::endl;
  std::ofstream(root + "/sweep.md") << table.str();
  for (const SweepRun& r : runs) {
    EXPECT_TRUE(r.collisionFree())
        << "not collision-free: " << r.dir << " (exit " << r.exit_status << ", collisions "
        << r.collisions << ", violations " << r.violations << ", closest " << r.closest << ")";
    EXPECT_TRUE(r.arrivedInFull()) << "not arrived in full: " << r.dir << " (exit " << r.exit_status
                                   << ", arrived " << r.arrived << "/" << r.vehicles << ")";
  }
}

TEST(DelaySweep, VariantsAreReproducibleAndDistinct) {
  const YAML::Node base = YAML::LoadFile(kBaseScenario);
  EXPECT_EQ(YAML::Dump(corridorVariant(base, 3)), YAML::Dump(corridorVariant(base, 3)));
  EXPECT_NE(YAML::Dump(corridorVariant(base, 3)), YAML::Dump(corridorVariant(base, 4)));
  const YAML::Node v = corridorVariant(base, 0);
  for (std::size_t i = 0; i < v["vehicles"].size(); ++i) {
    for (const char* end : {"start", "goal"}) {
      for (int axis = 0; axis < 3; ++axis) {
        const double moved =
            v["vehicles"][i][end][axis].as<double>() - base["vehicles"][i][end][axis].as<double>();
        EXPECT_LE(std::abs(moved), swarm::testing::kCorridorJitterM)
            << "vehicle " << i << " " << end << " axis " << axis;
      }
    }
  }
}

TEST(DelaySweep, Sample) {
  const std::vector<double> delays = {300.0};
  std::vector<SweepRun> runs = plan(delays, 2);
  const std::string root = freshRoot("sample");
  flyAll(runs, root, 82, 1);
  summarise(runs, delays, root);
}

TEST(DelaySweep, Full) {
  const std::vector<double> delays = {50.0, 100.0, 200.0, 300.0};
  std::vector<SweepRun> runs = plan(delays, 20);
  const std::string root = freshRoot("full");
  flyAll(runs, root, 84, 8);
  summarise(runs, delays, root);
}

}  // namespace
