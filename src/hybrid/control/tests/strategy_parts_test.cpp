// The rule-based strategy's parts, each on its own state: the supervisor, the mode control,
// the energy management, the brakes and the torque split; and the strategy key of control.toml.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "hybrid/control/brakes.h"
#include "hybrid/control/calibration.h"
#include "hybrid/control/control_unit.h"
#include "hybrid/control/energy_management.h"
#include "hybrid/control/mode_control.h"
#include "hybrid/control/supervisor.h"
#include "hybrid/control/torque_split.h"
#include "hybrid/vehicle.h"
#include "components/tests/shipped.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;
using namespace hevsim::control;

namespace {

const fs::path kVehicle = fs::path(HEVSIM_TEST_DATA_DIR) / "vehicles" / "reference-hev" / "vehicle.toml";

const hybrid::HybridVehicle& car() {
  static const auto v = hybrid::HybridVehicle::build(vehicle::load_vehicle(kVehicle));
  return *v;
}

double rpm(double n) { return n * 2.0 * M_PI / 60.0; }

}  // namespace

TEST(Supervisor, TakeOffPedalChoosesTheElectricModeAndFullPedalCranksTheEngine) {
  const auto& v = car();
  const Supervisor sup(v.plant, v.calibration);
  SupervisorState s;
  // A light take-off: electric mode 2, the engine stays off.
  auto d = sup.step(s, {0.3, 0.0, true, 0.7, 0.0, true, 1});
  EXPECT_EQ(d.engine_state, EngineState::off);
  EXPECT_EQ(s.electric_mode, 1);
  // Above the mode-1 take-off pedal: electric mode 1.
  s = {};
  d = sup.step(s, {v.calibration.electric.mode_1_pedal_min + 0.05, 0.0, true, 0.7, 0.0, true, 1});
  EXPECT_EQ(s.electric_mode, 0);
  // Full pedal: maximum performance (1.1) and the engine cranks at once.
  s = {};
  d = sup.step(s, {1.0, 0.0, true, 0.7, 0.0, true, 1});
  EXPECT_EQ(d.engine_state, EngineState::cranking);
  EXPECT_DOUBLE_EQ(d.effective_pedal, 1.1);
  // It fires at the firing speed (and says so, for the PI), and a stall cranks it again.
  d = sup.step(s, {1.0, 1.0, false, 0.7, v.plant.engine_firing_rad_s, false, 0});
  EXPECT_EQ(d.engine_state, EngineState::running);
  EXPECT_TRUE(d.engine_fired);
  d = sup.step(s, {1.0, 1.0, false, 0.7, 0.4 * v.plant.engine_firing_rad_s, false, 0});
  EXPECT_EQ(d.engine_state, EngineState::cranking);
  EXPECT_FALSE(d.engine_fired);
}

TEST(ModeControl, LockUpEngagesAfterTheSteadyTimeOnItsLineAndReleasesOnBraking) {
  const auto& v = car();
  const ModeControl mc(v.plant, v.calibration, v.variogram);
  // A level-out pedal's lock-up point: the pedal's line meets the lock-up line there.
  const auto& p = v.variogram.level_out().front();
  ModeControlState s;
  const double dt = 0.01;
  const int steps = static_cast<int>(std::ceil(v.calibration.mode.lockup_steady_time_s / dt)) + 1;
  ModeDecision d;
  for (int k = 0; k < steps - 2; ++k) d = mc.step(s, p.pedal, p.wheel_rad_s, 1, 0.0, false, 0.0, dt);
  EXPECT_EQ(d.holding_line, 2);
  EXPECT_EQ(d.wanted_transmission_mode, 1);  // not steady long enough yet
  for (int k = 0; k < 3; ++k) d = mc.step(s, p.pedal, p.wheel_rad_s, 1, 0.0, false, 0.0, dt);
  EXPECT_EQ(d.wanted_transmission_mode, 2);
  EXPECT_NEAR(d.set_point_rad_s, p.wheel_rad_s / v.plant.itot_lockup, 1e-9);
  // In lock-up, braking asks for mode 2.
  EXPECT_EQ(mc.step(s, p.pedal, p.wheel_rad_s, 2, 0.0, false, 0.0, dt).wanted_transmission_mode, 2);
  EXPECT_EQ(mc.step(s, p.pedal, p.wheel_rad_s, 2, 0.0, true, 0.0, dt).wanted_transmission_mode, 1);
}

