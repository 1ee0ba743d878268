#include <gtest/gtest.h>

#include <cmath>

#include "components/engine.h"
#include "components/load.h"
#include "io/csv.h"
#include "numerics/units.h"
#include "shipped.h"

using namespace hevsim;
namespace ht = hevsim::testing;
using components::Engine;
using ht::edited_component;
using ht::error_of;

namespace {
Engine reference_engine() { return Engine(components::load_engine(ht::data_path("vehicles/reference-hev/engine.toml"))); }
constexpr double rpm = units::rpm_to_rad_s;
}  // namespace

TEST(Engine, HotFuelAtAMapNodeEqualsTheTable) {
  Engine e = reference_engine();
  components::EngineState s = e.initial_state(e.params().thermal.ambient_temp_c);
  s.coolant_temp_c = 95.0;  // at the thermostat: factor 1
  // FC_CI92_emis_fuel_gps.csv row 1999.62 rpm, column 100 Nm: 1.342 g/s.
  const auto out = e.evaluate(s, 1999.62 * rpm, 100.0, true);
  EXPECT_DOUBLE_EQ(out.cold_factor, 1.0);
  EXPECT_NEAR(out.fuel_rate_g_s, 1.342, 1e-12);
  EXPECT_NEAR(out.fuel_power_w, 1.342 * 42900.0, 1e-8);
  EXPECT_DOUBLE_EQ(out.torque_nm, 100.0);
  EXPECT_FALSE(out.fuel_cut);
  EXPECT_FALSE(out.torque_limited);
}

TEST(Engine, ColdFactorFollowsAdvisorsEquation) {
  Engine e = reference_engine();
  components::EngineState s = e.initial_state(e.params().thermal.ambient_temp_c);
  s.coolant_temp_c = 20.0;
  EXPECT_NEAR(e.cold_factor(s.coolant_temp_c, 2000 * rpm, 100), 1.10, 1e-12);
  s.coolant_temp_c = 57.5;  // lambda = (95 - 57.5) / 75 = 0.5
  EXPECT_NEAR(e.cold_factor(s.coolant_temp_c, 2000 * rpm, 100), 1.0 + 0.10 * std::pow(0.5, 0.65), 1e-12);
  s.coolant_temp_c = -10.0;  // lambda clipped to 1
  EXPECT_NEAR(e.cold_factor(s.coolant_temp_c, 2000 * rpm, 100), 1.10, 1e-12);
  s.coolant_temp_c = 20.0;
  const auto out = e.evaluate(s, 1999.62 * rpm, 100.0, true);
  EXPECT_NEAR(out.fuel_rate_g_s, 1.342 * 1.10, 1e-12);
}

TEST(Engine, ColdFactorInMapModeReadsTheMeasuredRatio) {
  auto p = components::load_engine(ht::data_path("vehicles/reference-hev/engine.toml"));
  p.cold_start.model = components::ColdStartModel::map;
  Engine e(p);
  components::EngineState s = e.initial_state(e.params().thermal.ambient_temp_c);
  s.coolant_temp_c = 21.1;  // the measured map's temperature: full ratio
  // FC_CI67_emis_fuel_cold_to_hot_ratio.csv row 900 rpm, column 47.4513 Nm (VW): 0.977273.
  EXPECT_NEAR(e.cold_factor(s.coolant_temp_c, 900 * rpm, 47.4513 / 0.705), 0.977273, 1e-9);
  s.coolant_temp_c = 58.05;  // halfway between 21.1 C and 95 C: half the deviation
  EXPECT_NEAR(e.cold_factor(s.coolant_temp_c, 800 * rpm, 0.0), 1.0 + 0.5 * (1.26667 - 1.0), 1e-9);
}

