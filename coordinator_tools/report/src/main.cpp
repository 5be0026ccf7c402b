/// swarm_report: renders the HTML report of a recording (--out DIR) and/or exports it as
/// MCAP for Foxglove (--mcap FILE).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "git_version.h"
#include "swarm/cli/runtime.h"
#include "swarm/report/foxglove_export.h"
#include "swarm/report/html_page.h"
#include "swarm/report/recording.h"
#include "swarm/report/report_data.h"

namespace {

using swarm::cli::ExitCode;

/// The reference knots the page shows beside the run's: those of --scenario when given (a bad
/// file throws config::ScenarioError: exit 3), else of the recording header's scenario_file when
/// that file loads (otherwise a warning: the recording is reportable without it).
std::optional<swarm::config::ReferenceKnots> referenceKnots(const swarm::report::Recording& rec,
                                                            const std::string& scenario) {
  if (!scenario.empty()) return swarm::config::loadScenario(scenario).reference;
  const std::string recorded = rec.header.value("scenario_file", "");
  if (recorded.empty()) return std::nullopt;
  try {
    return swarm::config::loadScenario(recorded).reference;
  } catch (const std::exception& e) {  // missing, changed or unreadable since the run
    swarm::cli::logLine("warn", std::string("no reference knots from the recorded scenario (give "
                                            "--scenario FILE): ") +
                                    e.what());
    return std::nullopt;
  }
}

int run(const std::string& recording_path, const std::string& out_dir, const std::string& mcap,
        const std::string& scenario) {
  const auto loaded = swarm::report::loadRecording(recording_path);
  if (!loaded.ok) {
    swarm::cli::logLine("error", loaded.error);
    return ExitCode::kExitBadInput;
  }
  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    const std::string path = (std::filesystem::path(out_dir) / "report.html").string();
    std::ofstream html(path, std::ios::binary);
    if (ec || !html) {
      swarm::cli::logLine("error", path + ": cannot write");
      return ExitCode::kExitInternal;
    }
    const swarm::report::ReportOptions options;
    const auto reference = referenceKnots(loaded.recording, scenario);
    html << swarm::report::renderHtml(swarm::report::buildReportData(
        loaded.recording, options, reference ? &*reference : nullptr));
    if (!html.flush()) {
      swarm::cli::logLine("error", path + ": write failed");
      return ExitCode::kExitInternal;
    }
    std::cout << "report: " << std::filesystem::absolute(path).string() << "\n";
  }
  if (!mcap.empty()) {
    std::ofstream file(mcap, std::ios::binary);
    if (!file) {
      swarm::cli::logLine("error", mcap + ": cannot write");
      return ExitCode::kExitInternal;
    }
    swarm::report::FoxgloveExportOptions options;
    options.git_version = swarm::report::kGitVersion;
    const auto counts = swarm::report::writeFoxgloveMcap(loaded.recording, file, options);
    if (!file) {
      swarm::cli::logLine("error", mcap + ": write failed");
      return ExitCode::kExitInternal;
    }
    std::cout << "mcap: " << std::filesystem::absolute(mcap).string() << " (";
    bool first = true;
    for (const auto& [topic, n] : counts.per_topic) {
      std::cout << (first ? "" : ", ") << topic << " " << n;
      first = false;
    }
    std::cout << ")\n";
  }
  return ExitCode::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Renders a swarm recording as a self-contained HTML report and/or an MCAP file."};
  std::string recording_path;
  std::string out_dir;
  std::string mcap;
  std::string scenario;
  std::string log_level = "info";
  app.add_option("recording", recording_path, "recording.jsonl written by swarm_monitor")
      ->required();
  app.add_option("--out", out_dir, "directory for report.html");
  app.add_option("--mcap", mcap, "write an MCAP file (Foxglove) here");
  app.add_option("--scenario", scenario,
                 "scenario file whose reference_knots the page compares with (default: the "
                 "recording's scenario_file)");
  swarm::cli::addCommonFlags(app, log_level);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? ExitCode::kExitOk : ExitCode::kExitBadInput;
  }
  return swarm::cli::runGuarded("swarm_report", [&]() -> int {
    swarm::cli::initLogging("swarm_report", log_level);
    if (out_dir.empty() && mcap.empty()) {
      swarm::cli::logLine("error", "nothing to do: give --out DIR and/or --mcap FILE");
      return ExitCode::kExitBadInput;
    }
    return run(recording_path, out_dir, mcap, scenario);
  });
}
