// Performance tests on the reference hybrid (thesis 5.1): properties of the simulated car.
// Runs use a 0.02 s step and short manoeuvres so that the sanitizer build stays quick.
#include "scenarios/performance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "components/body.h"
#include "io/data_paths.h"
#include "numerics/units.h"
#include "hybrid/sample.h"
#include "hybrid/control/torque_split.h"
#include "hybrid/vehicle.h"
#include "testing/test_files.h"

namespace hevsim::scenarios {
namespace {

using units::kmh_to_m_s;
using units::rpm_to_rad_s;

const vehicle::VehicleSpec& reference() {
  static const auto spec = vehicle::load_vehicle(io::resolve_vehicle("reference-hev"));
  return spec;
}

const PerformanceDefinition& definition() {
  static const auto def = load_performance_definition(default_performance_file());
  return def;
}

PerformanceConditions conditions(double mass_kg, double soc) {
  auto c = default_conditions(reference(), definition());
  c.mass_kg = mass_kg;
  c.soc_start = soc;
  c.dt_s = 0.02;
  c.record_interval_s = 0.1;
  return c;
}

// ---- definition file ------------------------------------------------------------------------

TEST(PerformanceDefinition, ShippedFileLoads) {
  const auto& d = definition();
  EXPECT_EQ(d.summary_masses, (std::vector<std::string>{"test_mass", "gvw"}));
  EXPECT_EQ(d.summary_soc_starts, (std::vector<double>{0.5, 0.7, 0.9}));
  EXPECT_DOUBLE_EQ(d.acceleration.standing_to_kmh, 100.0);
  EXPECT_DOUBLE_EQ(d.acceleration.rolling_from_kmh, 80.0);
  EXPECT_DOUBLE_EQ(d.acceleration.rolling_to_kmh, 120.0);
  EXPECT_DOUBLE_EQ(d.grade.speed_kmh, 90.0);
  EXPECT_EQ(d.traction.pedals.size(), 11u);
  EXPECT_DOUBLE_EQ(d.traction.pedals.back(), 1.1);
}

TEST(PerformanceDefinition, MassSelectorsComeFromTheBody) {
  EXPECT_DOUBLE_EQ(mass_for_selector(reference(), "test_mass"), reference().body.test_mass_kg);
  EXPECT_DOUBLE_EQ(mass_for_selector(reference(), "gvw"), reference().body.gross_vehicle_mass_kg);
  EXPECT_NE(testing::error_of([] { mass_for_selector(reference(), "curb"); }).find("\"curb\""), std::string::npos);
}

std::string shipped_text() {
  std::ifstream in(default_performance_file());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string load_error(const std::string& text) {
  const auto file = testing::write("performance.toml", text);
  return testing::error_of([&] { load_performance_definition(file); });
}

TEST(PerformanceDefinition, StrictLoadingNamesFileLineAndKey) {
  // A misspelt key is rejected.
  std::string t = shipped_text();
  const auto at = t.find("speed_tolerance_kmh =");
  ASSERT_NE(at, std::string::npos);
  t.insert(at, "speed_tolerence_kmh = 1.0\n");
  const auto e1 = load_error(t);
  EXPECT_NE(e1.find("performance.toml"), std::string::npos) << e1;
  EXPECT_NE(e1.find("grade.speed_tolerence_kmh"), std::string::npos) << e1;

  // A bad mass selector and an out-of-range SOC.
  std::string t2 = shipped_text();
  t2.replace(t2.find("\"gvw\"]"), 5, "\"max\"");
  const auto e2 = load_error(t2);
  EXPECT_NE(e2.find("summary.masses"), std::string::npos) << e2;
  EXPECT_NE(e2.find("\"max\""), std::string::npos) << e2;

  std::string t3 = shipped_text();
  t3.replace(t3.find("soc_starts = [0.5, 0.7, 0.9]"), 28, "soc_starts = [0.5, 1.7, 0.9]");
  const auto e3 = load_error(t3);
  EXPECT_NE(e3.find("summary.soc_starts"), std::string::npos) << e3;
  EXPECT_NE(e3.find(":"), std::string::npos) << e3;
}

// ---- acceleration ---------------------------------------------------------------------------

TEST(Performance, ZeroToHundredStaysInModeOneAndTheHeavierCarIsSlower) {
  const auto& spec = reference();
  const auto light = run_acceleration(spec, definition(), conditions(spec.body.test_mass_kg, 0.7), 0.0, 100.0);
  const auto heavy = run_acceleration(spec, definition(), conditions(spec.body.gross_vehicle_mass_kg, 0.7), 0.0, 100.0);
  ASSERT_TRUE(light.reached);
  ASSERT_TRUE(heavy.reached);
  // A plausible diesel-hybrid figure, and the 300 kg heavier car clearly slower (about the mass ratio).
  EXPECT_GT(light.time_s, 5.0);
  EXPECT_LT(light.time_s, 12.0);
  EXPECT_GT(heavy.time_s, light.time_s * 1.08);
  EXPECT_GT(heavy.distance_m, light.distance_m);

  // Once the car moves it never leaves transmission mode 1 (thesis 5.1.2), on the
  // maximum-performance line (effective pedal 1.1) with the engine running most of the run.
  for (const auto* r : {&light, &heavy}) {
    ASSERT_FALSE(r->series.rows<hybrid::Sample>().empty());
    EXPECT_NEAR(r->series.rows<hybrid::Sample>().back().speed_kmh, 100.0, 1.0);
    int moving = 0;
    for (const auto& s : r->series.rows<hybrid::Sample>()) {
      if (s.speed_kmh <= 0.0) continue;
      ++moving;
      EXPECT_EQ(s.transmission_mode, 1.0) << "at " << s.time_s << " s, " << s.speed_kmh << " km/h";
      EXPECT_DOUBLE_EQ(s.effective_pedal, 1.1) << "at " << s.time_s << " s";
    }
    EXPECT_GT(moving, 50);
    // The start (in transmission mode 2 at rest, as the simulation starts) is at standstill only.
    EXPECT_LT(r->transmission_mode_time_s[1], 0.3);
    EXPECT_DOUBLE_EQ(r->transmission_mode_time_s[2], 0.0);
  }
}

TEST(Performance, EightyToHundredTwentyStartsInLockUpAndKickdownLeavesIt) {
  const auto& spec = reference();
  auto c = conditions(spec.body.test_mass_kg, 0.7);
  c.dt_s = 0.01;  // the levelling and the lock-up need the cycle runs' step
  const auto r = run_acceleration(spec, definition(), c, 80.0, 120.0);
  ASSERT_TRUE(r.reached);
  EXPECT_TRUE(r.lockup_at_kickdown);
  EXPECT_GT(r.level_time_s, 1.0);
  EXPECT_GT(r.time_s, 3.0);
  EXPECT_LT(r.time_s, 15.0);
  // Mode 2 for the test (thesis 5.1.3): lock-up released at once, no shift back to mode 1.
  EXPECT_LT(r.transmission_mode_time_s[2], 0.1);
  EXPECT_DOUBLE_EQ(r.transmission_mode_time_s[0], 0.0);
  EXPECT_GT(r.transmission_mode_time_s[1], r.time_s - 0.1);
  // The time series starts at the levelling (negative times) and the test at 0.
  EXPECT_LT(r.series.rows<hybrid::Sample>().front().time_s, -1.0);
  EXPECT_NEAR(r.series.rows<hybrid::Sample>().back().speed_kmh, 120.0, 1.0);
}

// ---- traction ------------------------------------------------------------------------------

double mean_force(const TractionCurve& c, double from_kmh, double to_kmh) {
  double sum = 0;
  int n = 0;
  for (const auto& p : c.points)
    if (p.speed_kmh >= from_kmh && p.speed_kmh <= to_kmh) sum += p.traction_force_n, ++n;
  return n > 0 ? sum / n : 0.0;
}

TEST(Performance, LowStartSocReducesFullPedalTraction) {
  // Thesis 5.1.1 / fig. 5.2: at a low SOC the SOCogram makes the TM charge, and at full
  // pedal the engine cannot compensate, so the wheels get less force.
  const auto& spec = reference();
  auto def = definition();
  def.traction.to_kmh = 90.0;
  const auto low = run_traction_curve(spec, def, conditions(spec.body.test_mass_kg, 0.3), 1.1);
  const auto high = run_traction_curve(spec, def, conditions(spec.body.test_mass_kg, 0.8), 1.1);
  ASSERT_EQ(low.end, "to_kmh");
  ASSERT_EQ(high.end, "to_kmh");
  const double f_low = mean_force(low, 20.0, 90.0), f_high = mean_force(high, 20.0, 90.0);
  EXPECT_GT(f_high, 2000.0);
  EXPECT_LT(f_low, 0.9 * f_high) << "low SOC " << f_low << " N, high SOC " << f_high << " N";
  // Points are every speed step, in increasing speed.
  for (std::size_t i = 1; i < high.points.size(); ++i) EXPECT_GT(high.points[i].speed_kmh, high.points[i - 1].speed_kmh);
}

TEST(Performance, FullPedalFromRestGivesMoreTractionThanALowPedal) {
  const auto& spec = reference();
  auto def = definition();
  def.traction.to_kmh = 40.0;
  const auto c = conditions(spec.body.test_mass_kg, 0.7);
  const auto low = run_traction_curve(spec, def, c, 0.3);
  const auto full = run_traction_curve(spec, def, c, 1.1);
  EXPECT_GT(mean_force(full, 5.0, 40.0), 1.5 * mean_force(low, 5.0, 40.0));
}

TEST(Performance, RoadLoadCurvesAreTheBodysRoadLoad) {
  const auto& spec = reference();
  auto def = definition();
  def.traction.pedals = {0.2};
  def.traction.soc_starts = {};
  def.traction.to_kmh = 10.0;
  const auto r = run_traction(spec, def, conditions(spec.body.gross_vehicle_mass_kg, 0.7));
  ASSERT_EQ(r.road_load.size(), def.traction.road_grades_percent.size());
  EXPECT_DOUBLE_EQ(r.mass_kg, spec.body.gross_vehicle_mass_kg);
  // By hand from the shipped body (vehicle.toml): GVW 2000 kg, c_r 0.0095, c_d A = 0.29 * 2.2 m2,
  // rho 1.2 kg/m3, g 9.81 m/s2, on the steepest grade of the definition (30 %).
  const auto& steep = r.road_load.back();
  ASSERT_DOUBLE_EQ(steep.grade_percent, 30.0);
  ASSERT_FALSE(steep.points.empty());
  const double slope = std::atan(0.30);
  for (const auto& [v, f] : steep.points) {
    const double w = v / 3.6;
    const double by_hand = 2000.0 * 9.81 * (std::sin(slope) + (w > 0 ? 0.0095 * std::cos(slope) : 0.0)) +
                           0.5 * 1.2 * 0.29 * 2.2 * w * w;
    EXPECT_NEAR(f, by_hand, 1e-9 * by_hand) << v << " km/h";
  }
  const auto j = r.to_json();
  EXPECT_TRUE(j.at("pedal_curves").at(0).at("points").at(0).contains("traction_force_n"));
}

// ---- top speed: against a hand calculation -----------------------------------------------

TEST(Performance, TopSpeedIsWhereTheEnginesFullLoadPowerMeetsTheRoadLoad) {
  const auto& spec = reference();
  // From SOC 0.5 the SOCogram is near its charge-sustaining state, so the run is short.
  const auto c = conditions(spec.body.test_mass_kg, 0.5);
  const auto r = run_top_speed(spec, definition(), c);
  ASSERT_TRUE(r.sustained);
  ASSERT_FALSE(r.series.rows<hybrid::Sample>().empty());
  const auto s = r.series.rows<hybrid::Sample>().back();
  const double v_top = r.top_speed_kmh * kmh_to_m_s;

  // Not from the battery; the engine at full load.
  EXPECT_LE(std::abs(r.state.battery_mean_w), definition().sustained.battery_neutral_w);
  auto car = hybrid::HybridVehicle::build(spec, {c.mass_kg, false});
  const double w_e = s.engine_speed_rpm * rpm_to_rad_s;
  const double t_full = car->engine.max_torque_nm(w_e);
  EXPECT_GT(s.engine_torque_nm, 0.98 * t_full);

  // Hand calculation: the power at the wheels is the engine's full-load power at its speed
  // (engine model) plus the machines' shaft powers minus the transmission's drag; the top
  // speed is where the body's road-load power equals it (bisection on the road-load curve).
  const double p_wheels = t_full * w_e + s.generator_torque_nm * s.generator_speed_rpm * rpm_to_rad_s +
                          s.traction_motor_torque_nm * s.traction_motor_speed_rpm * rpm_to_rad_s -
                          s.transmission_drag_w;
  double lo = 1.0, hi = 150.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (components::road_load_power_w(spec.body, mid, 0.0, c.mass_kg) < p_wheels ? lo : hi) = mid;
  }
  EXPECT_NEAR(v_top, lo, 0.02 * lo) << "reported " << r.top_speed_kmh << " km/h, hand calculation " << lo * 3.6;
  // And at the reported speed the measured wheel force equals the road load.
  EXPECT_NEAR(r.state.traction_force_n, r.state.road_load_n, 0.02 * r.state.road_load_n);
  // The engine delivers (nearly) its rated maximum power: the speed is power-limited.
  EXPECT_GT(t_full * w_e, 0.95 * spec.engine->max_power_w);
  // A momentary peak is not the answer: the run settled.
  EXPECT_TRUE(r.state.speed_steady);
}

// ---- grades -------------------------------------------------------------------------------

TEST(Performance, GradeAtNinetyHeldOnAGentleGradeNotOnASteepOne) {
  const auto& spec = reference();
  const auto c = conditions(spec.body.test_mass_kg, 0.7);
  const auto gentle = run_grade_trial(spec, definition(), c, 90.0, 4.0);
  EXPECT_TRUE(gentle.held);
  EXPECT_NEAR(gentle.state.mean_speed_kmh, 90.0, 1.0);
  // A grade beyond table 4.1's lock-up gradients is climbed on the pedal's own variogram line
  // (the gradient held is 15.9 %). Reading the lock-up zone on the grade-corrected pedal there
  // too held the engine on the lock-up line's speed, and 9.4 % was the most held.
  EXPECT_TRUE(run_grade_trial(spec, definition(), c, 90.0, 12.0).held);
  const auto steep = run_grade_trial(spec, definition(), c, 90.0, 30.0);
  EXPECT_FALSE(steep.held);
  EXPECT_LT(steep.state.mean_speed_kmh, 85.0);
}

TEST(Performance, TakeoffOnAModerateGradeButNotOnAVerySteepOne) {
  const auto& spec = reference();
  const auto c = conditions(spec.body.test_mass_kg, 0.7);
  const auto ok = run_takeoff_trial(spec, definition(), c, 10.0);
  EXPECT_TRUE(ok.reached);
  EXPECT_LT(ok.time_s, definition().takeoff.within_s);
  const auto heavy = run_takeoff_trial(spec, definition(), conditions(spec.body.gross_vehicle_mass_kg, 0.7), 10.0);
  EXPECT_TRUE(heavy.reached);
  EXPECT_GT(heavy.time_s, ok.time_s);
  // Not where the road load at rest is beyond the most both machines give there (electric mode
  // 1 at their caps, more than hybrid mode 1 can: the full-pedal take-off's traction at rest).
  auto car = hybrid::HybridVehicle::build(spec);
  const double most_nm = control::electric_wheel_cap_nm(car->plant, car->calibration, 0);
  const double sin_theta = 1.05 * most_nm / (spec.body.test_mass_kg * spec.body.gravity_m_s2 * spec.body.wheel_radius_m);
  ASSERT_LT(sin_theta, 1.0);
  EXPECT_FALSE(run_takeoff_trial(spec, definition(), c, 100.0 * std::tan(std::asin(sin_theta))).reached);
}

// The full-pedal take-off (perf takeoff's largest grade) climbs at least as steep a grade as any
// lower pedal held from rest, and the grade does not fall as the pedal rises.
TEST(Performance, TheTakeoffGradeDoesNotFallAsThePedalRises) {
  const auto& spec = reference();
  const auto c = conditions(spec.body.test_mass_kg, 0.7);
  double last = 0.0;
  for (double pedal : {0.4, 0.6, 0.8, 0.9, 1.0}) {
    auto def = definition();
    def.acceleration.full_pedal = pedal;
    const auto r = run_takeoff(spec, def, c);
    ASSERT_TRUE(r.grade_percent) << "pedal " << pedal;
    EXPECT_GE(*r.grade_percent, last) << "pedal " << pedal;
    last = *r.grade_percent;
  }
}

}  // namespace
}  // namespace hevsim::scenarios

