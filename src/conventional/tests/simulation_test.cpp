// The conventional comparison cars on the cycles: energy audit, distance, trace following,
// the regulated NEDC gears, no over-revving; the gearbox figures and the loader's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "components/body.h"
#include "cycle/drive_cycle.h"
#include "io/data_paths.h"
#include "numerics/units.h"
#include "conventional/simulation.h"
#include "hybrid/vehicle.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace {

using namespace hevsim;

vehicle::VehicleSpec spec_of(const std::string& name) {
  return vehicle::load_vehicle(std::filesystem::path(HEVSIM_TEST_DATA_DIR) / "vehicles" / name / "vehicle.toml");
}
cycle::DriveCycle cycle_of(const std::string& name) {
  return cycle::load_cycle(std::filesystem::path(HEVSIM_TEST_DATA_DIR) / "cycles" / (name + ".csv"));
}

struct Run {
  sim::RunResult result;
};

// One run per (car, cycle), shared by the tests (each run starts from a fresh vehicle).
const sim::RunResult& run(const std::string& car, const std::string& cycle) {
  static std::map<std::string, sim::RunResult> cache;
  const auto key = car + "/" + cycle;
  auto it = cache.find(key);
  if (it == cache.end()) {
    auto v = conventional::ConventionalVehicle::build(spec_of(car));
    sim::RunOptions o;
    o.record_interval_s = 0.01;  // every step: the gear checks read exact times
    it = cache.emplace(key, run_cycle(*v, cycle_of(cycle), o)).first;
  }
  return it->second;
}

const char* kCars[] = {"conventional-120kw", "conventional-96kw"};
const char* kCycles[] = {"nedc", "ftp75", "hwfet", "us06", "wltc3b"};

TEST(ConventionalCar, GearboxRatiosAndTopGearSpeedPer1000Rpm) {
  auto v = conventional::ConventionalVehicle::build(spec_of("conventional-120kw"));
  ASSERT_EQ(v->gear_count, 5);
  const double ratios[] = {3.07, 1.77, 1.19, 0.87, 0.67};
  for (int k = 1; k <= 5; ++k) EXPECT_NEAR(v->overall_ratio[static_cast<std::size_t>(k)], ratios[k - 1] * 3.77, 1e-12);
  EXPECT_NEAR(v->kmh_per_1000_rpm(5), 47.1, 0.1);  // reference-vehicle.md: about 47 km/h
}

// The 120 kW car's engine through its loader: the published ratings of the 2.4 L five-cylinder
// (120 kW at 4000 rpm, 340 Nm from 1750 to 3000 rpm, redline about 5000 rpm), and the hybrid's
// own engine unchanged.
TEST(ConventionalCar, EngineHasThePublishedFullLoadPoints) {
  auto big = conventional::ConventionalVehicle::build(spec_of("conventional-120kw"));
  auto small = conventional::ConventionalVehicle::build(spec_of("conventional-96kw"));
  const auto& e = big->engine;
  for (double rpm : {1750.0, 2000.0, 2500.0, 3000.0}) EXPECT_NEAR(e.max_torque_nm(units::rpm(rpm)), 340.0, 1e-9) << rpm;
  EXPECT_LT(e.max_torque_nm(units::rpm(1700.0)), 340.0);
  EXPECT_LT(e.max_torque_nm(units::rpm(3050.0)), 340.0);
  EXPECT_NEAR(e.max_torque_nm(units::rpm(4000.0)) * units::rpm(4000.0), 120e3, 0.001 * 120e3);
  EXPECT_NEAR(e.params().max_power_w, 120e3, 0.001 * 120e3);
  EXPECT_NEAR(e.params().max_power_speed_rad_s, units::rpm(4000.0), units::rpm(1.0));
  EXPECT_NEAR(e.params().peak_torque_nm, 340.0, 1e-9);
  EXPECT_NEAR(e.params().max_speed_rad_s, units::rpm(5000.0), 1e-9);
  EXPECT_EQ(e.max_torque_nm(units::rpm(5000.0)), 0.0);
  EXPECT_NEAR(small->engine.params().peak_torque_nm, 307.9, 0.1);
  EXPECT_NEAR(small->engine.params().max_power_speed_rad_s, units::rpm(4250.39), units::rpm(1.0));
}

