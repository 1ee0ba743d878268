#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hybrid/control/calibration.h"
#include "hybrid/control/control_unit.h"
#include "hybrid/control/speed_controller.h"
#include "hybrid/control/variogram.h"
#include "io/error.h"
#include "hybrid/vehicle.h"
#include "testing/test_files.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;
using hevsim::testing::error_of;

namespace {

const fs::path kVehicle = fs::path(HEVSIM_TEST_DATA_DIR) / "vehicles" / "reference-hev" / "vehicle.toml";

std::unique_ptr<hybrid::HybridVehicle> reference() {
  return hybrid::HybridVehicle::build(vehicle::load_vehicle(kVehicle));
}

// A steady hybrid state in a transmission mode at a vehicle speed, engine on its set point.
control::ControlInputs steady_inputs(const hybrid::HybridVehicle& v, int mode, double speed_kmh, double engine_rpm,
                                     double pedal, double soc) {
  control::ControlInputs in;
  const double w = speed_kmh / 3.6 / v.body().wheel_radius_m;
  const double we = engine_rpm * 2.0 * M_PI / 60.0;
  const auto& k = v.plant.hybrid[static_cast<std::size_t>(mode)];
  in.pedal = pedal;
  in.wheel_rad_s = w;
  in.engine_rad_s = we;
  in.generator_rad_s = k.speed(control::generator, w, we);
  in.traction_motor_rad_s = k.speed(control::traction_motor, w, we);
  in.soc = soc;
  in.battery_max_discharge_w = 35000;
  in.battery_max_charge_w = -35000;
  in.auxiliary_power_w = 0.0;
  in.brake_max_torque_nm = 6000;
  in.transmission_mode = mode;
  in.engine_held = false;
  return in;
}

}  // namespace

TEST(Variogram, CruisingLinesMeetTheLockupLineWhereTheyLevelTheCar) {
  auto v = reference();
  const auto& vg = v->variogram;
  ASSERT_GE(vg.level_out().size(), 4u);  // 0.2 ... 0.6 level the reference car within the grid
  for (const auto& p : vg.level_out()) {
    // On the lock-up line ...
    EXPECT_NEAR(vg.engine_speed_rad_s(p.pedal, p.wheel_rad_s), p.wheel_rad_s / v->plant.itot_lockup, 1e-6 * p.engine_rad_s)
        << "pedal " << p.pedal;
    // ... where the pedal's engine torque through mode 3 equals the level road load.
    const double torque = std::min(v->calibration.pedal_peak_torque_fraction(p.pedal) * v->plant.engine_peak_torque_nm,
                                   v->plant.engine_full_load_nm(p.engine_rad_s));
    const double force = v->plant.hybrid[2].per_wheel[control::engine] * torque / v->plant.wheel_radius_m;
    EXPECT_NEAR(force, v->plant.road_load_force_n(p.wheel_rad_s * v->plant.wheel_radius_m), 1.0) << "pedal " << p.pedal;
  }
  // The thesis: lock-up from about 60 km/h for the 0.2 pedal.
  EXPECT_NEAR(vg.level_out().front().wheel_rad_s * v->plant.wheel_radius_m * 3.6, 60.0, 5.0);
}

TEST(Variogram, LinesRiseWithPedalAndStayWithinTheEngineSpeedRange) {
  auto v = reference();
  const auto& lines = v->variogram.lines();
  for (std::size_t j = 0; j < lines.y().size(); ++j) {
    for (std::size_t i = 0; i + 1 < lines.x().size(); ++i) {
      const double lo = lines.value(i, j), hi = lines.value(i + 1, j);
      EXPECT_GE(lo, v->plant.engine_idle_rad_s - 1e-9);
      EXPECT_LE(lo, v->plant.engine_max_rad_s + 1e-9);
      if (lines.x()[i + 1] <= 1.0) {
        EXPECT_GE(hi, lo - 1e-9) << "pedal " << lines.x()[i + 1] << " at wheel " << lines.y()[j];
      }
    }
  }
}

