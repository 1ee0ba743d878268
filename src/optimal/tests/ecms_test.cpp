// ECMS on the NEDC beside the DP bound (optimal/ecms_tuning.h): the bisected constant factor
// balances the battery and stays above the bound; the adaptive factor keeps the battery within
// a band without tuning; the factor's behaviour (huge: charge, tiny: discharge); runs in two
// threads on one vehicle agree bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "cycle/drive_cycle.h"
#include "hybrid/simulation.h"
#include "optimal/compare.h"
#include "optimal/dp.h"
#include "optimal/ecms_tuning.h"
#include "optimal/replay.h"
#include "scenarios/fuel.h"
#include "scenarios/scenario.h"
#include "vehicle/vehicle.h"

namespace hevsim::optimal {
namespace {

namespace fs = std::filesystem;
const fs::path kData = HEVSIM_TEST_DATA_DIR;

const vehicle::VehicleSpec& spec() {
  static const auto s = vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  return s;
}
const cycle::DriveCycle& nedc() {
  static const auto c = cycle::load_cycle(kData / "cycles" / "nedc.csv");
  return c;
}
const cycle::DriveCycle& eudc() {
  static const auto c = cycle::load_cycle(kData / "cycles" / "eudc.csv");
  return c;
}
double warm() { return spec().engine->thermal.thermostat_temp_c; }

sim::RunSummary run(const vehicle::VehicleSpec& v, double soc_start = 0.6) {
  scenarios::FuelRunner r;
  r.spec = &v;
  return r.run(nedc(), soc_start, warm());
}

TEST(Ecms, AHugeFactorChargesTheBatteryAndATinyOneDrainsIt) {
  const auto huge = run(with_ecms(spec(), control::Equivalence::constant, 20.0));
  const auto tiny = run(with_ecms(spec(), control::Equivalence::constant, 0.01));
  EXPECT_GT(huge.soc_end, huge.soc_start + 0.1);
  EXPECT_LT(tiny.soc_end, tiny.soc_start - 0.1);
  EXPECT_GT(huge.fuel_g, 1.5 * tiny.fuel_g);
  // Both still drive the cycle.
  EXPECT_LT(huge.trace_error_max_kmh, 4.0);
  EXPECT_LT(tiny.trace_error_max_kmh, 4.0);
}

TEST(Ecms, TheBisectedFactorBalancesTheBatteryAndItsFigureLiesAboveTheBound) {
  const auto t = tune_equivalence(spec(), nedc(), 0.6, warm());
  ASSERT_TRUE(t.found);
  EXPECT_LE(std::abs(t.soc_end - t.soc_start), 0.005);
  EXPECT_LE(t.runs, 30);
  // The run with the factor found ends where the tuning says.
  const auto r = run(with_ecms(spec(), control::Equivalence::constant, t.s));
  EXPECT_DOUBLE_EQ(r.soc_end, t.soc_end);
  const auto f = corrected_figure(with_ecms(spec(), control::Equivalence::constant, t.s), nedc(), "ECMS tuned");
  const auto car = scenarios::build_hybrid(spec());
  SolveOptions o;
  o.threads = 2;
  // A coarser engine and SOC grid than the default (a quarter of the time): its bound lies a
  // little above the default's, so the check is no weaker.
  auto grid = load_grid(default_grid_file());
  grid.engine_speed_points = 60;
  grid.engine_torque_points = 25;
  grid.soc_step = 0.001;
  const auto bound = solve(*car, nedc(), 0.6, grid, o);
  EXPECT_GE(f.corrected_l_per_100km, bound.fuel_l_per_100km);
  EXPECT_GT(gap_percent(f.corrected_l_per_100km, bound.fuel_l_per_100km), 0.0);
}

TEST(Ecms, TheAdaptiveFactorKeepsTheBatteryWithinItsBandFromAnyStart) {
  const auto v = with_ecms(spec(), control::Equivalence::adaptive);
  for (const double soc : {0.5, 0.6, 0.7}) {
    const auto r = run(v, soc);
    // It pulls towards the target: from 0.6 it ends within 0.08, from either side it moves towards it.
    if (soc == 0.6) {
      EXPECT_LT(std::abs(r.soc_end - soc), 0.08) << r.soc_end;
    } else {
      EXPECT_LT(std::abs(r.soc_end - 0.6), std::abs(soc - 0.6) + 0.06) << soc << " -> " << r.soc_end;
      EXPECT_GT((r.soc_end - soc) * (0.6 - soc), 0.0) << soc << " -> " << r.soc_end;
    }
  }
}

TEST(Ecms, TwoThreadsOnOneVehicleGiveTheSameRunBitForBit) {
  const auto v = with_ecms(spec(), control::Equivalence::adaptive);
  const auto car = scenarios::build_hybrid(v);
  sim::RunOptions o;
  o.soc_start = 0.6;
  o.engine_temp_c = warm();
  o.record = false;
  sim::RunSummary a, b;
  std::thread t1([&] { a = hybrid::run_cycle(*car, nedc(), o).summary; });
  std::thread t2([&] { b = hybrid::run_cycle(*car, nedc(), o).summary; });
  t1.join();
  t2.join();
  const auto c = hybrid::run_cycle(*car, nedc(), o).summary;
  EXPECT_EQ(a.fuel_g, b.fuel_g);
  EXPECT_EQ(a.soc_end, b.soc_end);
  EXPECT_EQ(a.fuel_g, c.fuel_g);
  EXPECT_EQ(a.mode_shifts, c.mode_shifts);
}

// The DP's decisions through the forward model. The DP keeps the mode clutch in its state: a
// moving car in an electric mode (engine at rest) cannot shift between modes 1 and 2, whose
// synchronous point then lies at zero wheel speed, and the forward model's electric modes change
// only at rest; before, the DP went from mode 2 to electric 1 at the start of a deceleration and
// the replay regenerated in electric 2 instead. The replay's fuel is within 3 % of the DP's and
// reported corrected to the DP's end SOC at the DP's value of charge (not yet within 3 %: the
// forward model's engine stops and speed changes cost battery energy the DP does not see), and
// the replay ends below the DP's SOC, within 0.1. On the EUDC (the NEDC's highway part, a third
// of its length: the DP before made such shifts there too), so that it stays quick under the
// sanitizers.
TEST(Replay, TheDpKeepsItsModeClutchAndItsDecisionsBurnWithinThreePerCentOfItsFuelInTheForwardModel) {
  const auto car = scenarios::build_hybrid(spec());
  auto grid = load_grid(default_grid_file());
  grid.engine_speed_points = 60;
  grid.engine_torque_points = 25;
  grid.soc_step = 0.001;
  SolveOptions o;
  o.threads = 2;
  const auto dp = solve(*car, eudc(), 0.6, grid, o);
  using control::OperatingMode;
  auto clutch = [](OperatingMode m) { return m == OperatingMode::electric_1 || m == OperatingMode::hybrid_1 ? 1 : 2; };
  int electric_shifts_at_speed = 0;
  for (std::size_t k = 1; k < dp.trajectory.size(); ++k) {
    const auto& p = dp.trajectory[k];
    const bool electric = p.control.mode == OperatingMode::electric_1 || p.control.mode == OperatingMode::electric_2;
    if (electric && !p.stage.at_rest && clutch(p.control.mode) != clutch(dp.trajectory[k - 1].control.mode))
      ++electric_shifts_at_speed;
  }
  EXPECT_EQ(electric_shifts_at_speed, 0);
  const auto r = replay(spec(), eudc(), dp, warm());
  EXPECT_LT(std::abs(r.error_percent), 3.0) << r.fuel_g << " g against " << r.dp_fuel_g << " g";
  EXPECT_GT(r.soc_value_g, 0.0);
  EXPECT_GT(r.corrected_fuel_g, r.fuel_g);  // the replay ends below the DP's SOC
  EXPECT_EQ(r.engine_starts, r.dp_engine_starts);
  // The engine moving between the DP's set points does not push the car off the trace (the
  // replay carries the reaction of its acceleration through the coupled inertia at the wheels,
  // as the DP's plant has the car on the trace whatever the engine does).
  EXPECT_LT(r.trace_error_max_kmh, 1.3);
  // Corrected to the DP's end SOC, within the 3 % of the DP's fuel, with a margin: the
  // DP's plant charges the engine's speed changes, starts and stops their driveline kinetic
  // energy (the engine's speed bin in its state), so that it no longer time-shares two engine
  // speeds stage by stage, which the forward model pays in inertia, losses and the speed
  // control's transients.
  EXPECT_LT(r.corrected_error_percent, 2.0) << r.corrected_fuel_g << " g against " << r.dp_fuel_g << " g";
  EXPECT_LT(r.soc_end, r.dp_soc_end);
  EXPECT_GT(r.soc_end, r.dp_soc_end - 0.1);
}

}  // namespace
}  // namespace hevsim::optimal