TEST(Engine, TorqueIsClippedToTheFullLoadCurve) {
  Engine e = reference_engine();
  components::EngineState s = e.initial_state(e.params().thermal.ambient_temp_c);
  const auto out = e.evaluate(s, 1999.62 * rpm, 400.0, true);
  EXPECT_NEAR(out.torque_nm, 307.875, 1e-9);
  EXPECT_TRUE(out.torque_limited);
  // Between the map's last column (300 Nm) and the full-load peak (307.875 Nm): the line
  // through the last two columns (3.623 g/s at 290 Nm, 3.765 g/s at 300 Nm), not the edge value.
  s.coolant_temp_c = 95.0;
  EXPECT_NEAR(e.evaluate(s, 1999.62 * rpm, 400.0, true).fuel_rate_g_s, 3.765 + (3.765 - 3.623) * 7.875 / 10.0, 1e-12);
  // A torque above full load is clipped before the map is read.
  EXPECT_NEAR(e.fuel_rate_hot_g_s(1250 * rpm, 300.0), e.fuel_rate_hot_g_s(1250 * rpm, e.max_torque_nm(1250 * rpm)), 1e-12);
}

TEST(Engine, FuelIsCutWhenDraggedOrOff) {
  Engine e = reference_engine();
  components::EngineState s = e.initial_state(e.params().thermal.ambient_temp_c);
  const double w = 2500.01 * rpm;
  for (const auto& out : {e.evaluate(s, w, -100.0, true), e.evaluate(s, w, -86.0535, true), e.evaluate(s, w, 50.0, false),
                          e.evaluate(s, 400 * rpm, 50.0, true)}) {
    EXPECT_TRUE(out.fuel_cut);
    EXPECT_EQ(out.fuel_rate_g_s, 0.0);
    EXPECT_EQ(out.fuel_power_w, 0.0);
  }
  EXPECT_NEAR(e.evaluate(s, w, -100.0, true).torque_nm, -86.0535, 1e-9);  // _limits.csv closed throttle
  EXPECT_FALSE(e.evaluate(s, w, -80.0, true).fuel_cut);                  // above the drag: fuelled
}

TEST(Engine, MapsAreExtendedToIdleAndMaxSpeedByTheDocumentedRules) {
  Engine e = reference_engine();
  // Full load: the 1500.19-1750.39 rpm segment extended to idle; governor to 0 at 4500 rpm.
  const double slope = (280.578 - 238.831) / (1750.39 - 1500.19);
  EXPECT_NEAR(e.max_torque_nm(800 * rpm), 238.831 + slope * (800 - 1500.19), 1e-9);
  EXPECT_NEAR(e.max_torque_nm(1250 * rpm), 238.831 + slope * (1250 - 1500.19), 1e-9);
  EXPECT_NEAR(e.max_torque_nm(4500 * rpm), 0.0, 1e-9);
  EXPECT_NEAR(e.max_torque_nm(4375.195 * rpm), 215.5 / 2, 1e-9);
  // Fuel below 1250 rpm: constant fuel per revolution at the same torque.
  EXPECT_NEAR(e.fuel_rate_hot_g_s(800 * rpm, 50.0), 0.5468 * 800 / 1250, 1e-12);
  EXPECT_NEAR(e.fuel_rate_hot_g_s(1025 * rpm, 50.0), 0.5468 * 1025 / 1250, 1e-12);
  // Above 4250.39 rpm: constant fuel per revolution, one row at max speed (4500 rpm); read
  // midway, where the governor still allows 107.75 Nm.
  EXPECT_NEAR(e.fuel_rate_hot_g_s(4375.195 * rpm, 100.0), 0.5 * (3.74 + 3.74 * 4500 / 4250.39), 1e-12);
  // Motoring: from the table, proportional to speed below 1250 rpm.
  EXPECT_NEAR(e.motoring_torque_nm(1250 * rpm), -37.1241, 1e-9);
  EXPECT_NEAR(e.motoring_torque_nm(625 * rpm), -37.1241 / 2, 1e-9);
  EXPECT_EQ(e.motoring_torque_nm(0.0), 0.0);
}