TEST(Variogram, MaximumPerformanceLineRespectsTheGeneratorsContinuousPowerInMode1) {
  auto v = reference();
  const auto& p = v->plant;
  for (double kmh : {0.0, 20.0, 40.0, 60.0, 80.0}) {
    const double w = kmh / 3.6 / p.wheel_radius_m;
    const double we = v->variogram.engine_speed_rad_s(1.1, w);
    const double share = 1.0 - (w / we) / p.itot_shift_1_2;  // generator's share of the engine power in mode 1
    if (we > p.engine_idle_rad_s + 1.0) {
      EXPECT_LE(p.engine_full_load_nm(we) * we * share, p.generator_continuous_power_w * 1.02) << kmh << " km/h";
    }
  }
  // Above the 1-2 shift the line holds the speed of maximum power (mode 2).
  const double w_fast = 150.0 / 3.6 / p.wheel_radius_m;
  EXPECT_NEAR(v->variogram.engine_speed_rad_s(1.1, w_fast), p.engine_max_power_rad_s, 1e-6);
  // The 1-2 shift on the maximum-performance line falls just above 100 km/h (thesis 5.1.2).
  double shift_kmh = 0;
  for (double kmh = 60; kmh < 140; kmh += 0.5) {
    const double w = kmh / 3.6 / p.wheel_radius_m;
    if (w / v->variogram.engine_speed_rad_s(1.1, w) >= p.itot_shift_1_2) {
      shift_kmh = kmh;
      break;
    }
  }
  EXPECT_GT(shift_kmh, 100.0);
  EXPECT_LT(shift_kmh, 115.0);
}

// One run of the control unit: its state and the machine maps with the run's lookup memory.
struct EcuRun {
  explicit EcuRun(const hybrid::HybridVehicle& vehicle) : v(vehicle) {}
  const hybrid::HybridVehicle& v;
  components::Machine::Lookup generator_lookup, traction_motor_lookup;
  hybrid::ComponentMaps maps{v.generator, generator_lookup, v.traction_motor, traction_motor_lookup};
  control::ControlState state;
  void reset(bool engine_running, int mode) { state = v.control_unit().initial_state(engine_running, mode); }
  control::ControlOutputs step(const control::ControlInputs& in, double dt_s) {
    return v.control_unit().step(state, maps, in, dt_s);
  }
};

TEST(ControlUnit, NoElectricPropulsionBelowTheSocLimit) {
  auto v = reference();
  EcuRun cu(*v);
  cu.reset(false, 1);
  control::ControlInputs in;
  in.pedal = 0.3;
  in.soc = v->calibration.electric.soc_min - 0.01;
  in.battery_max_discharge_w = 35000;
  in.battery_max_charge_w = -35000;
  in.brake_max_torque_nm = 6000;
  in.engine_held = true;
  const auto out = cu.step(in, 0.01);
  EXPECT_EQ(out.engine_state, control::EngineState::cranking);  // the engine starts at once
  EXPECT_EQ(out.wanted_transmission_mode, 0);                   // and the car takes off in mode 1
  // Above the limit the same pedal drives electrically.
  cu.reset(false, 1);
  in.soc = v->calibration.electric.soc_min + 0.1;
  in.transmission_mode = 1;  // a take-off pedal of 0.3 drives in electric mode 2
  const auto ev = cu.step(in, 0.01);
  EXPECT_EQ(ev.wanted_transmission_mode, 1);
  EXPECT_EQ(ev.engine_state, control::EngineState::off);
  // The machines drive the wheels (the generator beside the motor, fig. 4.7; at rest the least
  // electric power gives the generator all of it).
  const auto& k = v->plant.electric[1];
  EXPECT_GT(k.per_wheel[control::generator] * ev.generator_torque_nm +
                k.per_wheel[control::traction_motor] * ev.traction_motor_torque_nm,
            0.0);
}

