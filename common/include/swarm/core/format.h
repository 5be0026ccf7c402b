#pragma once
/// Numbers in log lines and notes, formatted one way everywhere.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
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

/// A wall-clock time (UNIX seconds) as the local time of day the log lines carry, "15:48:13.601":
/// a launch time printed as a number of seconds since 1970 reads "1.79813e+09".
inline std::string fmtWallClock(double unix_s) {
  if (!std::isfinite(unix_s)) return fmt(unix_s);
  const double whole = std::floor(unix_s);
  const std::time_t t = static_cast<std::time_t>(whole);
  std::tm local{};
  localtime_r(&t, &local);
  const int ms = std::min(static_cast<int>(std::lround((unix_s - whole) * 1000.0)), 999);
  char out[48];
  std::snprintf(out, sizeof out, "%02d:%02d:%02d.%03d", local.tm_hour, local.tm_min, local.tm_sec,
                ms);
  return out;
}

}  // namespace swarm::core
