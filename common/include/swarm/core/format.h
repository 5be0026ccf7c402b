#pragma once
/// Numbers in log lines and notes, formatted one way everywhere.

#include <sstream>
#include <string>

namespace swarm::core {

/// `v` with 6 significant digits (std::ostream's default precision, written out so every log
/// line and replan note reads the same).
inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace swarm::core
