// The performance tests of hevsim perf on the conventional car (conventional-120kw), against
// hand calculations from its data: the engine's full-load curve, the gear ratios, the
// inertias and the body's road load.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "io/data_paths.h"
#include "numerics/units.h"
#include "scenarios/compare.h"
#include "scenarios/performance.h"
#include "conventional/control.h"
#include "conventional/sample.h"
#include "conventional/vehicle.h"

namespace hevsim::scenarios {
namespace {

using units::kmh_to_m_s;
using units::m_s_to_kmh;

const vehicle::VehicleSpec& conventional() {
  static const auto spec = vehicle::load_vehicle(io::resolve_vehicle("conventional-120kw"));
  return spec;
}

const PerformanceDefinition& definition() {
  static const auto def = load_performance_definition(default_performance_file());
  return def;
}

// The body's road load on a level road, written out from its data.
double level_road_load_n(const components::BodyParams& b, double v, double mass_kg) {
  return 0.5 * b.air_density_kg_m3 * b.drag_coefficient * b.frontal_area_m2 * v * v +
         b.rolling_resistance_coefficient * mass_kg * b.gravity_m_s2;
}

// The car in gear k, from its data: full-load wheel force (less the alternator's torque) and the
// whole car's inertia reflected to the wheels (its mass, wheels, gearbox members and engine).
struct InGear {
  const conventional::ConventionalVehicle& v;
  double alternator_nm(double w_engine) const {
    return v.body().auxiliary_load_w / (v.calibration.alternator_efficiency * w_engine);
  }
  double wheel_force_n(int k, double speed_m_s) const {
    const double i = v.overall_ratio[static_cast<std::size_t>(k)], r = v.body().wheel_radius_m;
    const double w = speed_m_s / r * i;
    return (v.engine.max_torque_nm(w) - alternator_nm(w)) * i / r;
  }
  double inertia_at_wheels_kgm2(int k) const {
    const auto& tx = v.transmission;
    const auto& T = tx.kinematic_map(v.closed_mode[static_cast<std::size_t>(k)]);
    const double t_w = T(static_cast<Eigen::Index>(v.m_wheels), 0);
    double j = 0;
    for (Eigen::Index i = 0; i < T.rows(); ++i) j += tx.inertia_kgm2()(i) * (T(i, 0) / t_w) * (T(i, 0) / t_w);
    return j;
  }
};

// dt = dv / a by the midpoint rule in speed.
template <class Accel>
double time_to(double v0, double v1, Accel&& accel) {
  const int n = 2000;
  double t = 0;
  for (int k = 0; k < n; ++k) t += (v1 - v0) / n / accel(v0 + (k + 0.5) * (v1 - v0) / n);
  return t;
}

// Top speed: in every gear, the speed where the full-load wheel force meets the road load
// (bisection on the written-out road load); the best gear's is the estimate. The gearbox drag
// is left out (about 1 kW at 100 km/h in 5th, gearbox.toml: some 26 N at the top speed against
// 1 400 N of road load), so the simulated top speed is below the estimate, by about 2 % of the
// force, or some 1 km/h at the slope of the road load and of the governor's full-load line.
TEST(ConventionalPerformance, TopSpeedIsWhereTheFullLoadWheelForceMeetsTheRoadLoad) {
  const auto& spec = conventional();
  const auto c = default_conditions(spec, definition());
  const auto car = conventional::ConventionalVehicle::build(spec);
  const InGear g{*car};
  const auto& body = car->body();
  double estimate = 0.0;
  int best_gear = 0;
  for (int k = 1; k <= car->gear_count; ++k) {
    const double r = body.wheel_radius_m, i = car->overall_ratio[static_cast<std::size_t>(k)];
    const double v_max = car->engine.params().max_speed_rad_s / i * r;  // at the redline
    auto excess = [&](double v) { return g.wheel_force_n(k, v) - level_road_load_n(body, v, car->mass_kg()); };
    if (excess(v_max) >= 0.0) continue;  // gear limited by the redline, not by the road load
    double lo = car->engine.params().idle_speed_rad_s / i * r, hi = v_max;
    if (excess(lo) < 0.0) continue;
    for (int n = 0; n < 100; ++n) (excess(0.5 * (lo + hi)) >= 0.0 ? lo : hi) = 0.5 * (lo + hi);
    if (lo > estimate) estimate = lo, best_gear = k;
  }
  ASSERT_GT(estimate, 0.0);

  const auto r = run_top_speed(spec, definition(), c);
  ASSERT_TRUE(r.sustained) << r.state.to_json().dump();
  const double estimate_kmh = estimate * m_s_to_kmh;
  EXPECT_LE(r.top_speed_kmh, estimate_kmh) << "estimate " << estimate_kmh << " km/h in gear " << best_gear;
  EXPECT_GE(r.top_speed_kmh, estimate_kmh - 2.0) << "estimate " << estimate_kmh << " km/h in gear " << best_gear;
  EXPECT_EQ(r.state.transmission_mode, best_gear);
  // At full load, the battery out of play (a conventional car has none: its SOC stays put).
  EXPECT_GT(r.state.engine_load_fraction, 0.98);
  EXPECT_EQ(r.state.battery_mean_w, 0.0);
  EXPECT_NEAR(r.state.traction_force_n, r.state.road_load_n, 0.01 * r.state.road_load_n);
}

// 0-100 km/h against an in-gear estimate from the data:
//  - the standing start's pedal programme (accelerator pressed at the driver's pedal rate while
//    the brake holds the car, then the brake released at the same rate) counted as dead time,
//    (full_pedal + standstill_brake) / pedal_rate;
//  - the launch: the engine revs from idle to the full-pedal launch speed w_L, then the clutch
//    slips passing T_max(w_L) - T_alt (what reaches the wheels through gear 1 accelerates the
//    driven side, the car without the engine), until the input shaft reaches w_L;
//  - in each gear k the whole car under the full-load wheel force against the road load, up to
//    the power peak (where the control shifts up at full pedal), then a shift: the clutch open
//    for shift_open_time_s with no drive (the car coasts against the road load).
// The simulation revs the engine up while the brake is still held (a hill start), which the
// estimate counts after the dead time: up to 0.1 s in the simulation's favour. Left out against
// it: the gearbox drag (0.5 % of the wheel force in gear 1, 2 % at 100 km/h in gear 3), the
// torque below 1750 rpm during the rev-up, the brake released while the clutch already pulls,
// and each upshift's re-engagement (the clutch passes reengage_torque_fraction x T_max while the
// engine comes down to the new gear's speed). Measured: the simulation 2 % (0.17 s) above the
// estimate. Band: the estimate to 4 % (0.33 s) above it, well short of the 0.5-1 s that a
// launch with the clutch taking 0.9 of the engine's torque at idle speed lost.
TEST(ConventionalPerformance, ZeroToHundredWithinABandOfTheInGearEstimate) {
  const auto& spec = conventional();
  const auto c = default_conditions(spec, definition());
  const auto car = conventional::ConventionalVehicle::build(spec);
  const InGear g{*car};
  const auto& body = car->body();
  const auto& cal = car->calibration;
  const auto& ep = car->engine.params();
  const double m = car->mass_kg(), r = body.wheel_radius_m, v_end = definition().acceleration.standing_to_kmh * kmh_to_m_s;

  double estimate = (definition().acceleration.full_pedal + car->driver_params.standstill_brake) /
                    car->driver_params.pedal_rate_per_s;
  // Launch in gear 1.
  const double i1 = car->overall_ratio[1], w_idle = ep.idle_speed_rad_s, w_l = cal.launch_full_pedal_speed_rad_s;
  const double j_e = car->transmission.inertia_kgm2()(static_cast<Eigen::Index>(car->m_engine));
  const double t_c = car->engine.max_torque_nm(w_l) - g.alternator_nm(w_l);
  const double j_driven = g.inertia_at_wheels_kgm2(1) - j_e * i1 * i1;
  const double v_lock = w_l / i1 * r;
  estimate += j_e * (w_l - w_idle) / t_c;
  estimate += time_to(0.0, v_lock, [&](double u) { return (t_c * i1 / r - level_road_load_n(body, u, m)) / (j_driven / (r * r)); });
  // In gear, shifting up at the power peak.
  double v = v_lock;
  for (int k = 1; k <= car->gear_count && v < v_end; ++k) {
    const double v_shift = std::min(v_end, ep.max_power_speed_rad_s / car->overall_ratio[static_cast<std::size_t>(k)] * r);
    if (v_shift <= v) continue;
    const double j = g.inertia_at_wheels_kgm2(k);
    estimate += time_to(v, v_shift, [&](double u) { return (g.wheel_force_n(k, u) - level_road_load_n(body, u, m)) / (j / (r * r)); });
    v = v_shift;
    if (v < v_end) {
      estimate += cal.shift_open_time_s;
      v -= level_road_load_n(body, v, m) / m * cal.shift_open_time_s;
    }
  }

  const auto a = run_acceleration(spec, definition(), c, 0.0, definition().acceleration.standing_to_kmh);
  ASSERT_TRUE(a.reached);
  EXPECT_GE(a.time_s, estimate);
  EXPECT_LE(a.time_s, 1.04 * estimate) << "estimate " << estimate << " s";
  EXPECT_EQ(a.min_transmission_mode, 1);
  EXPECT_GE(a.max_transmission_mode, 2);

  // The launch: while the clutch slips after the rev-up, the engine runs at the launch speed.
  bool slipped = false;
  for (const auto& s : a.series.rows<conventional::Sample>())
    if (s.clutch_phase == static_cast<int>(conventional::ClutchPhase::engaging) && s.gear == 1 && s.time_s > 0.5 && s.speed_kmh < 0.9 * v_lock * m_s_to_kmh) {
      slipped = true;
      EXPECT_NEAR(s.engine_speed_rpm, w_l * units::rad_s_to_rpm, 50.0) << "at " << s.time_s << " s";
    }
  EXPECT_TRUE(slipped);
}

// A rolling start levels at the start speed in the schedule's gear with the clutch locked, and
// the kickdown shifts down: the test's gears lie below the levelling gear.
TEST(ConventionalPerformance, EightyToHundredTwentyKicksDownFromTheLevellingGear) {
  const auto& spec = conventional();
  const auto c = default_conditions(spec, definition());
  const auto& d = definition().acceleration;
  const auto a = run_acceleration(spec, definition(), c, d.rolling_from_kmh, d.rolling_to_kmh);
  ASSERT_TRUE(a.reached);
  EXPECT_TRUE(a.lockup_at_kickdown);
  EXPECT_EQ(a.transmission_mode_time_s.size(), 5u);  // the gearbox's five gears
  EXPECT_LT(a.min_transmission_mode, a.max_transmission_mode);
  const auto standing = run_acceleration(spec, definition(), c, 0.0, d.standing_to_kmh);
  EXPECT_LT(a.time_s, standing.time_s);
}

// The grade test's physics: a steeper grade than the full-load wheel force can hold at 90 km/h
// in any gear is not held, and a gentle one is.
TEST(ConventionalPerformance, GradeAtNinetyHeldOnAGentleGradeNotBeyondTheFullLoadForce) {
  const auto& spec = conventional();
  const auto c = default_conditions(spec, definition());
  const auto car = conventional::ConventionalVehicle::build(spec);
  const InGear g{*car};
  const double v = definition().grade.speed_kmh * kmh_to_m_s, m = car->mass_kg();
  double f_max = 0.0;  // the best gear's full-load force at the speed, within the engine's speeds
  for (int k = 1; k <= car->gear_count; ++k) {
    const double w = v / car->body().wheel_radius_m * car->overall_ratio[static_cast<std::size_t>(k)];
    if (w <= car->engine.params().max_speed_rad_s) f_max = std::max(f_max, g.wheel_force_n(k, v));
  }
  // sin(atan(x)) m g + cos(atan(x)) c_r m g + aero = f_max, solved for the grade x (bisection).
  const auto& b = car->body();
  double lo = 0.0, hi = 1.0;
  for (int n = 0; n < 60; ++n) {
    const double x = 0.5 * (lo + hi), a = std::atan(x);
    const double need = m * b.gravity_m_s2 * (std::sin(a) + b.rolling_resistance_coefficient * std::cos(a)) +
                        0.5 * b.air_density_kg_m3 * b.drag_coefficient * b.frontal_area_m2 * v * v;
    (need <= f_max ? lo : hi) = x;
  }
  EXPECT_FALSE(run_grade_trial(spec, definition(), c, definition().grade.speed_kmh, 100.0 * lo + 1.0).held);
  EXPECT_TRUE(run_grade_trial(spec, definition(), c, definition().grade.speed_kmh, 3.0).held);
  const auto r = run_grade_at_speed(spec, definition(), c, definition().grade.speed_kmh);
  ASSERT_TRUE(r.grade_percent.has_value());
  EXPECT_LT(*r.grade_percent, 100.0 * lo);
}

// The traction diagrams end at the hybrid's lock-up: refused for a conventional car, by name.
TEST(ConventionalPerformance, TractionDiagramsAreForTheHybrid) {
  const auto& spec = conventional();
  const auto c = default_conditions(spec, definition());
  try {
    run_traction_curve(spec, definition(), c, 1.1);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("conventional"), std::string::npos) << e.what();
  }
}

// hevsim compare runs hevsim perf's tests on every car: its conventional figures are perf's.
TEST(ConventionalPerformance, CompareGivesThePerformanceTestsFigures) {
  const auto& spec = conventional();
  const auto& def = definition();
  const auto c = default_conditions(spec, def);
  CompareSettings s;
  s.dt_s = c.dt_s;
  const auto p = vehicle_performance(spec, s);
  const auto& a = def.acceleration;
  EXPECT_EQ(p.mass_kg, spec.body.test_mass_kg);
  EXPECT_EQ(p.accel_0_100_s, run_acceleration(spec, def, c, a.standing_from_kmh, a.standing_to_kmh).time_s);
  EXPECT_EQ(p.accel_80_120_s, run_acceleration(spec, def, c, a.rolling_from_kmh, a.rolling_to_kmh).time_s);
  EXPECT_EQ(p.top_speed_kmh, run_top_speed(spec, def, c).top_speed_kmh);
  EXPECT_EQ(p.grade_at_90_percent, run_grade_at_speed(spec, def, c, def.grade.speed_kmh).grade_percent);
  EXPECT_EQ(p.takeoff_grade_percent, run_takeoff(spec, def, c).grade_percent);
}

}  // namespace
}  // namespace hevsim::scenarios
