#pragma once
// Test support: drives a simulation along a speed trace from step `from` to step `to`, as the
// cycle loop does (the driver's feedback on the trace at the step's end, its feed-forward from
// ahead), so that a test can stop, snapshot and resume a run.
#include <cmath>

#include "cycle/drive_cycle.h"
#include "driver/driver.h"
#include "sim/run_loop.h"

namespace hevsim::testing {

template <class Sim>
void drive_trace(Sim& sim, driver::Driver& driver, const cycle::DriveCycle& trace, long from, long to, double dt) {
  cycle::TraceLookup lookup(trace);
  const double look = sim.vehicle().driver_params.look_ahead_s;
  for (long k = from; k < to; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double target = lookup.speed_at(t + dt);
    const auto ahead = lookup.point_at(t + look);
    sim::let_driver_hear(driver, sim);
    sim.step(driver.step(target, ahead.speed_m_s, ahead.accel_m_s2, sim.speed_m_s(), ahead.grade, dt),
             lookup.grade_at(t), dt);
  }
}

}  // namespace hevsim::testing
