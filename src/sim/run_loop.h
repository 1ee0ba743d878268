#pragma once
// The one run loop of every scenario: a stepper and an observer, as Boost.Odeint's
// integrate_n_steps(stepper, system, x, t0, dt, n, observer).
//
//   run_loop(sim, target, observer, plan)
//
// steps `sim` (hybrid::Simulation or conventional::ConventionalSimulation: anything with
// step(command, grade, dt) and speed_m_s()) at the plan's fixed step. Per step k:
//   1. the target gives the road input of the step: `RoadInput target(const Sim&, const StepTime&)`,
//      the driver's pedals and the road's grade. A drive cycle's target is the driver model on
//      the speed trace; a performance test's is a pedal programme (full pedal from rest, the
//      driver holding a speed, kickdown);
//   2. sim.step(input.command, input.grade, h);
//   3. the observer sees the step: `LoopControl observer(const Sim&, const StepTime&)` records
//      what its scenario wants (a time series, a summary, a window for a sustained state) and
//      returns LoopControl::stop to end the run there (a stop condition such as "reached
//      100 km/h"), LoopControl::proceed otherwise.
// Target and observer are template parameters (lambdas or small structs), so they are inlined:
// no virtual call and no allocation is added to the step (a recording observer reserves its
// samples before the run). The loop does no I/O.
//
// The step length is the plan's dt, except that a plan with a duration cuts its last step at
// the duration (a drive cycle ends on its last trace second). The start time of step k is
// k x dt (not a running sum, so that long runs carry no rounding drift).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "driver/driver.h"

namespace hevsim::sim {

// The road input of one step: the driver's pedals and the grade under the car.
struct RoadInput {
  driver::DriverCommand command;
  double grade = 0.0;  // rise over run
};

// Where a step lies in its run: its index, its start time from the loop's start and its length.
struct StepTime {
  long k = 0;
  double t_s = 0.0, h_s = 0.0;
  double end_s() const { return t_s + h_s; }
};

enum class LoopControl { proceed, stop };

// Before the driver's step: the driver hears whether the car's engine runs (a car whose control
// unit reports its fuelling; the driver of another hears nothing).
template <class Sim>
void let_driver_hear(driver::Driver& driver, const Sim& car) {
  if constexpr (requires { car.control_outputs().fuel_on; }) driver.hear_engine(car.control_outputs().fuel_on);
}

// How long a run lasts: at most `steps` steps of `dt_s`, the last one cut at `duration_s`.
struct StepPlan {
  long steps = 0;
  double dt_s = 0.0;
  double duration_s = std::numeric_limits<double>::infinity();

  // Steps of dt that cover `duration_s` (a partial step counts as one), every step a full dt.
  static StepPlan covering(double duration_s, double dt_s) {
    return {static_cast<long>(std::ceil(duration_s / dt_s - 1e-9)), dt_s, std::numeric_limits<double>::infinity()};
  }
  // Steps of dt over exactly `duration_s`: the last step ends at the duration.
  static StepPlan exactly(double duration_s, double dt_s) {
    return {static_cast<long>(std::ceil(duration_s / dt_s - 1e-9)), dt_s, duration_s};
  }
};

// Runs the plan's steps until the observer stops it; returns the number of steps taken.
template <class Sim, class Target, class Observer>
long run_loop(Sim& sim, Target&& target, Observer&& observer, const StepPlan& plan) {
  for (long k = 0; k < plan.steps; ++k) {
    const double t = static_cast<double>(k) * plan.dt_s;
    const StepTime st{k, t, std::min(plan.dt_s, plan.duration_s - t)};
    const RoadInput in = target(std::as_const(sim), st);
    sim.step(in.command, in.grade, st.h_s);
    if (observer(std::as_const(sim), st) == LoopControl::stop) return k + 1;
  }
  return plan.steps;
}

}  // namespace hevsim::sim
