/// Smoke test of swarm_bench_splines: runs it on two small scenarios and checks the JSON holds
/// both constructions with sane figures.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace {

/// The bench's stdout (JSON) for the given scenarios; stderr discarded.
nlohmann::json runBench(const std::string& scenarios) {
  const std::string cmd = std::string(SWARM_BIN_DIR) + "/swarm_bench_splines --scenario-dir " +
                          SWARM_SOURCE_DIR + "/configs/scenarios --scenarios " + scenarios +
                          " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return nullptr;
  std::string out;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0;)
    out.append(buf.data(), n);
  return nlohmann::json::parse(out, nullptr, false);
}

TEST(SplinesBench, BothConstructionsWithSaneFigures) {
  const nlohmann::json j = runBench("headon2 thesis_table41");
  ASSERT_FALSE(j.is_discarded());
  ASSERT_EQ(j["scenarios"].size(), 2u);
  for (const auto& sc : j["scenarios"]) {
    SCOPED_TRACE(sc["scenario"].get<std::string>());
    const double d_safe = sc["safety_distance_m"].get<double>();
    for (const char* key : {"interpolation", "thesis"}) {
      SCOPED_TRACE(key);
      const auto& c = sc[key];
      ASSERT_TRUE(c.is_object());
      EXPECT_EQ(c["planned"].get<int>(), sc["vehicles"].get<int>());
      EXPECT_TRUE(c["failed"].empty());
      ASSERT_EQ(c["per_vehicle"].size(), sc["vehicles"].get<std::size_t>());
      for (const auto& v : c["per_vehicle"]) {
        const auto cps = v["control_points"].get<std::size_t>();
        const auto n = v["waypoints"].get<std::size_t>();
        if (key == std::string("thesis")) {
          EXPECT_EQ(cps, 3 * n - 2);
        } else {  // waypoints t_0..t_m give m + 5 points (trajectory_fit.h)
          EXPECT_EQ(cps, n + 4);
        }
        EXPECT_EQ(v["knots"].get<std::size_t>(), cps + 4);
        // 24 B per control point and 8 B per knot at least, plus a header.
        EXPECT_GT(v["message_bytes"].get<std::size_t>(), 24 * cps + 8 * (cps + 4));
        EXPECT_GE(v["max_deviation_m"].get<double>(), 0.0);
        EXPECT_LT(v["max_deviation_m"].get<double>(), 5.0);
        if (!v["min_clearance_m"].is_null()) {
          EXPECT_GE(v["min_clearance_m"].get<double>(), d_safe - 1e-3);
        }
        EXPECT_GT(v["duration_over_t_star"].get<double>(), 0.5);
        EXPECT_LT(v["duration_over_t_star"].get<double>(), 20.0);
        EXPECT_GE(v["start_speed_mps"].get<double>(), 0.0);
      }
    }
    EXPECT_TRUE(sc["thesis_over_interpolation"]["duration_over_t_star_mean"].is_number());
  }
  // thesis_table41 keeps its [0, 10] knots in the thesis column: Table 4-1's 16 points, 20 knots.
  const auto& table41 = j["scenarios"][1];
  ASSERT_EQ(table41["scenario"], "thesis_table41");
  for (const auto& v : table41["thesis"]["per_vehicle"]) {
    EXPECT_EQ(v["control_points"].get<int>(), 16);
    EXPECT_DOUBLE_EQ(v["duration_s"].get<double>(), 10.0);
  }
  // The interpolation starts at rest, the thesis curve moving.
  for (const auto& v : table41["interpolation"]["per_vehicle"])
    EXPECT_NEAR(v["start_speed_mps"].get<double>(), 0.0, 1e-9);
  for (const auto& v : table41["thesis"]["per_vehicle"])
    EXPECT_GT(v["start_speed_mps"].get<double>(), 0.1);
}

}  // namespace