// The fuel map is the OM611's scaled in torque by 2401/2151 cm3 and in speed by the ratio of
// the rated speeds: the best-BSFC point moves by those factors and keeps its BSFC.
TEST(ConventionalCar, FuelMapIsTheOm611ScaledToDisplacementAndRatedSpeed) {
  auto big = conventional::ConventionalVehicle::build(spec_of("conventional-120kw"));
  auto small = conventional::ConventionalVehicle::build(spec_of("conventional-96kw"));
  struct Best {
    double bsfc_g_per_kwh = 1e9, rpm = 0, nm = 0;
  };
  auto best = [](const components::Engine& e, double speed_scale, double torque_scale) {
    Best b;  // over the OM611 map's nodes, mapped to this engine
    for (double rpm = 1250.0; rpm <= 4250.0; rpm += 250.0)
      for (double nm = 50.0; nm <= 300.0; nm += 10.0) {
        const double w = units::rpm(rpm * speed_scale), t = nm * torque_scale;
        if (t > e.max_torque_nm(w)) continue;
        const double bsfc = e.fuel_rate_hot_g_s(w, t) * 3.6e6 / (t * w);
        if (bsfc < b.bsfc_g_per_kwh) b = {bsfc, rpm * speed_scale, t};
      }
    return b;
  };
  const double k = 4000.0 / 4250.39, s = 2401.0 / 2151.0;
  const Best a = best(small->engine, 1.0, 1.0), b = best(big->engine, k, s);
  EXPECT_NEAR(a.rpm, 2000.0, 1.0);  // the OM611's island: 211 g/kWh at 2000 rpm, 250 Nm
  EXPECT_NEAR(a.bsfc_g_per_kwh, 211.0, 0.5);
  EXPECT_NEAR(b.rpm / a.rpm, k, 1e-4);  // the file's scales are these ratios to 5 digits
  EXPECT_NEAR(b.nm / a.nm, s, 1e-4);
  EXPECT_NEAR(b.bsfc_g_per_kwh, a.bsfc_g_per_kwh, 1e-3 * a.bsfc_g_per_kwh);
  // The motoring torque scales with the displacement (ADVISOR's correlation).
  EXPECT_NEAR(big->engine.motoring_torque_nm(units::rpm(2000.0 * k)) / small->engine.motoring_torque_nm(units::rpm(2000.0)),
              s, 1e-4);
}