// Issue 18 item 5: on a grade the lock-up zone is read on the pedal less the grade's share, so
// that lock-up holds up to the thesis' table 4.1 gradient and is left beyond it; it engages
// again only on a grade within lockup_engage_fraction of that gradient.
TEST(ModeControl, LockUpHoldsUpToTheTableGradientAndEngagesOnlyWellBelowIt) {
  const auto& v = car();
  const auto& cal = v.calibration;
  const ModeControl mc(v.plant, cal, v.variogram);
  const auto& p = v.variogram.level_out()[v.variogram.level_out().size() / 2];  // a middle level-out point
  const double speed = p.wheel_rad_s * v.plant.wheel_radius_m;
  const double uphill = cal.mode.lockup_release_uphill(speed);
  ASSERT_GT(uphill, 0.0);
  // The pedal that holds the speed on grade g in lock-up: the level pedal's torque plus the
  // grade force's torque at the engine.
  auto holding_pedal = [&](double g) {
    const double grade_nm = (v.plant.road_load_force_n(speed, g) - v.plant.road_load_force_n(speed)) *
                            v.plant.wheel_radius_m / v.plant.hybrid[2].per_wheel[engine];
    return cal.pedal_of_peak_torque_fraction(cal.pedal_peak_torque_fraction(p.pedal) + grade_nm / v.plant.engine_peak_torque_nm);
  };
  const double dt = 0.01;
  ModeControlState s;
  // Just below the release gradient, with the driver's pedal for it: lock-up holds; the pedal
  // alone (read as on the level) would have left the zone.
  const double below = 0.95 * uphill;
  EXPECT_EQ(mc.step(s, holding_pedal(below), p.wheel_rad_s, 2, 0.0, false, below, dt).wanted_transmission_mode, 2);
  EXPECT_EQ(mc.step(s, holding_pedal(below), p.wheel_rad_s, 2, 0.0, false, 0.0, dt).wanted_transmission_mode, 1);
  // Just beyond it: released.
  const double beyond = 1.05 * uphill;
  EXPECT_EQ(mc.step(s, holding_pedal(beyond), p.wheel_rad_s, 2, 0.0, false, beyond, dt).wanted_transmission_mode, 1);
  // In mode 2, steady on the lock-up line: on a grade above the engage fraction it never engages,
  // below it it does after the steady time.
  const int steps = static_cast<int>(std::ceil(cal.mode.lockup_steady_time_s / dt)) + 2;
  const double f = cal.mode.lockup_engage_fraction;
  s = {};
  ModeDecision d;
  for (int k = 0; k < 3 * steps; ++k) d = mc.step(s, holding_pedal((f + 0.1) * uphill), p.wheel_rad_s, 1, 0.0, false, (f + 0.1) * uphill, dt);
  EXPECT_EQ(d.wanted_transmission_mode, 1);
  EXPECT_EQ(d.holding_line, 2);  // on the line, waiting
  s = {};
  for (int k = 0; k < steps; ++k) d = mc.step(s, holding_pedal((f - 0.1) * uphill), p.wheel_rad_s, 1, 0.0, false, (f - 0.1) * uphill, dt);
  EXPECT_EQ(d.wanted_transmission_mode, 2);
}

TEST(EnergyManagement, TheSetPointStaysWithinTheBatteryLimitsAndBrakingAsksForNoEngineTorque) {
  const auto& v = car();
  const EnergyManagement em(v.plant, v.calibration);
  EnergyManagementState s;
  // Low SOC: the SOCogram charges; a small charge limit bounds it.
  const auto free = em.hybrid_request(s, 0.3, rpm(1800), 1, 0.3, false, false, 0.0, -35000, 35000);
  ASSERT_LT(free.battery_power_set_w, -1000.0);
  const auto bounded = em.hybrid_request(s, 0.3, rpm(1800), 1, 0.3, false, false, 0.0, -500, 35000);
  EXPECT_DOUBLE_EQ(bounded.battery_power_set_w, -500.0);
  EXPECT_GT(free.engine_pedal_torque_nm, 0.0);
  EXPECT_LE(free.engine_pedal_torque_nm, free.engine_full_load_nm);
  // Braking: no engine torque; regenerating: the regen line.
  const double regen = em.regen_line_w(s, 0.5, -35000);
  ASSERT_LT(regen, 0.0);
  const auto braking = em.hybrid_request(s, 0.3, rpm(1800), 1, 0.5, true, true, regen, -35000, 35000);
  EXPECT_EQ(braking.engine_pedal_torque_nm, 0.0);
  EXPECT_DOUBLE_EQ(braking.battery_power_set_w, regen);
  EXPECT_DOUBLE_EQ(em.regen_line_w(s, 0.5, -100.0), -100.0);  // within the charge limit
}

