// Issue 18's take-off matrix: take-offs from rest at a held pedal, from the start SOCs around the
// electric-propulsion limit (0.45, its margin 0.47), below it (0.30) and in the middle of the
// window (0.60), on level road and up 4 %. Each is driven for 25 s and must show none of the
// transients the issue names: no start/stall loop (at most one engine start, no stop while the
// pedal is held), no roll-back, no traction reversal under the pedal, and a crank whose reaction
// the traction motor compensates wherever it has the torque to (at pedal 0.9 the electric drive
// of both machines is at the battery's 35 kW when the engine starts at 20 km/h: the generator
// then cranks, the motor reaches its peak torque, then the battery its limit again, and the
// traction falls 5.2 -> 4.0 kN for the crank's 0.12 s: the drive's limits, not a missing
// compensation; the band holds where neither binds).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include "hybrid/simulation.h"
#include "sim/run.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;

namespace {

const vehicle::VehicleSpec& spec() {
  static const auto s = vehicle::load_vehicle(fs::path(HEVSIM_TEST_DATA_DIR) / "vehicles" / "reference-hev" / "vehicle.toml");
  return s;
}

const hybrid::HybridVehicle& car() {
  static const auto c = hybrid::HybridVehicle::build(spec());
  return *c;
}

constexpr int kOff = 0, kCranking = 1, kRunning = 2;

struct Takeoff {
  int starts = 0, stops = 0;
  double min_speed_m_s = 0.0, speed_end_kmh = 0.0;
  double least_traction_moving_n = 1e300;  // under the pedal, once the car moves
  double worst_crank_step_n = 0.0;  // the crank's largest departure from the traction before it, the drive not at its limits
  double crank_band_n = 0.0;
  int crank_steps_checked = 0;
};

Takeoff take_off(double pedal, double soc, double grade) {
  hybrid::Simulation s(car(), {soc, 90.0, 0.0});
  const driver::DriverCommand cmd{pedal, 0.0, 0.0};
  constexpr double dt = 0.01;
  Takeoff t;
  int last_state = s.sample(0.0).engine_state;
  double before_crank_n = 0.0, last_traction_n = 0.0;
  bool cranking_at_speed = false;
  for (int i = 0; i < 2500; ++i) {
    s.step(cmd, grade, dt);
    const hybrid::Sample x = s.sample(0.0);
    if (x.engine_state == kCranking && last_state == kOff) {
      ++t.starts;
      // A crank at rest has nothing to compensate against: the brakes or the hill hold take it.
      cranking_at_speed = x.speed_kmh > 1.0;
      before_crank_n = last_traction_n;
      t.crank_band_n = std::max(0.10 * std::abs(before_crank_n), 150.0);
    }
    if (x.engine_state != kRunning && last_state == kRunning) ++t.stops;
    const bool at_limit = std::abs(x.traction_motor_torque_nm) >= 0.99 * car().plant.traction_motor_peak_torque_nm ||
                          x.battery_power_w >= 0.99 * car().battery.params().max_discharge_power_w;
    if (x.engine_state == kCranking && cranking_at_speed && !at_limit) ++t.crank_steps_checked;
    if (x.engine_state == kCranking && cranking_at_speed && !at_limit)
      t.worst_crank_step_n = std::max(t.worst_crank_step_n, std::abs(x.traction_force_n - before_crank_n));
    if (x.speed_kmh > 0.5) t.least_traction_moving_n = std::min(t.least_traction_moving_n, x.traction_force_n);
    t.min_speed_m_s = std::min(t.min_speed_m_s, x.speed_kmh / 3.6);
    last_state = x.engine_state;
    last_traction_n = x.traction_force_n;
    t.speed_end_kmh = x.speed_kmh;
  }
  return t;
}

}  // namespace

class TakeoffMatrix : public ::testing::TestWithParam<std::tuple<double, double, double>> {};

TEST_P(TakeoffMatrix, OneStartNoStallNoRollbackNoReversalAndACompensatedCrank) {
  const auto [pedal, soc, grade] = GetParam();
  const Takeoff t = take_off(pedal, soc, grade);
  std::printf("pedal %.1f SOC %.2f grade %.0f %%: starts %d stops %d, 25 s %.1f km/h, least traction moving %.0f N, "
              "crank step %.0f N (band %.0f)\n",
              pedal, soc, 100 * grade, t.starts, t.stops, t.speed_end_kmh, t.least_traction_moving_n, t.worst_crank_step_n,
              t.crank_band_n);
  EXPECT_LE(t.starts, 1);
  EXPECT_EQ(t.stops, 0);
  EXPECT_GE(t.min_speed_m_s, -sim::max_rollback_m_s);
  // Every one of these pedals moves off. Up 4 % pedal 0.4's electric drive (about 900 N at the
  // wheels against some 870 N of road load) creeps at 4 km/h from SOC 0.47 and 0.60: the engine
  // starts on speed and SOC, not on the acceleration the driver gets.
  EXPECT_GT(t.speed_end_kmh, pedal < 0.5 && grade > 0.0 ? 2.0 : 20.0);
  EXPECT_GT(t.least_traction_moving_n, 0.0);
  EXPECT_LE(t.worst_crank_step_n, t.crank_band_n);
  // Pedal 0.6 from SOC 0.47 and 0.60 starts the engine at speed with the drive inside its limits:
  // there the band is what is checked (below SOC 0.47 the engine starts at rest).
  if (pedal == 0.6 && soc >= 0.47) {
    EXPECT_GT(t.crank_steps_checked, 5);
  }
}

INSTANTIATE_TEST_SUITE_P(PedalsSocsGrades, TakeoffMatrix,
                         ::testing::Combine(::testing::Values(0.4, 0.6, 0.9), ::testing::Values(0.30, 0.45, 0.47, 0.60),
                                            ::testing::Values(0.0, 0.04)));