// A full-pedal start from rest in first gear against a hand estimate from the full-load curve,
// the gear ratio and the inertias. The estimate's assumptions:
//  - the engine is held at the launch speed w_L while the clutch slips, so the clutch passes
//    T_c = T_max(w_L) - T_alt(w_L); reaching w_L from idle costs the car the angular momentum
//    J_e (w_L - w_idle) that the engine takes instead, a delay of J_e (w_L - w_idle) / T_c;
//  - slipping, the car and the driveline behind the clutch (their inertia at the wheels
//    J_1 - J_e i_1^2, J_1 that of the whole car in gear 1) accelerate under T_c i_1 against
//    the road load; locked (above w_L / i_1), the whole car under (T_max(w) - T_alt(w)) i_1;
//  - gearbox drag is left out: 1 N m (+ 0.002 N m s/rad) at the input and 1.5 N m at the output
//    (gearbox.toml), 17 N m at the wheels against 3 700-3 900 N m, 0.5 %.
// Both make the simulation slower than the estimate, never quicker: the drag by 0.5 %, and the
// rev-up from idle to 1750 rpm (about 0.09 s), in which the engine gives 156-340 N m, some
// 250 N m on average, instead of T_max(w_L) = 340 N m: about 8 N m s less clutch impulse, 0.025 s
// of the 1.6 s. Tolerance: the estimate up to 3 % above it.
TEST(ConventionalCar, FullPedalLaunchMatchesTheHandEstimate) {
  auto v = conventional::ConventionalVehicle::build(spec_of("conventional-120kw"));
  const auto& e = v->engine;
  const auto& body = v->body();
  const auto& tx = v->transmission;
  const double r = body.wheel_radius_m, m = v->mass_kg(), i1 = v->overall_ratio[1];
  const double w_idle = e.params().idle_speed_rad_s, w_l = v->calibration.launch_full_pedal_speed_rad_s;
  const double j_e = tx.inertia_kgm2()(static_cast<Eigen::Index>(v->m_engine));
  const auto& T = tx.kinematic_map(v->closed_mode[1]);
  const double t_w = T(static_cast<Eigen::Index>(v->m_wheels), 0);
  double j1 = 0;  // the whole car in gear 1, at the wheels
  for (Eigen::Index i = 0; i < T.rows(); ++i) j1 += tx.inertia_kgm2()(i) * (T(i, 0) / t_w) * (T(i, 0) / t_w);
  const double j_driven = j1 - j_e * i1 * i1;
  auto t_alt = [&](double w) { return body.auxiliary_load_w / (v->calibration.alternator_efficiency * w); };
  const double t_c = e.max_torque_nm(w_l) - t_alt(w_l);
  const double v_lock = w_l / i1 * r;
  const double v_end = 0.9 * e.params().max_power_speed_rad_s / i1 * r;  // short of the upshift
  ASSERT_GT(v_end, 1.5 * v_lock);
  // Integrate dt = dv / a by the midpoint rule in speed.
  auto time_to = [&](double v0, double v1, auto&& accel) {
    const int n = 2000;
    double t = 0;
    for (int k = 0; k < n; ++k) {
      const double vm = v0 + (k + 0.5) * (v1 - v0) / n;
      t += (v1 - v0) / n / accel(vm);
    }
    return t;
  };
  const double t_slip = time_to(0.0, v_lock, [&](double u) {
    return (t_c * i1 / r - components::road_load_force_n(body, u, 0.0, m)) / (j_driven / (r * r));
  });
  const double t_locked = time_to(v_lock, v_end, [&](double u) {
    const double w = u / r * i1;
    return ((e.max_torque_nm(w) - t_alt(w)) * i1 / r - components::road_load_force_n(body, u, 0.0, m)) / (j1 / (r * r));
  });
  const double estimate_s = j_e * (w_l - w_idle) / t_c + t_slip + t_locked;

  conventional::ConventionalSimulation sim(*v, {0.6, 90.0, 0.0});
  driver::DriverCommand full;
  full.pedal = 1.0;
  const double dt = 0.01;
  double t = 0, u0 = 0, simulated_s = -1, max_slip_rpm_error = 0;
  while (t < 10.0 && simulated_s < 0) {
    sim.step(full, 0.0, dt);
    t += dt;
    const double u1 = sim.speed_m_s();
    if (!sim.clutch_engaged() && t > 0.3)  // slipping, after the rev-up: held at w_L
      max_slip_rpm_error = std::max(max_slip_rpm_error, std::abs(sim.engine_speed_rad_s() - w_l) * units::rad_s_to_rpm);
    if (u1 >= v_end) simulated_s = t - dt * (u1 - v_end) / (u1 - u0);
    u0 = u1;
  }
  EXPECT_EQ(sim.gear(), 1);
  EXPECT_LT(max_slip_rpm_error, 50.0);
  EXPECT_GE(simulated_s, estimate_s);
  EXPECT_LE(simulated_s, 1.03 * estimate_s) << "estimate " << estimate_s << " s";
}

TEST(ConventionalCar, CyclesCloseTheEnergyAuditAndFollowTheTrace) {
  for (const char* car : kCars)
    for (const char* c : kCycles) {
      SCOPED_TRACE(std::string(car) + " on " + c);
      const auto& s = run(car, c).summary;
      EXPECT_LT(std::abs(s.audit.residual_relative()), 0.005);
      EXPECT_LT(std::abs(s.distance_m / s.cycle_distance_m - 1.0), 0.005);
      EXPECT_LT(s.trace_error_rms_kmh, 1.0);
      EXPECT_GT(s.fuel_l_per_100km, 3.0);
      EXPECT_LT(s.fuel_l_per_100km, 10.0);
      EXPECT_DOUBLE_EQ(s.soc_end, s.soc_start);               // no battery
      EXPECT_DOUBLE_EQ(s.audit.battery_stored_change_j, 0.0);
      EXPECT_GT(s.audit.engagement_loss_j, 0.0);              // the clutch slips at every launch
      EXPECT_GT(s.details.at("clutch_slip_loss_kj").get<double>(), 0.0);
      // Drivability: no start (the engine runs the whole run), jerk measured, the hybrid's
      // figures null.
      const auto d = s.to_json().at("drivability");
      EXPECT_EQ(d.at("engine_starts"), 0);
      EXPECT_GT(d.at("jerk_rms_m_s3").get<double>(), 0.0);
      for (const char* k : {"engine_stops", "stalls", "lockup_engagements", "engine_speed_error_rms_rpm",
                            "battery_outside_set_point_s"})
        EXPECT_TRUE(d.at(k).is_null()) << k;
    }
}