TEST(Brakes, FrictionTakesWhatRegenerationLeaves) {
  const auto slow = brake_demand(0.5, 6000, 0.5, 1.0);
  EXPECT_TRUE(slow.braking);
  EXPECT_FALSE(slow.regen_possible);
  EXPECT_DOUBLE_EQ(friction_brake_torque_nm(slow, 0.0), 3000.0);
  const auto fast = brake_demand(0.5, 6000, 20.0, 1.0);
  EXPECT_TRUE(fast.regen_possible);
  EXPECT_DOUBLE_EQ(friction_brake_torque_nm(fast, 1200.0), 1800.0);
  EXPECT_DOUBLE_EQ(friction_brake_torque_nm(fast, 7000.0), 0.0);
  EXPECT_DOUBLE_EQ(friction_brake_torque_nm(brake_demand(0.0, 6000, 20.0, 1.0), 0.0), 0.0);
}

// In hybrid mode 2 the split gives the PI's torque on the engine coordinate and puts the
// battery set point into the machines (shaft power plus losses), by the mode's kinematics.
TEST(TorqueSplit, HybridSplitHoldsTheEngineCoordinateAndDeliversTheBatterySetPoint) {
  const auto& v = car();
  const TorqueSplit split(v.plant, v.calibration, v.variogram);
  components::Machine::Lookup gl, tl;
  const hybrid::ComponentMaps maps(v.generator, gl, v.traction_motor, tl);
  const int mode = 1;
  const auto& k = v.plant.hybrid[mode];
  const double w = 80.0 / 3.6 / v.body().wheel_radius_m, we = rpm(1800);
  SplitInputs in;
  in.wheel_rad_s = w;
  in.speed_m_s = 80.0 / 3.6;
  in.engine_rad_s = we;
  in.generator_rad_s = k.speed(generator, w, we);
  in.traction_motor_rad_s = k.speed(traction_motor, w, we);
  in.pedal = 0.3;
  in.limits = maps.torque_limits(in.generator_rad_s, in.traction_motor_rad_s);
  const double p_set = -5000.0, t_pedal = 60.0;
  TorqueSplitState s;
  SplitTorques t;
  for (int i = 0; i < 30; ++i) t = split.hybrid(s, maps, in, mode, we, t_pedal, 250.0, p_set, 0.01);  // warm passes
  // On the set point the PI asks for no torque: the engine coordinate balances.
  EXPECT_NEAR(k.per_engine[engine] * t.engine_nm + k.per_engine[generator] * t.generator_nm +
                  k.per_engine[traction_motor] * t.traction_motor_nm,
              0.0, 1e-6);
  const double p_electric = maps.generator_electric_power_w(in.generator_rad_s, t.generator_nm) +
                            maps.traction_motor_electric_power_w(in.traction_motor_rad_s, t.traction_motor_nm);
  EXPECT_NEAR(p_electric, p_set, 5.0);  // the fixed point of the losses, to a few watts
  EXPECT_GT(t.compensation_nm, 0.0);    // charging: the engine supplies the machines' power
}

TEST(ControlCalibration, TheStrategyKeyChoosesFromAClosedSet) {
  EXPECT_EQ(car().calibration.strategy, StrategyKind::rule_based);
  const auto file = hevsim::testing::edited_component(
      "control.toml", {{"strategy = \"rule-based\"", "strategy = \"fuzzy\""}});
  const std::string e = hevsim::testing::error_of([&] { load_control_calibration(file); });
  EXPECT_NE(e.find(file.string() + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("rule-based"), std::string::npos) << e;
}
