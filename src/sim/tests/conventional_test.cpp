// The conventional comparison cars on the cycles: energy audit, distance, trace following,
// the regulated NEDC gears, no over-revving; the gearbox figures and the loader's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "cycle/drive_cycle.h"
#include "io/data_paths.h"
#include "numerics/units.h"
#include "sim/conventional_simulation.h"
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
    auto v = sim::ConventionalVehicle::build(spec_of(car));
    sim::RunOptions o;
    o.record_interval_s = 0.01;  // every step: the gear checks read exact times
    it = cache.emplace(key, sim::run_cycle(*v, cycle_of(cycle), o)).first;
  }
  return it->second;
}

const char* kCars[] = {"conventional-120kw", "conventional-96kw"};
const char* kCycles[] = {"nedc", "ftp75", "hwfet", "us06", "wltc3b"};

TEST(ConventionalCar, GearboxRatiosAndTopGearSpeedPer1000Rpm) {
  auto v = sim::ConventionalVehicle::build(spec_of("conventional-120kw"));
  ASSERT_EQ(v->gear_count, 5);
  const double ratios[] = {3.07, 1.77, 1.19, 0.87, 0.67};
  for (int k = 1; k <= 5; ++k) EXPECT_NEAR(v->overall_ratio[static_cast<std::size_t>(k)], ratios[k - 1] * 3.77, 1e-12);
  EXPECT_NEAR(v->kmh_per_1000_rpm(5), 47.1, 0.1);  // reference-vehicle.md: about 47 km/h
}

TEST(ConventionalCar, ScaledEngineHas340NmAndTheHybridEngine308Nm) {
  auto big = sim::ConventionalVehicle::build(spec_of("conventional-120kw"));
  auto small = sim::ConventionalVehicle::build(spec_of("conventional-96kw"));
  EXPECT_NEAR(big->engine.params().peak_torque_nm, 340.0, 0.5);
  EXPECT_NEAR(small->engine.params().peak_torque_nm, 307.9, 0.1);
  // Scaled in torque (340/308) and speed (1.13) and capped: the rated 120 kW, at the
  // OM611's peak-power speed times the speed scale.
  EXPECT_NEAR(big->engine.params().max_power_w, 120e3, 0.005 * 120e3);
  EXPECT_NEAR(big->engine.params().max_power_speed_rad_s / small->engine.params().max_power_speed_rad_s, 1.13, 0.01);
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
      for (const auto& x : r.series.samples) max_rpm = std::max(max_rpm, x.engine_speed_rpm);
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
    const auto& s = r.series.samples;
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
        EXPECT_EQ(x.holding_line, 0.0);  // clutch not engaged
      } else {
        EXPECT_EQ(x.transmission_mode, op.gear);
        EXPECT_EQ(x.holding_line, 1.0);
      }
    }
  const Op eudc[] = {{10, 0}, {31, 2}, {55, 4}, {86, 5}, {150, 4}, {300, 5}, {341, 5}, {390, 0}};
  for (const auto& op : eudc) {
    const double t = 780.0 + op.t;
    SCOPED_TRACE("EUDC t = " + std::to_string(t));
    const auto x = at(t);
    if (op.gear == 0) EXPECT_EQ(x.holding_line, 0.0);
    else {
      EXPECT_EQ(x.transmission_mode, op.gear);
      EXPECT_EQ(x.holding_line, 1.0);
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
  for (const auto& x : r.series.samples)
    if (x.operating_mode == 2.0 && x.pedal == 0.0 && x.engine_speed_rpm > 900.0) {  // clutch locked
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
  auto a = sim::ConventionalVehicle::build(spec_of("conventional-96kw"));
  auto b = sim::ConventionalVehicle::build(spec_of("conventional-96kw"));
  sim::RunOptions o;
  o.record = false;
  const auto ra = sim::run_cycle(*a, cycle_of("eudc"), o).summary;
  const auto rb = sim::run_cycle(*b, cycle_of("eudc"), o).summary;
  EXPECT_EQ(ra.fuel_g, rb.fuel_g);
  EXPECT_EQ(ra.distance_m, rb.distance_m);
}

TEST(ConventionalCar, HybridBuilderRefusesAConventionalCarAndViceVersa) {
  const auto msg = hevsim::testing::error_of([] { sim::HybridVehicle::build(spec_of("conventional-120kw")); });
  EXPECT_NE(msg.find("architecture"), std::string::npos);
  const auto msg2 = hevsim::testing::error_of([] { sim::ConventionalVehicle::build(spec_of("reference-hev")); });
  EXPECT_NE(msg2.find("expected \"conventional\""), std::string::npos);
}

TEST(ConventionalCar, GearTableErrorsNameFileLineAndKey) {
  const auto dir = hevsim::testing::temp_dir();
  hevsim::testing::write("g.csv", "from_s,to_s,gear\n0,10,1\n12,20,2\n");
  hevsim::testing::write("control.toml", R"([clutch]
capacity_nm = 500.0
shift_open_time_s = 0.4
declutch_below_rpm = 550.0
[launch]
engine_speed_rpm = 1100.0
full_pedal_engine_speed_rpm = 2200.0
torque_fraction = 0.9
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
[[regulated_gears]]
cycle = "x"
parts = ["g.csv"]
)");
  const auto msg = hevsim::testing::error_of([&] { control::load_conventional_calibration(dir / "control.toml", 5); });
  EXPECT_NE(msg.find("g.csv:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("from_s"), std::string::npos) << msg;
  hevsim::testing::write("g.csv", "from_s,to_s,gear\n0,10,6\n");
  const auto msg2 = hevsim::testing::error_of([&] { control::load_conventional_calibration(dir / "control.toml", 5); });
  EXPECT_NE(msg2.find("gear"), std::string::npos) << msg2;
  hevsim::testing::write("g.csv", "from_s,to_s,gear\n0,10,1\n");
  EXPECT_EQ(hevsim::testing::error_of([&] { control::load_conventional_calibration(dir / "control.toml", 5); }), "");
}

}  // namespace
