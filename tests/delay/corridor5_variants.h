#pragma once
/// Randomized variants of configs/scenarios/corridor5.yaml for the delay tests (issue 6,
/// "Delay"): each has its own roadmap seed and every start and goal jittered. The same on every
/// run and every standard library. Used by the real-process sweep (test_delay_sweep.cpp) and
/// the in-process one (tests/agent/test_swarm_simulation.cpp), so both fly the same variants.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <random>
#include <string>

namespace swarm::testing {

/// Fixed master seed: the variants, and so the whole sweep, are the same on every run.
constexpr std::uint64_t kCorridorVariantSeed = 0x5eed'de1a'2024'0006ULL;
/// Start and goal jitter, metres, per horizontal axis (vertical: half of it). The starts are
/// 1.5 m apart and the separation is 1.0 m, so the jittered starts stay apart.
constexpr double kCorridorJitterM = 0.25;

/// Uniform in [-1, 1) from the raw generator output, the same on every standard library.
inline double symmetricUnit(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-52 - 1.0;
}

/// Variant `index` of the corridor5 scenario `base`.
inline YAML::Node corridorVariant(const YAML::Node& base, int index) {
  std::mt19937_64 g(kCorridorVariantSeed + static_cast<std::uint64_t>(index));
  YAML::Node v = YAML::Clone(base);
  v["name"] = "corridor5_v" + std::to_string(index);
  v["roadmap"]["seed"] = static_cast<std::uint32_t>(g() % 1'000'000);
  for (YAML::Node vehicle : v["vehicles"]) {
    for (const char* end : {"start", "goal"}) {
      YAML::Node p = vehicle[end];
      p[0] = p[0].as<double>() + kCorridorJitterM * symmetricUnit(g);
      p[1] = p[1].as<double>() + kCorridorJitterM * symmetricUnit(g);
      p[2] = p[2].as<double>() + 0.5 * kCorridorJitterM * symmetricUnit(g);
    }
  }
  return v;
}

}  // namespace swarm::testing
