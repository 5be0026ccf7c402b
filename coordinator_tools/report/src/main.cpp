/// swarm_report: renders the HTML report of a recording (--out DIR) and/or exports it as
/// MCAP for Foxglove (--mcap FILE).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "swarm/cli/runtime.h"
#include "swarm/report/foxglove_export.h"
#include "swarm/report/html_page.h"
#include "swarm/report/recording.h"
#include "swarm/report/report_data.h"

namespace {

using swarm::cli::ExitCode;

int run(const std::string& recording_path, const std::string& out_dir, const std::string& mcap) {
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
    html << swarm::report::renderHtml(swarm::report::buildReportData(loaded.recording, options));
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
    const auto counts = swarm::report::writeFoxgloveMcap(loaded.recording, file);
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
  std::string log_level = "info";
  app.add_option("recording", recording_path, "recording.jsonl written by swarm_monitor")
      ->required();
  app.add_option("--out", out_dir, "directory for report.html");
  app.add_option("--mcap", mcap, "write an MCAP file (Foxglove) here");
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
    return run(recording_path, out_dir, mcap);
  });
}
