// Fuel consumption corrected to zero battery balance: the arithmetic on known numbers,
// the test matrix file, the cycle loader's refusals, and a few runs of the reference hybrid.
#include "scenarios/fuel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cycle/drive_cycle.h"
#include "io/data_paths.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace sc = hevsim::scenarios;
using hevsim::testing::error_of;

namespace {

sc::FuelPoint pt(double soc_start, double delta_soc, double l_per_100km, double battery_kj = 0, double fuel_kj = 1e4) {
  sc::FuelPoint p;
  p.soc_start = soc_start;
  p.delta_soc = delta_soc;
  p.soc_end = soc_start + delta_soc;
  p.fuel_l_per_100km = l_per_100km;
  p.battery_energy_change_kj = battery_kj;
  p.fuel_energy_kj = fuel_kj;
  return p;
}

}  // namespace

// ---------------------------------------------------------------- line fit

TEST(FitLine, HandComputedSlopeInterceptR2) {
  // x mean 1.5, y mean 4; Sxx = 5, Sxy = 11 -> slope 2.2, intercept 0.7;
  // residuals 0.3, 0.1, -1.1, 0.7 -> SSres 1.8, SStot 26 -> R^2 = 1 - 1.8/26.
  const std::vector<double> x{0, 1, 2, 3}, y{1, 3, 4, 8};
  const auto f = sc::fit_line(x, y);
  EXPECT_NEAR(f.slope, 2.2, 1e-12);
  EXPECT_NEAR(f.intercept, 0.7, 1e-12);
  EXPECT_NEAR(f.r2, 1.0 - 1.8 / 26.0, 1e-12);
  EXPECT_EQ(f.n, 4u);
  EXPECT_NEAR(f.at(10.0), 22.7, 1e-12);
}

