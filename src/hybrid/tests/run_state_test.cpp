// A vehicle is data, a run is state: a run's state copied mid-cycle and restored resumes the
// run bit for bit, and one vehicle serves several runs at once.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>
#include <vector>

#include "cycle/drive_cycle.h"
#include "driver/driver.h"
#include "hybrid/simulation.h"
#include "testing/drive.h"
#include "vehicle/vehicle.h"

namespace fs = std::filesystem;
using namespace hevsim;

namespace {

const fs::path kData = HEVSIM_TEST_DATA_DIR;

// What a run's end shows: every total, the audit's terms and the last step's sample.
struct RunEnd {
  sim::RunTotals totals;
  sim::EnergyAudit audit;
  double soc, engine_temp_c, speed_m_s;
  std::vector<std::pair<std::string, double>> mode_time_s;
  hybrid::Sample last;
};

void expect_same(const RunEnd& a, const RunEnd& b) {
  EXPECT_EQ(a.totals.time_s, b.totals.time_s);
  EXPECT_EQ(a.totals.fuel_g, b.totals.fuel_g);
  EXPECT_EQ(a.totals.distance_m, b.totals.distance_m);
  EXPECT_EQ(a.mode_time_s, b.mode_time_s);
  EXPECT_EQ(a.totals.engine_starts, b.totals.engine_starts);
  EXPECT_EQ(a.totals.mode_shifts, b.totals.mode_shifts);
  EXPECT_EQ(a.totals.battery_limited_steps, b.totals.battery_limited_steps);
  EXPECT_EQ(a.audit.to_json(), b.audit.to_json());
  EXPECT_EQ(a.soc, b.soc);
  EXPECT_EQ(a.engine_temp_c, b.engine_temp_c);
  EXPECT_EQ(a.speed_m_s, b.speed_m_s);
  EXPECT_EQ(a.last.engine_speed_rpm, b.last.engine_speed_rpm);
  EXPECT_EQ(a.last.generator_torque_nm, b.last.generator_torque_nm);
  EXPECT_EQ(a.last.battery_power_w, b.last.battery_power_w);
}

// Drives the trace from step `from` to its end, as run_cycle does.
RunEnd drive(hybrid::Simulation& sim, driver::Driver& driver, const cycle::DriveCycle& trace, long from, long to,
             double dt) {
  hevsim::testing::drive_trace(sim, driver, trace, from, to, dt);
  return {sim.totals(), sim.audit(), sim.soc(), sim.engine_temp_c(), sim.speed_m_s(), sim.mode_time_s(), sim.sample(0.0)};
}

}  // namespace

// A snapshot in the NEDC's extra-urban part (engine running, warming up, PI and split memory in
// use), restored into a simulation that started from another state, ends exactly where the
// uninterrupted run ends. Without the restore that simulation ends elsewhere: the comparison
// can fail.
TEST(RunState, ASnapshotTakenMidCycleResumesBitForBit) {
  const auto spec = vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  const auto car = hybrid::HybridVehicle::build(spec);
  const auto nedc = cycle::load_cycle(kData / "cycles" / "nedc.csv");
  const double dt = sim::default_step_s;
  const long steps = std::lround(nedc.duration_s() / dt), half = std::lround(900.0 / dt);

  hybrid::Simulation whole(*car, {0.6, 20.0, 0.0});
  driver::Driver driver(car->driver_params, car->driver_feel(0.6));
  drive(whole, driver, nedc, 0, half, dt);
  ASSERT_EQ(whole.control_outputs().engine_state, control::EngineState::running);
  const hybrid::HybridRunState snapshot = whole.state();
  const driver::Driver driver_snapshot = driver;
  const RunEnd uninterrupted = drive(whole, driver, nedc, half, steps, dt);

  hybrid::Simulation resumed(*car, {0.45, 60.0, 0.0});
  driver::Driver resumed_driver = driver_snapshot;
  hybrid::Simulation other(*car, {0.45, 60.0, 0.0});
  driver::Driver other_driver = driver_snapshot;
  resumed.restore(snapshot);
  expect_same(drive(resumed, resumed_driver, nedc, half, steps, dt), uninterrupted);

  const RunEnd not_restored = drive(other, other_driver, nedc, half, steps, dt);
  EXPECT_NE(not_restored.totals.fuel_g, uninterrupted.totals.fuel_g);
  EXPECT_NE(not_restored.soc, uninterrupted.soc);
}

// One built vehicle, read only, shared by runs in four threads at once: each gives the result
// of the same run alone.
TEST(RunState, OneVehicleServesRunsInSeveralThreadsAtOnce) {
  const auto spec = vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  const std::shared_ptr<const hybrid::HybridVehicle> car = hybrid::HybridVehicle::build(spec);
  const auto cycle = cycle::load_cycle(kData / "cycles" / "ftp75.csv");
  const double socs[] = {0.45, 0.55, 0.6, 0.7};
  sim::RunOptions o;
  o.record = false;
  std::vector<sim::RunSummary> alone, together(4);
  for (double soc : socs) {
    o.soc_start = soc;
    alone.push_back(run_cycle(*car, cycle, o).summary);
  }
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < 4; ++i)
    threads.emplace_back([&, i] {
      sim::RunOptions oi = o;
      oi.soc_start = socs[i];
      together[i] = run_cycle(*car, cycle, oi).summary;
    });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(together[i].fuel_g, alone[i].fuel_g) << socs[i];
    EXPECT_EQ(together[i].soc_end, alone[i].soc_end) << socs[i];
    EXPECT_EQ(together[i].to_json(), alone[i].to_json()) << socs[i];
  }
  EXPECT_NE(alone[0].fuel_g, alone[3].fuel_g);  // the start SOC matters: the runs differ
}
