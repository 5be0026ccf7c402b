#pragma once
/// What every executable shares: the log facade, the wall clock, exit codes, common flags.

#include <functional>
#include <string>

namespace CLI {
class App;
class Validator;
}  // namespace CLI

namespace swarm::cli {

/// Documented exit codes of every tool.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,     ///< the job ran and failed (vehicle failed, collision, timeout)
  kExitPlanFailed = 2,  ///< no plan for the vehicle (status in the output)
  kExitBadInput = 3,    ///< bad command line, scenario file or options
  kExitInternal = 4,    ///< unexpected error (middleware refused, I/O)
};

/// Initialises the one logging facade (spdlog, to stderr) with a process name and a level
/// among trace, debug, info, warn, error, off. Throws std::invalid_argument for other levels.
void initLogging(const std::string& process_name, const std::string& level);

/// Logs one line at a level given by name (as the vehicle logic's LogFn does).
void logLine(const std::string& level, const std::string& line);

/// Wall clock, UNIX seconds. Only executables read it; algorithms are handed the time.
double wallClockNow();

/// Adds --version and --log-level (default info) to an app; returns the level variable's slot.
void addCommonFlags(CLI::App& app, std::string& log_level);

/// Installs SIGINT/SIGTERM handlers that set a flag instead of killing the process.
void installStopHandlers();
/// True after SIGINT or SIGTERM.
bool stopRequested();

/// Runs a tool's body and maps what escapes it to the documented exit codes, so every main()
/// reports errors the same way: config::ScenarioError and std::invalid_argument (bad scenario,
/// options or flags) print "<tool>: <what>" and return kExitBadInput; any other std::exception
/// prints "<tool>: internal error: <what>" and returns kExitInternal. Messages go to stderr
/// directly (the log facade may be what failed). Otherwise returns what body returns.
int runGuarded(const std::string& tool, const std::function<int()>& body);

/// A flag check that accepts exactly the scenario file's names of E (config::parse<E>), so a
/// flag takes the words of the field it overrides. Defined for config::DiscoveryMode and
/// config::TransportKind.
template <typename E>
CLI::Validator namesOf();

/// How long leaveWithin waits for a tool to leave the DDS domain.
inline constexpr double kLeaveLimitS = 10.0;

/// Runs `leave` (deleting the tool's DDS entities) and returns `exit_code`, or, when `leave`
/// has not returned after limit_s, logs that and ends the process with `exit_code` at once.
/// Fast DDS 2.9 can deadlock while it deletes a participant (a timer's removal waits for the
/// event thread, whose callback waits for a mutex the removing thread holds:
/// eProsima/Fast-DDS#6502, seen in a 64-participant run); the tool's work is done and
/// reported by then, so a hung library must not keep its process alive. An exception from
/// `leave` propagates.
int leaveWithin(const std::string& tool, double limit_s, int exit_code,
                const std::function<void()>& leave);

}  // namespace swarm::cli
