// The conventional car's run state: a snapshot resumes bit for bit, as the hybrid's does.
#include <gtest/gtest.h>

#include <filesystem>

#include "conventional/simulation.h"
#include "cycle/drive_cycle.h"
#include "driver/driver.h"
#include "testing/drive.h"
#include "vehicle/vehicle.h"

namespace {

using namespace hevsim;
const std::filesystem::path kData = HEVSIM_TEST_DATA_DIR;

// A snapshot in the NEDC's extra-urban part (clutch locked in a high gear, the regulated gear
// table's cursor and the engine's warm-up in use), restored into a simulation that started from
// another state and at another time, ends exactly where the uninterrupted run ends; without the
// restore that simulation ends elsewhere, so the comparison can fail.
TEST(ConventionalRunState, ASnapshotTakenMidCycleResumesBitForBit) {
  const auto car = conventional::ConventionalVehicle::build(
      vehicle::load_vehicle(kData / "vehicles" / "conventional-120kw" / "vehicle.toml"));
  const auto nedc = cycle::load_cycle(kData / "cycles" / "nedc.csv");
  const double dt = 0.01;
  const long steps = std::lround(nedc.duration_s() / dt), half = std::lround(900.0 / dt);

  conventional::ConventionalSimulation whole(*car, {0.6, 20.0, 0.0});
  whole.set_cycle(nedc);
  ASSERT_TRUE(whole.regulated());
  driver::Driver driver(car->driver_params, car->driver_feel(0.6));
  hevsim::testing::drive_trace(whole, driver, nedc, 0, half, dt);
  ASSERT_TRUE(whole.clutch_engaged());
  ASSERT_GE(whole.gear(), 4);
  const conventional::ConventionalRunState snapshot = whole.state();
  const driver::Driver driver_snapshot = driver;
  hevsim::testing::drive_trace(whole, driver, nedc, half, steps, dt);

  conventional::ConventionalSimulation resumed(*car, {0.6, 70.0, 0.0});
  driver::Driver resumed_driver = driver_snapshot;
  resumed.restore(snapshot);
  hevsim::testing::drive_trace(resumed, resumed_driver, nedc, half, steps, dt);
  EXPECT_EQ(resumed.totals().fuel_g, whole.totals().fuel_g);
  EXPECT_EQ(resumed.totals().distance_m, whole.totals().distance_m);
  EXPECT_EQ(resumed.totals().mode_shifts, whole.totals().mode_shifts);
  EXPECT_EQ(resumed.mode_time_s(), whole.mode_time_s());
  EXPECT_EQ(resumed.audit().to_json(), whole.audit().to_json());
  EXPECT_EQ(resumed.engine_temp_c(), whole.engine_temp_c());
  EXPECT_EQ(resumed.speed_m_s(), whole.speed_m_s());
  EXPECT_EQ(resumed.details_json(), whole.details_json());

  conventional::ConventionalSimulation other(*car, {0.6, 70.0, 0.0});
  driver::Driver other_driver = driver_snapshot;
  hevsim::testing::drive_trace(other, other_driver, nedc, half, steps, dt);
  EXPECT_NE(other.totals().fuel_g, whole.totals().fuel_g);
}

}  // namespace
