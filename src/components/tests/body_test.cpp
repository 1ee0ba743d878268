#include <gtest/gtest.h>

#include <cmath>

#include "components/body.h"
#include "components/load.h"
#include "io/toml_reader.h"
#include "testing/test_files.h"

using namespace hevsim;
namespace ht = hevsim::testing;
using ht::error_of;

namespace {
const char* body_text =
    "[body]\ntest_mass_kg = 1700.0\ngross_vehicle_mass_kg = 2000.0\ndrag_coefficient = 0.29\nfrontal_area_m2 = 2.2\n"
    "rolling_resistance_coefficient = 0.0095\nwheel_radius_m = 0.316\nwheel_inertia_kg_m2 = 3.6\nair_density_kg_m3 = 1.2\n"
    "gravity_m_s2 = 9.81\nauxiliary_load_w = 300.0\nfriction_brake_max_torque_nm = 6000.0\n";

components::BodyParams body_from(const std::string& text) {
  auto r = io::TomlReader::parse(text, "vehicle.toml");
  auto t = r.table("body");
  return components::load_body(t);
}
}  // namespace

TEST(Body, RoadLoadByHand) {
  const auto b = body_from(body_text);
  const double roll = 0.0095 * 1700 * 9.81;  // 158.43 N
  const double k = 0.5 * 1.2 * 0.29 * 2.2;   // 0.3828 N/(m/s)^2
  struct Case { double kmh, force_n; };
  for (const Case c : {Case{50, 232.27}, Case{90, 397.68}, Case{120, 583.76}}) {
    const double v = c.kmh / 3.6;
    EXPECT_NEAR(components::aerodynamic_force_n(b, v), k * v * v, 1e-9);
    EXPECT_NEAR(components::rolling_force_n(b, v, 0.0, 1700), roll, 1e-9);
    EXPECT_NEAR(components::road_load_force_n(b, v, 0.0, 1700), c.force_n, 0.01) << c.kmh;
    EXPECT_NEAR(components::road_load_power_w(b, v, 0.0, 1700), c.force_n * v, 0.01 * v);
  }
}

TEST(Body, GradeUsesTheAngleAndRollingActsOnlyWhenMoving) {
  const auto b = body_from(body_text);
  const double angle = std::atan(0.05);
  EXPECT_NEAR(components::grade_force_n(b, 0.05, 1700), 1700 * 9.81 * std::sin(angle), 1e-9);  // 832.8 N
  EXPECT_NEAR(components::rolling_force_n(b, 10, 0.05, 1700), 0.0095 * 1700 * 9.81 * std::cos(angle), 1e-9);
  EXPECT_EQ(components::rolling_force_n(b, 0.0, 0.05, 1700), 0.0);
  EXPECT_NEAR(components::road_load_force_n(b, 0.0, 0.05, 1700), 1700 * 9.81 * std::sin(angle), 1e-9);
  // Rolling backwards: drag and rolling resistance oppose the motion.
  EXPECT_LT(components::road_load_force_n(b, -2.0, 0.0, 1700), 0.0);
  EXPECT_NEAR(components::grade_force_n(b, -0.05, 2000), -2000 * 9.81 * std::sin(angle), 1e-9);
}

TEST(BodyLoad, BadValuesAreErrors) {
  std::string neg = body_text;
  neg.replace(neg.find("test_mass_kg = 1700.0"), 21, "test_mass_kg = -1700.0");
  EXPECT_EQ(error_of([&] { body_from(neg); }), "vehicle.toml:2: body.test_mass_kg: expected a number in [100, 100000], found the number -1700");
  EXPECT_EQ(error_of([&] { body_from(std::string(body_text) + "cd_a = 0.6\n"); }),
            "vehicle.toml:13: body.cd_a: unknown key (not part of this file's format; check its spelling)");
  std::string gvw = body_text;
  gvw.replace(gvw.find("gross_vehicle_mass_kg = 2000.0"), 30, "gross_vehicle_mass_kg = 1500.0");
  EXPECT_EQ(error_of([&] { body_from(gvw); }),
            "vehicle.toml:3: body.gross_vehicle_mass_kg: expected a number in [1700, 100000], found the number 1500");
}
