#pragma once
/// Fixed mathematical constants shared by the algorithm core (tunables live in options structs).

namespace swarm {

/// π to double precision; M_PI is not standard C++17 and std::numbers::pi needs C++20.
constexpr double kPi = 3.14159265358979323846;

}  // namespace swarm
