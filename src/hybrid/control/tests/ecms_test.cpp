// ECMS (ecms.h): its [ecms] keys in control.toml, the strategy key choosing it, and its
// decision: the equivalence factor weighs battery power against fuel power.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "hybrid/control/calibration.h"
#include "hybrid/control/control_unit.h"
#include "hybrid/control/ecms.h"
#include "hybrid/vehicle.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;
using namespace hevsim::control;

namespace {

const fs::path kVehicleDir = fs::path(HEVSIM_TEST_DATA_DIR) / "vehicles" / "reference-hev";

// The shipped control.toml with one replacement, beside its socogram tables; and the line the
// replacement lands on.
struct Edited {
  fs::path file;
  int line = 0;
};
Edited edited_control(const std::string& from, const std::string& to) {
  std::string text = hevsim::testing::read_text(kVehicleDir / "control.toml");
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("edit not applicable: " + from);
  text.replace(at, from.size(), to);
  const fs::path dir = hevsim::testing::temp_dir() / "vehicle";
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(kVehicleDir))
    if (e.path().extension() == ".csv") fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
  std::ofstream(dir / "control.toml") << text;
  return {dir / "control.toml", 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'))};
}

const hybrid::HybridVehicle& car() {
  static const auto v = hybrid::HybridVehicle::build(vehicle::load_vehicle(kVehicleDir / "vehicle.toml"));
  return *v;
}

}  // namespace

TEST(EcmsCalibration, TheShippedKeysLoadAndTheStrategyKeyChoosesEcms) {
  const auto& e = car().calibration.ecms;
  EXPECT_EQ(e.equivalence, Equivalence::constant);
  EXPECT_GT(e.s, 1.0);
  EXPECT_GE(e.s_max, e.s_min);
  const auto f = edited_control("strategy = \"rule-based\"", "strategy = \"ecms\"");
  const auto cal = load_control_calibration(f.file);
  EXPECT_EQ(cal.strategy, StrategyKind::ecms);
  const ControlUnit unit(car().plant, cal, car().variogram);
  EXPECT_TRUE(std::holds_alternative<EcmsStrategy>(unit.strategy()));
  EXPECT_TRUE(std::holds_alternative<EcmsState>(unit.initial_state(false, 1)));
}

TEST(EcmsCalibration, BadKeysAreRefusedWithFileLineAndKey) {
  struct Case {
    std::string from, to, key;
    int line_offset = 0;  // the bad key's line after the replacement's first
  };
  const Case cases[] = {
      {"s = 2.5 ", "s = 50.0 ", "ecms.s"},                                  // out of range
      {"equivalence = \"constant\"", "equivalence = \"fixed\"", "ecms.equivalence"},  // not a choice
      {"kp_per_soc = 2.0", "kp_per_soc = -1.0", "ecms.kp_per_soc"},
      {"s_max = 3.0 ", "s_max = 1.0 ", "ecms.s_max"},                        // below s_min
      {"engine_speed_points = 30", "engine_speed_points = 1", "ecms.engine_speed_points"},
      {"decision_period_s = 0.5", "decision_period_s = 0.5\nperiod_s = 0.5", "ecms.period_s", 1},  // unknown key
  };
  for (const auto& c : cases) {
    const auto f = edited_control(c.from, c.to);
    const std::string e = hevsim::testing::error_of([&] { load_control_calibration(f.file); });
    const std::string where = f.file.string() + ":" + std::to_string(f.line + c.line_offset) + ": " + c.key;
    EXPECT_NE(e.find(where), std::string::npos) << "expected " << where << " in: " << e;
  }
}

// At a steady 60 km/h in mode 2 with a moderate wheel torque, a huge factor makes the best point
// charge the battery, a tiny one discharge it with less fuel.
TEST(EcmsDecision, AHugeFactorChargesAndATinyOneDischarges) {
  const auto& v = car();
  const EcmsStrategy ecms(v.plant, v.calibration, v.variogram);
  components::Machine::Lookup gl, tl;
  const hybrid::ComponentMaps maps(v.generator, gl, v.traction_motor, tl);
  EcmsConditions c;
  c.wheel_rad_s = 60.0 / 3.6 / v.plant.wheel_radius_m;
  c.wheel_torque_nm = 300.0;
  c.auxiliary_power_w = 300.0;
  c.battery_max_discharge_w = 30e3;
  c.battery_max_charge_w = -30e3;
  numerics::Hint2D hint;
  c.equivalence = 20.0;
  const auto charge = ecms.best_point(1, v.plant.engine_idle_rad_s, v.plant.engine_max_rad_s, c, maps, hint);
  c.equivalence = 0.05;
  const auto discharge = ecms.best_point(1, v.plant.engine_idle_rad_s, v.plant.engine_max_rad_s, c, maps, hint);
  ASSERT_TRUE(charge.ok && discharge.ok);
  EXPECT_LT(charge.battery_power_w, -10e3);
  EXPECT_GT(discharge.battery_power_w, 3e3);
  EXPECT_LT(discharge.fuel_g_s, charge.fuel_g_s);
  // The adaptive law raises the factor below its target SOC, within its bounds.
  auto cal = v.calibration;
  cal.ecms.equivalence = Equivalence::adaptive;
  const EcmsStrategy adaptive(v.plant, cal, v.variogram);
  EXPECT_GT(adaptive.equivalence(cal.ecms.soc_target - 0.05), adaptive.equivalence(cal.ecms.soc_target));
  EXPECT_DOUBLE_EQ(adaptive.equivalence(cal.ecms.soc_target), cal.ecms.s);
  EXPECT_DOUBLE_EQ(adaptive.equivalence(0.0), cal.ecms.s_max);
  EXPECT_DOUBLE_EQ(adaptive.equivalence(1.0), cal.ecms.s_min);
}

// Under ECMS the electric drive asks for the pedal demand (no SOC in it), so the driver's feel
// of the take-off is that table's wheel force at every SOC; the rule-based torque table's
// assist follows the SOC, and so does its feel.
TEST(EcmsDriverFeel, TheTakeOffProgressionIsThePedalDemandsWheelForce) {
  auto spec = vehicle::load_vehicle(kVehicleDir / "vehicle.toml");
  spec.hybrid_control->strategy = StrategyKind::ecms;
  const auto ecms_car = hybrid::HybridVehicle::build(spec);
  const auto& v = *ecms_car;
  const auto low = v.driver_feel(0.35), high = v.driver_feel(0.75);
  ASSERT_FALSE(low.progression_force_n.empty());
  EXPECT_EQ(low.progression_pedal, high.progression_pedal);
  EXPECT_EQ(low.progression_force_n, high.progression_force_n);
  // Full pedal: the pedal demand of electric mode 1 on the wheels.
  components::Machine::Lookup gl, tl;
  const hybrid::ComponentMaps maps(v.generator, gl, v.traction_motor, tl);
  const TorqueSplit split(v.plant, v.calibration, v.variogram, &maps);
  numerics::SegmentHint hint;
  double full_n = 0.0;
  for (double p : low.progression_pedal) {
    const int e = p > v.calibration.electric.mode_1_pedal_min ? 0 : 1;
    full_n = std::max(full_n, std::abs(split.pedal_demand_wheel_nm(e, p, hint)) / v.plant.wheel_radius_m);
  }
  EXPECT_DOUBLE_EQ(low.progression_force_n.back(), full_n);
  const auto rule_low = car().driver_feel(0.35), rule_high = car().driver_feel(0.75);
  EXPECT_NE(rule_low.progression_force_n, rule_high.progression_force_n);
}