TEST(ConventionalCar, NeverOverRevsTheEngine) {
  for (const char* car : kCars)
    for (const char* c : kCycles) {
      SCOPED_TRACE(std::string(car) + " on " + c);
      const auto& r = run(car, c);
      const double limit = r.summary.details.at("engine_max_speed_rpm").get<double>();
      EXPECT_LE(r.summary.details.at("max_engine_speed_rpm").get<double>(), limit);
      double max_rpm = 0;
      for (const auto& x : r.series.rows<conventional::Sample>()) max_rpm = std::max(max_rpm, x.engine_speed_rpm);
      EXPECT_LE(max_rpm, limit);
      EXPECT_GE(max_rpm, 1500.0);  // and the series is the engine's
    }
}

// R83 Annex 4a: in the middle of each operation of the ECE-15 table the gearbox is in the
// prescribed gear with the clutch engaged (steady speeds and accelerations), or declutched.
TEST(ConventionalCar, NedcGearsFollowTheRegulatedTable) {
  const auto& r = run("conventional-120kw", "nedc");
  EXPECT_EQ(r.summary.details.at("regulated_gear_table"), "nedc");
  auto at = [&](double t) {
    const auto& s = r.series.rows<conventional::Sample>();
    const auto i = static_cast<std::size_t>(std::lround(t / 0.01)) - 1;
    return s.at(i);
  };
  struct Op {
    double t;
    int gear;  // 0: clutch disengaged
  };
  // ECE-15 operations (mid times, s) and their gears; then four EUDC operations.
  // Launches (ops 7 and 14) are checked at their end: the clutch slips during them.
  const Op ece[] = {{5, 0}, {19, 1}, {40, 0}, {53.8, 1}, {73, 2}, {105, 0}, {121.8, 1}, {128, 2},
                    {149, 3}, {169, 3}, {181, 2}, {192, 0}};
  for (int rep = 0; rep < 4; ++rep)
    for (const auto& op : ece) {
      const double t = rep * 195.0 + op.t;
      SCOPED_TRACE("t = " + std::to_string(t));
      const auto x = at(t);
      if (op.gear == 0) {
        EXPECT_EQ(x.clutch_locked, 0);  // clutch not engaged
      } else {
        EXPECT_EQ(x.gear, op.gear);
        EXPECT_EQ(x.clutch_locked, 1);
      }
    }
  const Op eudc[] = {{10, 0}, {31, 2}, {55, 4}, {86, 5}, {150, 4}, {300, 5}, {341, 5}, {390, 0}};
  for (const auto& op : eudc) {
    const double t = 780.0 + op.t;
    SCOPED_TRACE("EUDC t = " + std::to_string(t));
    const auto x = at(t);
    if (op.gear == 0) EXPECT_EQ(x.clutch_locked, 0);
    else {
      EXPECT_EQ(x.gear, op.gear);
      EXPECT_EQ(x.clutch_locked, 1);
    }
  }
  // Idle with fuel while stopped (clutch open): about idle speed and a positive fuel rate.
  const auto idle = at(40.0);
  EXPECT_NEAR(idle.engine_speed_rpm, 800.0, 5.0);
  EXPECT_GT(idle.fuel_rate_g_s, 0.0);
}