// Full pedal at rest latches maximum performance. Electric mode 1 with both machines asks more
// at the wheels than hybrid mode 1 can give (the generator, holding the engine speed, reacts only
// the engine's torque), so the take-off is electric and the engine stays off; with the motor alone
// (generator_max_torque_nm = 0) the electric drive asks less, and full pedal starts the engine at once.
TEST(ControlUnit, FullPedalFromStandstillLatchesMaximumPerformanceAndStartsTheEngineWhereHybridGivesMore) {
  for (const double generator_cap_nm : {140.0, 0.0}) {
    auto v = hybrid::HybridVehicle::build(vehicle::load_vehicle(
        kVehicle, {{vehicle::role_file(kVehicle, "control"), "electric_propulsion.generator_max_torque_nm",
                    generator_cap_nm, std::nullopt}}));
    EcuRun cu(*v);
    cu.reset(false, 1);
    control::ControlInputs in;
    in.pedal = 1.0;
    in.soc = 0.8;
    in.battery_max_discharge_w = 35000;
    in.battery_max_charge_w = -35000;
    in.brake_max_torque_nm = 6000;
    in.engine_held = true;
    const auto out = cu.step(in, 0.01);
    EXPECT_TRUE(out.max_performance);
    EXPECT_DOUBLE_EQ(out.effective_pedal, 1.1);
    EXPECT_EQ(out.engine_state, generator_cap_nm > 0.0 ? control::EngineState::off : control::EngineState::cranking)
        << "generator cap " << generator_cap_nm;
    EXPECT_EQ(out.wanted_transmission_mode, 0);  // electric mode 1 at a take-off pedal above 0.5
  }
}

TEST(ControlUnit, TorqueCompensationKeepsTheWheelTorqueWhenTheChargePowerSteps) {
  // Hybrid mode 1 at 40 km/h and mode 2 at 70 km/h, engine on its set point: step the SOC
  // from a neutral SOCogram point to a charging one and compare the wheel torque that the
  // three torques give (by virtual power, with the engine-speed balance held).
  auto v = reference();
  for (const auto& [mode, kmh] : {std::pair{0, 40.0}, std::pair{1, 70.0}}) {
    EcuRun cu(*v);
    const double pedal = 0.4;
    const double w = kmh / 3.6 / v->body().wheel_radius_m;
    const double rpm = v->variogram.engine_speed_rad_s(pedal, w) * 60.0 / (2.0 * M_PI);
    auto wheel_torque = [&](double soc) {
      cu.reset(true, mode);
      auto in = steady_inputs(*v, mode, kmh, rpm, pedal, soc);
      control::ControlOutputs out;
      for (int i = 0; i < 3; ++i) out = cu.step(in, 0.01);  // settle the measured generator power
      const auto& k = v->plant.hybrid[static_cast<std::size_t>(mode)];
      return std::pair{k.per_wheel[0] * out.engine_torque_nm + k.per_wheel[1] * out.generator_torque_nm +
                           k.per_wheel[2] * out.traction_motor_torque_nm,
                       out};
    };
    // SOC where this pedal's SOCogram power is about zero, and one well below it.
    const auto [neutral, out0] = wheel_torque(0.6);
    const auto [charging, out1] = wheel_torque(0.3);
    ASSERT_LT(out1.battery_power_set_w, out0.battery_power_set_w - 3000.0) << "mode " << mode;
    EXPECT_GT(out1.compensation_torque_nm, 5.0) << "mode " << mode;
    EXPECT_NEAR(charging, neutral, 0.01 * std::abs(neutral)) << "mode " << mode;
  }
}

TEST(EngineSpeedController, BackCalculationStopsWindUp) {
  const control::EngineSpeedController pi({2.0, 6.0});
  control::SpeedControllerState s;
  for (int i = 0; i < 1000; ++i) {
    pi.step(s, 100.0, 0.0, 0.01);
    pi.saturated(s, 50.0);  // the machines can only give 50 N m
  }
  // The integral stays where the saturated torque puts it instead of growing to 1000 rad.
  EXPECT_NEAR(2.0 * 100.0 + 6.0 * s.integral_rad, 50.0, 1e-9);
  const double u = pi.step(s, 0.0, 0.0, 0.01);  // set point reached: the output falls at once
  EXPECT_LT(u, 50.0);
}

TEST(ControlCalibration, BadFilesAreRefusedWithTheirPlace) {
  const fs::path dir = hevsim::testing::temp_dir();
  const fs::path src = kVehicle.parent_path();
  for (const auto& f : fs::directory_iterator(src)) fs::copy_file(f.path(), dir / f.path().filename(), fs::copy_options::overwrite_existing);
  auto text = [](const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string good = text(dir / "control.toml");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    std::ofstream(dir / "control.toml") << s;
    return error_of([&] { control::load_control_calibration(dir / "control.toml"); });
  };
  EXPECT_NE(with("soc_min = 0.45", "soc_min = 1.45").find("electric_propulsion.soc_min: expected a number in [0, 1]"),
            std::string::npos);
  EXPECT_NE(with("[mode_control]\n", "[mode_control]\nlockup_stedy_time_s = 3.0\n").find("mode_control.lockup_stedy_time_s: unknown key"),
            std::string::npos);
  EXPECT_NE(with("mode_1 = \"socogram_mode_1.csv\"", "mode_1 = \"missing.csv\"").find("socogram.mode_1: expected the name of an existing file"),
            std::string::npos);
  std::ofstream(dir / "bad_socogram.csv") << "soc/pedal,0,1\n0,1,2\n1.5,3,4\n";
  EXPECT_NE(with("mode_1 = \"socogram_mode_1.csv\"", "mode_1 = \"bad_socogram.csv\"").find("expected SOC values in [0, 1]"),
            std::string::npos);
}

