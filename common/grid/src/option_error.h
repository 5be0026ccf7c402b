#pragma once
/// The one way a grid planner's options reject a bad value (misuse, so an exception).

#include <stdexcept>
#include <string>

namespace swarm::grid::detail {

/// Throws std::invalid_argument "<options>: <field> must be <rule> (<value>)".
[[noreturn]] inline void badOption(const std::string& options, const std::string& field,
                                   double value, const std::string& rule) {
  throw std::invalid_argument(options + ": " + field + " must be " + rule + " (" +
                              std::to_string(value) + ")");
}

}  // namespace swarm::grid::detail