TEST(ConventionalCar, FuelIsCutOnOverrunAndThereIsNoRegeneration) {
  const auto& r = run("conventional-120kw", "nedc");
  int overrun = 0;
  for (const auto& x : r.series.rows<conventional::Sample>())
    if (x.clutch_phase == static_cast<int>(conventional::ClutchPhase::locked) && x.pedal == 0.0 && x.engine_speed_rpm > 900.0) {  // clutch locked
      ++overrun;
      EXPECT_EQ(x.fuel_rate_g_s, 0.0);
      EXPECT_LT(x.engine_torque_nm, 0.0);  // closed-throttle drag
    }
  EXPECT_GT(overrun, 100);
  EXPECT_EQ(r.summary.audit.battery_terminal_j, 0.0);
  EXPECT_GT(r.summary.audit.friction_brake_j, 0.0);
}

TEST(ConventionalCar, EngineSpeedScheduleShiftsUpAndDownOnOtherCycles) {
  const auto& r = run("conventional-120kw", "ftp75");
  EXPECT_TRUE(r.summary.details.at("regulated_gear_table").is_null());
  const auto& g = r.summary.details.at("gear_time_s");
  for (int k = 1; k <= 5; ++k) EXPECT_GT(g.at(std::to_string(k)).get<double>(), 5.0) << "gear " << k;
  // No hunting: fewer than one shift per 10 s of the cycle.
  EXPECT_LT(r.summary.details.at("gear_shifts").get<int>(), 1874 / 10);
}

TEST(ConventionalCar, DeterministicRuns) {
  auto a = conventional::ConventionalVehicle::build(spec_of("conventional-96kw"));
  auto b = conventional::ConventionalVehicle::build(spec_of("conventional-96kw"));
  sim::RunOptions o;
  o.record = false;
  const auto ra = run_cycle(*a, cycle_of("eudc"), o).summary;
  const auto rb = run_cycle(*b, cycle_of("eudc"), o).summary;
  EXPECT_EQ(ra.fuel_g, rb.fuel_g);
  EXPECT_EQ(ra.distance_m, rb.distance_m);
}

TEST(ConventionalCar, HybridBuilderRefusesAConventionalCarAndViceVersa) {
  const auto msg = hevsim::testing::error_of([] { hevsim::hybrid::HybridVehicle::build(spec_of("conventional-120kw")); });
  EXPECT_NE(msg.find("architecture"), std::string::npos);
  const auto msg2 = hevsim::testing::error_of([] { conventional::ConventionalVehicle::build(spec_of("reference-hev")); });
  EXPECT_NE(msg2.find("expected \"conventional\""), std::string::npos);
}

TEST(ConventionalCar, GearTableErrorsNameFileLineAndKey) {
  const auto dir = hevsim::testing::temp_dir();
  hevsim::testing::write("g.csv", "from_s,to_s,gear\n0,10,1\n12,20,2\n");
  hevsim::testing::write("control.toml", R"([clutch]
capacity_nm = 500.0
shift_open_time_s = 0.4
declutch_below_rpm = 550.0
reengage_torque_fraction = 0.9
[launch]
engine_speed_rpm = 1100.0
full_pedal_engine_speed_rpm = 2200.0
speed_gain_per_s = 20.0
engage_pedal = 0.02
[idle]
governor_gain_nm_per_rad_s = 3.0
[alternator]
efficiency = 0.6
[shift_schedule]
pedal = [0.0, 1.0]
upshift_rpm = [1800.0, 3500.0]
downshift_rpm = [1000.0, 1800.0]
full_load_pedal = 0.95
min_time_in_gear_s = 2.0
upshift_margin = 1.1
kickdown_release_pedal = 0.5
[[regulated_gears]]
cycle = "x"
parts = ["g.csv"]
)");
  const auto msg = hevsim::testing::error_of([&] { conventional::load_conventional_calibration(dir / "control.toml", 5); });
  EXPECT_NE(msg.find("g.csv:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("from_s"), std::string::npos) << msg;
  hevsim::testing::write("g.csv", "from_s,to_s,gear\n0,10,6\n");
  const auto msg2 = hevsim::testing::error_of([&] { conventional::load_conventional_calibration(dir / "control.toml", 5); });
  EXPECT_NE(msg2.find("gear"), std::string::npos) << msg2;
  hevsim::testing::write("g.csv", "from_s,to_s,gear\n0,10,1\n");
  EXPECT_EQ(hevsim::testing::error_of([&] { conventional::load_conventional_calibration(dir / "control.toml", 5); }), "");
}

}  // namespace