// The thesis' chart of the mode-2 SOCogram (its appendix C) is missing: the shipped one
// (socogram_mode_2.csv) is mode 1's with each charging cell asking the same share of the
// engine's available power as in mode 1 (the charge control's limit, thesis 4.4.5: the engine
// supplies the charging power until it reaches its full-load torque). That power is the
// full-load power at the variogram's engine speed, averaged over every pedal line and 0.1 km/h
// of the grid inside each mode's Itot range; the discharging cells (the battery's assist, the
// same battery in both modes) are mode 1's. A mode-2 file that is a copy of mode 1's fails.
TEST(Socogram, Mode2ChargesInProportionToTheEnginesAvailablePower) {
  auto v = reference();
  const auto& p = v->plant;
  const auto& vg = v->variogram;
  double power[2] = {0.0, 0.0};
  int points[2] = {0, 0};
  const double dw = 0.1 / 3.6 / p.wheel_radius_m;
  const int n = static_cast<int>(std::lround(v->calibration.variogram.grid_max_speed_m_s / p.wheel_radius_m / dw));
  for (double pedal : vg.lines().x())
    for (int i = 1; i <= n; ++i) {
      const double w = i * dw, we = vg.engine_speed_rad_s(pedal, w), itot = w / we;
      const int m = itot < p.itot_shift_1_2 ? 0 : itot < p.itot_lockup ? 1 : -1;
      if (m < 0) continue;
      power[m] += p.engine_full_load_nm(we) * we;
      ++points[m];
    }
  ASSERT_GT(points[0], 1000);
  ASSERT_GT(points[1], 1000);
  const double ratio = (power[1] / points[1]) / (power[0] / points[0]);
  EXPECT_NEAR(ratio, 1.43, 0.02);  // 75.0 kW against 52.5 kW
  const auto& mode_1 = v->calibration.socogram.power_w[0];
  const auto& mode_2 = v->calibration.socogram.power_w[1];
  ASSERT_EQ(mode_1.x(), mode_2.x());
  ASSERT_EQ(mode_1.y(), mode_2.y());
  int charging = 0;
  for (std::size_t i = 0; i < mode_1.x().size(); ++i)
    for (std::size_t j = 0; j < mode_1.y().size(); ++j) {
      SCOPED_TRACE("pedal " + std::to_string(mode_1.x()[i]) + ", SOC " + std::to_string(mode_1.y()[j]));
      const double p1 = mode_1.value(i, j), p2 = mode_2.value(i, j);
      if (p1 < 0.0) {
        ++charging;
        EXPECT_NEAR(p2 / p1, ratio, 0.015 * ratio);
      } else {
        EXPECT_EQ(p2, p1);
      }
    }
  EXPECT_GT(charging, 30);
  // The control unit charges by the mode-2 chart in mode 2 (and by mode 1's in mode 1).
  for (int mode : {0, 1}) {
    EcuRun cu(*v);
    cu.reset(true, mode);
    const double kmh = mode == 0 ? 40.0 : 70.0, pedal = 0.3, soc = 0.3;
    const double rpm = vg.engine_speed_rad_s(pedal, kmh / 3.6 / p.wheel_radius_m) * 60.0 / (2.0 * M_PI);
    const auto out = cu.step(steady_inputs(*v, mode, kmh, rpm, pedal, soc), 0.01);
    EXPECT_DOUBLE_EQ(out.battery_power_set_w, v->calibration.socogram.power_w[mode](pedal, soc)) << "mode " << mode;
  }
  const double p1 = mode_1(0.3, 0.3), p2 = mode_2(0.3, 0.3);
  EXPECT_LT(p2, p1 - 2000.0);  // -9285 W against -6500 W
}
