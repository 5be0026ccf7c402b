#include "swarm/cli/runtime.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <future>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "swarm/config/kinds.h"
#include "swarm/config/scenario.h"

namespace swarm::cli {
namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop.store(true); }

}  // namespace

void initLogging(const std::string& process_name, const std::string& level) {
  const spdlog::level::level_enum l = spdlog::level::from_str(level);
  if (l == spdlog::level::off && level != "off") {
    throw std::invalid_argument("--log-level: unknown level (" + level +
                                "); use trace, debug, info, warn, error or off");
  }
  auto logger = spdlog::stderr_color_mt(process_name);
  logger->set_pattern("%H:%M:%S.%e %n %^%l%$ %v");
  logger->set_level(l);
  spdlog::set_default_logger(logger);
}

void logLine(const std::string& level, const std::string& line) {
  spdlog::log(spdlog::level::from_str(level), "{}", line);
}

double wallClockNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void addCommonFlags(CLI::App& app, std::string& log_level) {
  app.set_version_flag("--version", std::string(SWARM_VERSION));
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->default_val("info");
}

void installStopHandlers() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

bool stopRequested() { return g_stop.load(); }

int runGuarded(const std::string& tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::ScenarioError& e) {
    std::cerr << tool << ": " << e.what() << std::endl;
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << tool << ": " << e.what() << std::endl;
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << tool << ": internal error: " << e.what() << std::endl;
    return kExitInternal;
  }
}

template <typename E>
CLI::Validator namesOf() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        if (config::parse<E>(text)) return "";
        return text + " is not " + config::choices<E>();
      },
      config::choices<E>());
}
template CLI::Validator namesOf<config::DiscoveryMode>();
template CLI::Validator namesOf<config::TransportKind>();

int leaveWithin(const std::string& tool, double limit_s, int exit_code,
                const std::function<void()>& leave) {
  std::packaged_task<void()> task(leave);
  std::future<void> left = task.get_future();
  std::thread worker(std::move(task));
  if (left.wait_for(std::chrono::duration<double>(limit_s)) == std::future_status::ready) {
    worker.join();
    left.get();
    return exit_code;
  }
  std::cerr << tool << ": leaving the DDS domain did not finish within " << limit_s
            << " s (a Fast DDS deadlock, eProsima/Fast-DDS#6502): exiting without it" << std::endl;
  std::fflush(nullptr);
  std::_Exit(exit_code);
}

}  // namespace swarm::cli