TEST(FitLine, ExactLineAndNegativeSlope) {
  const std::vector<double> x{-0.1, 0.0, 0.05, 0.2}, y{7.0, 5.0, 4.0, 1.0};  // y = 5 - 20 x
  const auto f = sc::fit_line(x, y);
  EXPECT_NEAR(f.slope, -20.0, 1e-10);
  EXPECT_NEAR(f.intercept, 5.0, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
}

TEST(FitLine, RefusesWhatCannotBeFitted) {
  const std::vector<double> one{1.0}, two{1.0, 1.0}, y2{2.0, 3.0}, nan2{0.0, std::nan("")};
  EXPECT_THROW(sc::fit_line(one, one), std::invalid_argument);
  EXPECT_THROW(sc::fit_line(two, y2), std::invalid_argument);   // all x equal
  EXPECT_THROW(sc::fit_line(nan2, y2), std::invalid_argument);
  EXPECT_THROW(sc::fit_line(y2, one), std::invalid_argument);   // lengths differ
}

TEST(Fuel, Co2FromLitresAndTheFuelsFactor) {
  EXPECT_NEAR(sc::co2_g_per_km(5.0, 2.64), 132.0, 1e-12);  // 5 l x 2.64 kg/l per 100 km
}

// ---------------------------------------------------------------- R101 criterion

TEST(R101, ValidWhenChargingAndDischargingRunsBracketZero) {
  const std::vector<sc::FuelPoint> p{pt(0.5, 0.03, 6, 400), pt(0.7, -0.02, 4, -270)};
  const auto c = sc::r101_check(p);
  EXPECT_TRUE(c.brackets_zero);
  EXPECT_TRUE(c.valid);
  EXPECT_EQ(c.balanced_run, -1);  // neither within 1 % of 10 MJ
  EXPECT_NEAR(c.best_energy_ratio, 0.027, 1e-12);
}

TEST(R101, InvalidWhenAllRunsChargeAndNoneIsWithinOnePercent) {
  const std::vector<sc::FuelPoint> p{pt(0.5, 0.03, 6, 400), pt(0.6, 0.02, 5.5, 270), pt(0.7, 0.011, 5.1, 150)};
  const auto c = sc::r101_check(p);
  EXPECT_FALSE(c.brackets_zero);
  EXPECT_FALSE(c.valid);
  EXPECT_NEAR(c.best_energy_ratio, 0.015, 1e-12);
}

TEST(R101, ValidThroughOneRunWithinOnePercentOfFuelEnergy) {
  const std::vector<sc::FuelPoint> p{pt(0.5, 0.03, 6, 400), pt(0.7, 0.006, 5.1, 80), pt(0.75, 0.007, 5.2, 100)};
  const auto c = sc::r101_check(p);
  EXPECT_FALSE(c.brackets_zero);
  EXPECT_TRUE(c.valid);
  EXPECT_EQ(c.balanced_run, 1);
  // Exactly at the tolerance counts (<=); a tighter tolerance makes the same runs invalid.
  EXPECT_TRUE(sc::r101_check(std::vector<sc::FuelPoint>{pt(0.7, 0.007, 5.2, 100)}).valid);
  EXPECT_FALSE(sc::r101_check(p, 0.005).valid);
}

TEST(R101, AllDischargingIsInvalid) {
  const std::vector<sc::FuelPoint> p{pt(0.6, -0.05, 3, -700), pt(0.8, -0.1, 2, -1400)};
  EXPECT_FALSE(sc::r101_check(p).valid);
}

// ---------------------------------------------------------------- regression

TEST(Regression, ReadsTheLineAtZeroAndFlagsExtrapolation) {
  // 5 + 20 dSOC and, in energy, 5 + 0.0015 dE: corrected 5 l/100 km both ways.
  std::vector<sc::FuelPoint> p{pt(0.7, -0.02, 4.6, -0.02 / 0.0015 * 0.02 * 1000), pt(0.5, 0.04, 5.8, 0.04 / 0.0015 * 0.02 * 1000),
                               pt(0.6, 0.01, 5.2, 0.01 / 0.0015 * 0.02 * 1000)};
  const auto r = sc::regress(p, 2.64);
  EXPECT_NEAR(r.corrected_l_per_100km, 5.0, 1e-12);
  EXPECT_NEAR(r.vs_delta_soc.slope, 20.0, 1e-10);
  EXPECT_NEAR(r.vs_delta_soc.r2, 1.0, 1e-12);
  EXPECT_NEAR(r.corrected_by_energy_l_per_100km, 5.0, 1e-10);
  EXPECT_NEAR(r.corrected_co2_g_per_km, 132.0, 1e-9);
  EXPECT_FALSE(r.extrapolated);
  EXPECT_TRUE(r.r101.valid);
  EXPECT_DOUBLE_EQ(r.points.front().soc_start, 0.5);  // sorted by start SOC

  const auto only_charging = sc::regress({pt(0.5, 0.04, 5.8, 533), pt(0.6, 0.01, 5.2, 133)}, 2.64);
  EXPECT_TRUE(only_charging.extrapolated);
  EXPECT_FALSE(only_charging.r101.valid);
  EXPECT_NEAR(only_charging.corrected_l_per_100km, 5.0, 1e-12);
  const auto j = only_charging.to_json();
  for (const char* k : {"corrected_l_per_100km", "slope", "intercept", "r2", "points", "r101_valid"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["points"][0].contains("delta_soc"));
  EXPECT_THROW(sc::regress({pt(0.5, 0.01, 5), pt(0.6, 0.01, 6)}, 2.64), std::invalid_argument);
}

// ---------------------------------------------------------------- multicycle

TEST(Multicycle, SettlesWhenTheEndSocRepeats) {
  using R = hevsim::sim::RepetitionSummary;
  //            fuel_g distance_m soc_start soc_end
  std::vector<R> reps{{100, 4000, 0.60, 0.55, 0, 0},
                      {150, 4000, 0.55, 0.52, 0, 0},
                      {200, 4000, 0.52, 0.519, 0, 0},  // |0.519 - 0.52| < 0.002: settled from here
                      {210, 4000, 0.519, 0.5185, 0, 0}};
  const auto m = sc::analyse_multicycle(reps, 0.002, 800.0, 2.64);
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.settled_from, 2);
  // (200 + 210) g / 800 g/l over 8 km.
  EXPECT_NEAR(m.settled_l_per_100km, 410.0 / 800.0 / 0.08, 1e-12);
  EXPECT_NEAR(m.first_l_per_100km, 100.0 / 800.0 / 0.04, 1e-12);
  EXPECT_NEAR(m.all_l_per_100km, 660.0 / 800.0 / 0.16, 1e-12);
  EXPECT_NEAR(m.settled_delta_soc, 0.5185 - 0.52, 1e-12);
  EXPECT_NEAR(m.first_delta_soc, -0.05, 1e-12);

  const auto loose = sc::analyse_multicycle(reps, 0.04, 800.0, 2.64);  // |0.52 - 0.55| < 0.04
  EXPECT_EQ(loose.settled_from, 1);
  const auto never = sc::analyse_multicycle(reps, 1e-4, 800.0, 2.64);
  EXPECT_FALSE(never.settled);
  EXPECT_NEAR(never.settled_l_per_100km, 210.0 / 800.0 / 0.04, 1e-12);  // the last cycle
}

// ---------------------------------------------------------------- balanced

TEST(Balanced, FindsTheRootOfASmoothSocBalance) {
  int runs = 0;
  const auto f = [&](double soc) {
    ++runs;
    const double d = 0.3 * (0.63 - soc) - 0.5 * (0.63 - soc) * (0.63 - soc);  // curved: secant needs a few steps
    return pt(soc, d, 5.0 + 20.0 * d);
  };
  sc::BalancedSettings st;
  st.delta_soc_tolerance = 1e-6;
  const auto b = sc::find_balanced(f, {}, st);
  EXPECT_TRUE(b.found);
  EXPECT_TRUE(b.bracketed);
  EXPECT_NEAR(b.point.soc_start, 0.63, 1e-4);
  EXPECT_NEAR(b.point.fuel_l_per_100km, 5.0, 1e-4);
  EXPECT_TRUE(b.consistent);
  EXPECT_LE(runs, 2 + st.max_runs);
  EXPECT_EQ(static_cast<int>(b.evaluations.size()), runs);

  // Seeds that bracket (the regression's runs) are reused: fewer new runs.
  runs = 0;
  const auto seeded = sc::find_balanced(f, {f(0.6), f(0.7)}, st);
  EXPECT_TRUE(seeded.found);
  EXPECT_EQ(static_cast<int>(seeded.evaluations.size()), runs - 2);
}

TEST(Balanced, AJumpAcrossZeroIsBracketedButNotFound) {
  const auto f = [](double soc) { return pt(soc, soc < 0.555 ? 0.01 : -0.01, soc < 0.555 ? 6.0 : 4.0); };
  sc::BalancedSettings st;
  st.max_runs = 40;
  const auto b = sc::find_balanced(f, {}, st);
  EXPECT_TRUE(b.bracketed);
  EXPECT_FALSE(b.found);
  EXPECT_NEAR(b.bracket_lo, 0.555, 1e-4);
  EXPECT_NEAR(b.bracket_hi, 0.555, 1e-4);
}

TEST(Balanced, AnOutlierAtTheRootIsFlaggedInconsistent) {
  // Smooth balance, but the run at the root costs far more than its neighbours.
  const auto f = [](double soc) {
    const double d = 0.2 * (0.5 - soc);
    return pt(soc, d, std::abs(d) < 1e-3 ? 9.0 : 5.0 + 20.0 * d);
  };
  const auto b = sc::find_balanced(f, {}, sc::BalancedSettings{});
  EXPECT_TRUE(b.found);
  ASSERT_TRUE(b.interpolated_l_per_100km.has_value());
  EXPECT_NEAR(*b.interpolated_l_per_100km, 5.0, 1e-6);
  EXPECT_FALSE(b.consistent);
}

TEST(Balanced, NoSignChangeIsReportedAsNotBracketed) {
  const auto f = [](double soc) { return pt(soc, 0.02 + 0.01 * soc, 6.0); };
  const auto b = sc::find_balanced(f, {}, sc::BalancedSettings{});
  EXPECT_FALSE(b.bracketed);
  EXPECT_FALSE(b.found);
}

// ---------------------------------------------------------------- matrix file

TEST(FuelMatrix, ShippedFileHoldsTheThesisTable51) {
  const auto m = sc::load_fuel_matrix(sc::default_fuel_matrix_file());
  const auto temp = [&](const char* n) {
    const auto* e = m.find_entry(n);
    return e ? e->engine_temp_c : std::nan("");
  };
  EXPECT_DOUBLE_EQ(temp("ec-city"), 20.0);
  EXPECT_DOUBLE_EQ(temp("ec-highway"), 65.0);
  EXPECT_DOUBLE_EQ(temp("ec-combined"), 20.0);
  EXPECT_DOUBLE_EQ(temp("us-city"), 20.0);
  EXPECT_DOUBLE_EQ(temp("us-highway"), 90.0);
  EXPECT_DOUBLE_EQ(temp("hwfet"), 90.0);  // by cycle name: one entry runs it
  ASSERT_NE(m.find_entry("eudc"), nullptr);
  EXPECT_EQ(m.find_entry("eudc")->name, "ec-highway");
  for (const char* c : {"ece15x4", "eudc", "nedc", "ftp75", "hwfet", "us06", "wltc3b"}) EXPECT_NE(m.find_entry(c), nullptr) << c;
  const auto* us = m.find_combination("us-combined");
  ASSERT_NE(us, nullptr);
  EXPECT_EQ(us->parts, (std::vector<std::string>{"us-city", "us-highway"}));
  EXPECT_EQ(us->weights, (std::vector<double>{0.55, 0.45}));
  EXPECT_GE(m.defaults.soc_list.size(), 3u);
}

TEST(FuelMatrix, StrictLoadingNamesFileLineAndKey) {
  const std::string head = "soc_start = [0.5, 0.6]\n[[cycle]]\nname = \"a\"\ncycle = \"nedc\"\nengine_temp_c = 20\n";
  const auto err = [](const std::string& text) {
    return error_of([&] { sc::parse_fuel_matrix(text, "m.toml"); });
  };
  EXPECT_EQ(err(head), "");
  EXPECT_NE(err(head + "engine_temp = 3\n").find("m.toml:6: cycle[0].engine_temp: unknown key"), std::string::npos) << err(head + "engine_temp = 3\n");
  EXPECT_NE(err(head + "methods = [\"fast\"]\n").find("methods"), std::string::npos);
  EXPECT_NE(err("soc_start = [0.6, 0.5]\n" + head.substr(23)).find("m.toml:1: soc_start: expected strictly increasing"),
            std::string::npos)
      << err("soc_start = [0.6, 0.5]\n" + head.substr(23));
  EXPECT_NE(err(head + "[[cycle]]\nname = \"a\"\ncycle = \"eudc\"\nengine_temp_c = 65\n").find("duplicate name"), std::string::npos);
  EXPECT_NE(err(head + "[[cycle]]\nname = \"b\"\ncycle = \"no-such-cycle\"\nengine_temp_c = 65\n").find("no such drive cycle"),
            std::string::npos);
  const std::string comb = "[[combined]]\nname = \"c\"\nparts = [\"a\", \"a\"]\n";
  EXPECT_NE(err(head + comb + "weights = [0.5, 0.6]\n").find("summing to 1"), std::string::npos);
  EXPECT_NE(err(head + comb + "weights = [1.0]\n").find("one weight per part"), std::string::npos);
  EXPECT_NE(err(head + "[[combined]]\nname = \"c\"\nparts = [\"z\"]\nweights = [1.0]\n").find("no [[cycle]] entry named \"z\""),
            std::string::npos);
  EXPECT_NE(err(head + "[balanced]\nsoc_min = 0.8\nsoc_max = 0.5\n").find("soc_max > soc_min"), std::string::npos);
}

// ---------------------------------------------------------------- cycle files with bad rows

TEST(FuelCycleFiles, BadRowsAreRefusedWithFileAndLine) {
  const auto load = [](const char* file) {
    return error_of([&] { hevsim::cycle::load_cycle(std::string(HEVSIM_TEST_DATA_DIR) + "/tests/bad_cycles/" + file); });
  };
  EXPECT_NE(load("non_monotonic_time.csv").find("non_monotonic_time.csv:5: time_s: expected strictly increasing"), std::string::npos);
  EXPECT_NE(load("negative_speed.csv").find("negative_speed.csv:3: speed_kmh: expected a speed >= 0"), std::string::npos);
  EXPECT_NE(load("nan_speed.csv").find("nan_speed.csv:4:"), std::string::npos);
  EXPECT_NE(load("missing_column.csv").find("missing_column.csv:1: speed_kmh: missing column"), std::string::npos);
  EXPECT_NE(load("ragged_row.csv").find("ragged_row.csv:3:"), std::string::npos);
}

// ---------------------------------------------------------------- runs of the reference hybrid

namespace {

const hevsim::vehicle::VehicleSpec& reference() {
  static const auto spec = hevsim::vehicle::load_vehicle(hevsim::io::resolve_vehicle("reference-hev"));
  return spec;
}
sc::FuelRunner runner() {
  sc::FuelRunner r;
  r.spec = &reference();
  return r;
}
hevsim::cycle::DriveCycle load(const std::string& name) { return hevsim::cycle::load_cycle(hevsim::io::resolve_cycle(name)); }

}  // namespace

TEST(FuelRuns, EveryListedCycleKeepsDistanceAndEnergyBalance) {
  const auto r = runner();
  for (const char* name : {"ece15x4", "eudc", "nedc", "ftp75", "hwfet", "us06", "wltc3b"}) {
    const auto c = load(name);
    const auto p = r.point(c, 0.6, 20.0);
    EXPECT_NEAR(p.distance_km, c.distance_m() / 1000.0, 0.005 * c.distance_m() / 1000.0) << name;
    EXPECT_LT(std::abs(p.audit.residual_relative()), 0.005) << name;
    EXPECT_GT(p.fuel_l_per_100km, 1.0) << name;
    EXPECT_LT(p.fuel_l_per_100km, 15.0) << name;
    EXPECT_NEAR(p.co2_g_per_km, p.fuel_l_per_100km * reference().engine->co2_kg_per_l * 10.0, 1e-9) << name;
  }
}

TEST(FuelRuns, ColdStartCostsMoreThanWarmOnNedc) {
  const auto r = runner();
  const auto c = load("nedc");
  const auto cold = r.point(c, 0.6, 20.0), warm = r.point(c, 0.6, 90.0);
  // Same start SOC; the comparison is fair only if the battery did about the same.
  EXPECT_LT(std::abs(cold.delta_soc - warm.delta_soc), 0.01);
  EXPECT_GT(cold.fuel_l_per_100km, 1.02 * warm.fuel_l_per_100km)
      << "cold " << cold.fuel_l_per_100km << " warm " << warm.fuel_l_per_100km;
}

TEST(FuelRuns, RegressionAndBalancedOnEcHighwayAgree) {
  const auto r = runner();
  const auto c = load("eudc");
  sc::FuelSettings s;
  s.soc_list = {0.6, 0.7, 0.8};
  const auto g = sc::run_regression(r, c, 65.0, s);
  EXPECT_TRUE(g.r101.valid);
  EXPECT_GT(g.vs_delta_soc.slope, 0.0);  // charging costs fuel
  EXPECT_GT(g.vs_delta_soc.r2, 0.95);
  EXPECT_LT(g.corrected_l_per_100km, g.points.front().fuel_l_per_100km);
  EXPECT_GT(g.corrected_l_per_100km, g.points.back().fuel_l_per_100km);
  s.balanced.max_runs = 4;
  const auto b = sc::run_balanced(r, c, 65.0, s, g.points);
  EXPECT_TRUE(b.found) << b.to_json().dump();
  EXPECT_LE(b.evaluations.size(), 4u);
  EXPECT_NEAR(b.point.fuel_l_per_100km, g.corrected_l_per_100km, 0.03 * g.corrected_l_per_100km);
}

TEST(FuelRuns, MulticycleOfEcCitySettlesAfterTheFirstCycles) {
  const auto r = runner();
  sc::FuelSettings s;
  s.multicycle.max_repeats = 4;
  const auto m = sc::run_multicycle(r, load("ece15x4"), 20.0, s);
  ASSERT_EQ(m.repetitions.size(), 4u);
  EXPECT_TRUE(m.settled);
  EXPECT_GE(m.settled_from, 1);
  EXPECT_LT(std::abs(m.settled_delta_soc), 2 * s.multicycle.soc_tolerance);
  // The first cycle runs on battery charge from 0.6: it uses less fuel than the settled ones.
  EXPECT_LT(m.first_delta_soc, -0.02);
  EXPECT_LT(m.first_l_per_100km, m.settled_l_per_100km);
  ASSERT_TRUE(m.run.has_value());
  EXPECT_LT(std::abs(m.run->audit.residual_relative()), 0.005);
}
