#pragma once
/// Numbers in log lines and messages, written one way everywhere.

#include <sstream>
#include <string>

namespace swarm::core {

/// v with 6 significant digits (what a log line needs; reports carry full precision in JSON).
inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace swarm::core
