#pragma once
/// The log sink the vehicle's parts write to: the runtime passes spdlog, tests collect lines.

#include <functional>
#include <string>

namespace swarm::agent {

/// level: "debug", "info", "warn" or "error".
using LogFn = std::function<void(const std::string& level, const std::string& line)>;

}  // namespace swarm::agent