// Below idle (a run-up after firing, an engine pulled below idle) the engine burns idle's fuel
// per revolution at the torque it gives, down to its firing speed (500 rpm), not idle's fuel per
// second; below the firing speed it is not fuelled at all.
TEST(Engine, BelowIdleTheFuelPerRevolutionIsIdlesDownToTheFiringSpeed) {
  Engine e = reference_engine();
  components::EngineState s = e.initial_state(95.0);  // warm: factor 1
  const double idle = 800 * rpm;
  for (double speed_rpm : {500.0, 560.0, 650.0, 799.0}) {
    const double w = speed_rpm * rpm;
    for (double torque : {0.0, 5.0, 50.0, 100.0, 122.0}) {
      SCOPED_TRACE(std::to_string(speed_rpm) + " rpm, " + std::to_string(torque) + " N m");
      EXPECT_NEAR(e.fuel_rate_hot_g_s(w, torque), e.fuel_rate_hot_g_s(idle, torque) * w / idle, 1e-12);
      const auto out = e.evaluate(s, w, torque, true);
      EXPECT_FALSE(out.fuel_cut);
      EXPECT_NEAR(out.fuel_rate_g_s, e.fuel_rate_hot_g_s(idle, torque) * w / idle, 1e-12);
    }
  }
  // At 50 N m and 650 rpm: 0.5468 g/s at 1250 rpm (the map's first row) times 650/1250.
  EXPECT_NEAR(e.fuel_rate_hot_g_s(650 * rpm, 50.0), 0.5468 * 650 / 1250, 1e-12);
  // Just below the firing speed: no fuel, the closed-throttle drag.
  const auto cranked = e.evaluate(s, 499 * rpm, 50.0, true);
  EXPECT_TRUE(cranked.fuel_cut);
  EXPECT_EQ(cranked.fuel_rate_g_s, 0.0);
  EXPECT_NEAR(cranked.torque_nm, e.motoring_torque_nm(499 * rpm), 1e-12);
}

// Below the map's first column (10 Nm) the fuel rate follows the Willans line of each speed:
// the least-squares line through the lowest fuel_map_willans_rows (6) columns, computed here
// from the CSV. Its value at 0 N m is what the engine burns with no brake torque.
TEST(Engine, FuelBelowTheFirstTorqueRowFollowsTheWillansLine) {
  Engine e = reference_engine();
  components::EngineState s = e.initial_state(e.params().thermal.ambient_temp_c);
  const auto grid = hevsim::io::read_grid_csv(hevsim::testing::data_path("components/FC_CI92_emis_fuel_gps.csv"));
  const std::size_t nc = grid.column_axis.size();
  auto line = [&](std::size_t row) {  // intercept and slope, least squares over the first 6 columns
    double st = 0, sf = 0, stt = 0, stf = 0;
    for (std::size_t j = 0; j < 6; ++j) {
      const double t = grid.column_axis[j], f = grid.values[row * nc + j];
      st += t, sf += f, stt += t * t, stf += t * f;
    }
    const double slope = (6 * stf - st * sf) / (6 * stt - st * st);
    return std::pair{(sf - slope * st) / 6, slope};
  };
  for (std::size_t row : {0u, 3u, 7u, 12u}) {
    const double w = grid.row_axis[row] * rpm;
    const auto [at_zero, slope] = line(row);
    SCOPED_TRACE(grid.row_axis[row]);
    EXPECT_GT(slope, 0.0);
    EXPECT_NEAR(e.fuel_rate_hot_g_s(w, 0.0), at_zero, 1e-12);
    // Not a clamp: below the first column the rate runs to the line's value at 0 N m.
    EXPECT_GT(std::abs(e.fuel_rate_hot_g_s(w, 0.0) - grid.values[row * nc]), 0.005);
    EXPECT_NEAR(e.fuel_rate_hot_g_s(w, 5.0), 0.5 * (at_zero + grid.values[row * nc]), 1e-12);
  }
  // At idle (800 rpm): the 1250 rpm line at constant fuel per revolution.
  EXPECT_NEAR(e.fuel_rate_hot_g_s(800 * rpm, 0.0), line(0).first * 800 / 1250, 1e-12);
  EXPECT_NEAR(e.evaluate(s, 800 * rpm, 0.001, true).fuel_rate_g_s,
              e.cold_factor(s.coolant_temp_c, 800 * rpm, 0.001) * e.fuel_rate_hot_g_s(800 * rpm, 0.001), 1e-15);
}

