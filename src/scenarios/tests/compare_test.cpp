// hevsim compare: the JSON shape and the table, on the two conventional cars (fast).
#include <gtest/gtest.h>

#include "io/data_paths.h"
#include "scenarios/compare.h"

namespace {

using namespace hevsim;

vehicle::VehicleSpec spec_of(const std::string& name) {
  return vehicle::load_vehicle(std::filesystem::path(HEVSIM_TEST_DATA_DIR) / "vehicles" / name / "vehicle.toml");
}

TEST(Compare, ConventionalCarsGiveEveryFigureAndTheBiggerEngineIsQuicker) {
  scenarios::CompareSettings s;
  s.cycles = {"us-city", "us-highway", "us-combined"};
  const std::vector<scenarios::VehicleComparison> v{scenarios::compare_vehicle(spec_of("conventional-120kw"), s),
                                                    scenarios::compare_vehicle(spec_of("conventional-96kw"), s)};
  const auto j = scenarios::comparison_json(v);
  ASSERT_EQ(j.size(), 2u);
  for (const auto& car : j) {
    for (const char* c : {"us-city", "us-highway", "us-combined"}) {
      ASSERT_TRUE(car["cycles"].contains(c)) << c;
      EXPECT_GT(car["cycles"][c]["fuel_l_per_100km"].get<double>(), 3.0);
      EXPECT_FALSE(car["cycles"][c].contains("corrected_l_per_100km"));  // no battery to correct
    }
    for (const char* k : {"accel_0_100_s", "accel_80_120_s", "top_speed_kmh", "grade_at_90_percent", "takeoff_grade_percent"})
      EXPECT_TRUE(car["performance"][k].is_number()) << k;
  }
  const auto& a = j[0]["performance"];
  const auto& b = j[1]["performance"];
  EXPECT_LT(a["accel_0_100_s"].get<double>(), b["accel_0_100_s"].get<double>());
  EXPECT_GT(a["grade_at_90_percent"].get<double>(), b["grade_at_90_percent"].get<double>());
  EXPECT_GT(a["accel_0_100_s"].get<double>(), 7.0);
  EXPECT_LT(a["accel_0_100_s"].get<double>(), 13.0);
  EXPECT_GT(a["top_speed_kmh"].get<double>(), 180.0);
  // The combination is the 55/45 weighting of its parts.
  const auto& c = j[0]["cycles"];
  EXPECT_NEAR(c["us-combined"]["fuel_l_per_100km"].get<double>(),
              0.55 * c["us-city"]["fuel_l_per_100km"].get<double>() + 0.45 * c["us-highway"]["fuel_l_per_100km"].get<double>(),
              1e-12);
  const auto table = scenarios::format_comparison(v);
  EXPECT_NE(table.find("conventional-96kw vs 1st"), std::string::npos);
  EXPECT_NE(table.find("%"), std::string::npos);
}

TEST(Compare, UnknownCycleIsAnError) {
  scenarios::CompareSettings s;
  s.cycles = {"no-such-cycle"};
  try {
    scenarios::compare_vehicle(spec_of("conventional-96kw"), s);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-cycle"), std::string::npos);
  }
}

}  // namespace