TEST(Engine, AWillansLineBelowZeroFuelIsRefused) {
  // Through the 10 and 20 Nm columns alone the 1750.39 rpm line reaches 0 g/s above 0 N m.
  const auto f = edited_component("engine.toml", {{"fuel_map_willans_rows = 6", "fuel_map_willans_rows = 2"}});
  const auto msg = hevsim::testing::error_of([&] { hevsim::components::load_engine(f); });
  EXPECT_NE(msg.find("fuel_map_willans_rows"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1750.39"), std::string::npos) << msg;
  EXPECT_NE(msg.find(":" + std::to_string(hevsim::testing::line_of(f, "fuel_map_willans_rows"))), std::string::npos) << msg;
  const auto f1 = edited_component("engine.toml", {{"fuel_map_willans_rows = 6", "fuel_map_willans_rows = 1"}});
  EXPECT_NE(hevsim::testing::error_of([&] { hevsim::components::load_engine(f1); }).find("fuel_map_willans_rows"),
            std::string::npos);
}

TEST(Engine, DerivedFiguresComeFromTheFullLoadCurve) {
  const Engine e = reference_engine();
  const auto& p = e.params();
  EXPECT_NEAR(p.max_power_w, 215.5 * 4250.39 * rpm, 1e-6);  // 95.92 kW
  EXPECT_NEAR(p.max_power_speed_rad_s, 4250.39 * rpm, 1e-9);
  EXPECT_NEAR(p.peak_torque_nm, 307.875, 1e-9);
  EXPECT_NEAR(p.peak_torque_speed_rad_s, 1999.62 * rpm, 1e-9);
  EXPECT_NEAR(p.idle_speed_rad_s, 800 * rpm, 1e-12);
  EXPECT_DOUBLE_EQ(p.fuel_density_g_per_l, 835.0);
}

TEST(Engine, WarmsUpInTenToFifteenMinutesThenHoldsTheThermostat) {
  Engine e = reference_engine();
  components::EngineState s = e.initial_state(e.params().thermal.ambient_temp_c);
  s.coolant_temp_c = 20.0;
  // A hybrid's engine on the NEDC: mean fuel power 15 kW, brake power 4.5 kW.
  const double w = 2000 * rpm;
  components::EngineOutput out;
  out.fuel_power_w = 15000.0;
  out.torque_nm = 4500.0 / w;
  double t = 0;
  while (s.coolant_temp_c < 95.0 && t < 3600) {
    e.advance(s, 1.0, out, w);
    t += 1.0;
  }
  EXPECT_GT(t, 600.0);
  EXPECT_LT(t, 900.0);
  // Hand check of the first step: (0.45 * 10.5 kW - 0) / 40 kJ/K.
  Engine first = reference_engine();
  components::EngineState first_state = first.initial_state(first.params().thermal.ambient_temp_c);
  first_state.coolant_temp_c = 20.0;
  first.advance(first_state, 1.0, out, w);
  EXPECT_NEAR(first_state.coolant_temp_c, 20.0 + 0.45 * 10500.0 / 40000.0, 1e-12);
  for (int k = 0; k < 600; ++k) e.advance(s, 1.0, out, w);
  EXPECT_DOUBLE_EQ(s.coolant_temp_c, 95.0);
  // Stopped: cools towards ambient, by G (T - T_amb) / C per second.
  e.advance(s, 1.0, components::EngineOutput{}, 0.0);
  EXPECT_NEAR(s.coolant_temp_c, 95.0 - 15.0 * 75.0 / 40000.0, 1e-12);
}

TEST(EngineLoad, UnknownKeyIsAnError) {
  const auto f = edited_component("engine.toml", {{"idle_speed_rpm =", "idle_sped_rpm = 800.0\nidle_speed_rpm ="}});
  EXPECT_EQ(error_of([&] { components::load_engine(f); }),
            f.string() + ":" + std::to_string(ht::line_of(f, "idle_sped_rpm")) +
                ": idle_sped_rpm: unknown key (not part of this file's format; check its spelling)");
}

TEST(EngineLoad, NegativeInertiaIsAnError) {
  const auto f = edited_component("engine.toml", {{"inertia_kg_m2 = 0.20", "inertia_kg_m2 = -0.2"}});
  EXPECT_EQ(error_of([&] { components::load_engine(f); }),
            f.string() + ":" + std::to_string(ht::line_of(f, "inertia_kg_m2")) +
                ": inertia_kg_m2: expected a number in (0, 20], found the number -0.2");
}

TEST(EngineLoad, MissingMapFileIsAnError) {
  const auto f = edited_component("engine.toml", {{"FC_CI92_emis_fuel_gps.csv", "FC_CI92_nofile.csv"}});
  const auto msg = error_of([&] { components::load_engine(f); });
  EXPECT_EQ(msg.rfind(f.string() + ":" + std::to_string(ht::line_of(f, "fuel_rate_map")) +
                          ": fuel_rate_map: expected the name of an existing file (relative to this file's folder), found \"",
                      0),
            0u)
      << msg;
}

TEST(EngineLoad, BadTablesAreReportedWithFileAndLine) {
  // An engine file naming copies of the shipped tables; each case then spoils one copy.
  const auto shipped_limits = ht::data_path("components/FC_CI92_emis_limits.csv");
  const auto shipped_fuel = ht::data_path("components/FC_CI92_emis_fuel_gps.csv");
  const auto limits = ht::write("limits.csv", ht::read_text(shipped_limits));
  const auto fuel = ht::write("fuel.csv", ht::read_text(shipped_fuel));
  const auto f = edited_component("engine.toml", {{"\"" + shipped_limits.string() + "\"", "\"" + limits.string() + "\""},
                                                  {"\"" + shipped_fuel.string() + "\"", "\"" + fuel.string() + "\""}});
  EXPECT_EQ(error_of([&] { components::load_engine(f); }), "");  // the copies are good

  ht::write("limits.csv", "speed_rpm,max_torque_Nm,closed_throttle_torque_Nm\n1500,200,-40\n1400,250,-50\n2000,300,-60\n");
  EXPECT_EQ(error_of([&] { components::load_engine(f); }),
            limits.string() + ":3: speed_rpm: expected strictly increasing values, found 1400.000000 after 1500.000000");
  ht::write("limits.csv", "speed_rpm,max_torque_Nm\n1500,200\n2000,300\n");
  EXPECT_EQ(error_of([&] { components::load_engine(f); }),
            limits.string() +
                ":1: closed_throttle_torque_Nm: missing column (expected a column named \"closed_throttle_torque_Nm\", found "
                "speed_rpm, max_torque_Nm)");
  ht::write("limits.csv", ht::read_text(shipped_limits));

  ht::write("fuel.csv", "speed_rpm/torque_Nm,10,20\n1000,0.1,nan\n2000,0.2,0.3\n");
  EXPECT_EQ(error_of([&] { components::load_engine(f); }), fuel.string() + ":2: column 3: expected a finite number written as a plain decimal (like 12.5, -3 or 1.2e-3), found \"nan\"");
  ht::write("fuel.csv", "speed_rpm/torque_Nm,10,20\n1000,0.1,\n2000,0.2,0.3\n");
  EXPECT_EQ(error_of([&] { components::load_engine(f); }), fuel.string() + ":2: column 3: expected a number, found an empty cell");
  ht::write("fuel.csv", "speed_rpm/torque_Nm,10,20\n2000,0.1,0.2\n1000,0.2,0.3\n");
  EXPECT_EQ(error_of([&] { components::load_engine(f); }),
            fuel.string() + ":3: column 1: expected the row axis (speed_rpm) strictly increasing, found 1000 after 2000.000000");
  ht::write("fuel.csv", "rpm/Nm,10,20\n1000,0.1,0.2\n2000,0.2,0.3\n");
  EXPECT_EQ(error_of([&] { components::load_engine(f); }),
            fuel.string() + ":1: column 1: expected axes \"speed_rpm/torque_Nm\", found \"rpm/Nm\"");
}
