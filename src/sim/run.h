#pragma once
// What every architecture's run shares: the step range, the initial state, the run options,
// the running totals and the summary, the checks that refuse a run that is not a result, and
// the cycle loop (driver on a speed trace, trace following, summary, time series) that the
// hybrid (hybrid/simulation.h) and the conventional car (conventional/simulation.h) both run
// through sim/run_loop.h.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cycle/drive_cycle.h"
#include "driver/driver.h"
#include "numerics/units.h"
#include "sim/drivability.h"
#include "sim/energy_audit.h"
#include "sim/run_loop.h"
#include "sim/time_series.h"
#include "transmission/transmission.h"

namespace hevsim::sim {

// Default fixed step; the convergence study (sim tests) shows fuel and SOC change within
// 0.2 % of a run at a ten times smaller step.
inline constexpr double default_step_s = 0.01;
// The steps in which the model is valid (README "Step size"; measured on the NEDC: energy
// residual and fuel against the step). Every run refuses a step outside them.
inline constexpr double min_step_s = 0.001;
inline constexpr double max_step_s = 0.02;
// A run whose energy audit does not close to this share of the turnover is an error, not a
// result. Measured (largest over the eight shipped cycles): the reference hybrid 4e-14, at
// 2000 kg 3e-14, with one battery string 3e-14 (at 2000 kg too), --lift-limits 1.4e-11, one
// string lifted 1.8e-10; the conventional cars 5e-9.
inline constexpr double max_audit_residual = 1e-4;

struct InitialState {
  double soc = 0.6;
  double engine_temp_c = 20.0;
  double speed_m_s = 0.0;  // > 0 starts rolling in hybrid mode 2 with the engine running
};

// Running totals of a simulation (the part of a run summary the step loop keeps, alike for
// every architecture; the time per operating mode is the architecture's own).
struct RunTotals {
  double time_s = 0, distance_m = 0, fuel_g = 0;
  int engine_starts = 0, mode_shifts = 0, battery_limited_steps = 0;
  double max_shift_slip_relative = 0, max_shift_slip_rad_s = 0;  // at engagement
  // The longest time the hill hold kept the car at rest against full pedal, and when it ended
  // (a take-off the powertrain cannot make; zero for a car without a hill hold).
  double takeoff_stall_s = 0, takeoff_stall_at_s = 0;
  EnergyAudit audit;
};

struct RunOptions {
  double dt_s = default_step_s;
  double soc_start = 0.6;
  double engine_temp_c = 20.0;
  int repeat = 1;                   // run the cycle this many times back to back (multicycle)
  bool record = true;
  double record_interval_s = 0.1;
  double trace_tolerance_kmh = 2.0;  // |speed - trace| beyond this counts as a missed second
  // A run whose car rolled back or could not take off is an error (check_rollback,
  // check_takeoff); a caller that studies the take-off reads them from the summary instead.
  bool refuse_failed_takeoff = true;
};

struct RepetitionSummary {
  double fuel_g = 0, distance_m = 0, soc_start = 0, soc_end = 0, fuel_l_per_100km = 0, engine_temp_end_c = 0;
};

struct RunSummary {
  std::string vehicle, cycle;
  double dt_s = 0, mass_kg = 0;
  double duration_s = 0, distance_m = 0, cycle_distance_m = 0;
  double fuel_g = 0, fuel_l = 0, fuel_l_per_100km = 0, co2_g_per_km = 0;
  double soc_start = 0, soc_end = 0, battery_energy_change_kj = 0;
  double engine_temp_start_c = 0, engine_temp_end_c = 0;
  double trace_error_max_kmh = 0, trace_error_rms_kmh = 0;
  double missed_s = 0;                                        // time outside the tolerance band
  std::vector<std::pair<double, double>> missed_intervals_s;  // [from, to) of the trace
  // Time in each operating mode of the architecture, in its order (hybrid: the control unit's
  // modes electric_1 .. lockup; conventional car: gear_1 .. gear_N with the clutch locked, then
  // clutch_open).
  std::vector<std::pair<std::string, double>> mode_time_s;
  int engine_starts = 0, mode_shifts = 0;
  double max_shift_slip_relative = 0, max_shift_slip_rad_s = 0;  // at clutch engagement
  int battery_limited_steps = 0;
  double min_speed_m_s = 0, min_speed_at_s = 0;        // rolling back when negative
  double takeoff_stall_s = 0, takeoff_stall_at_s = 0;  // RunTotals
  EnergyAudit audit;
  DrivabilityFigures drivability;
  std::vector<RepetitionSummary> repetitions;
  nlohmann::json details;  // architecture-specific figures (conventional car: gears, clutch); null for the hybrid
  nlohmann::json to_json() const;
};

// A run's summary and its time series (the architecture's own columns).
struct RunResult {
  RunSummary summary;
  TimeSeries series;
};

// The time-series columns every vehicle's simulation fills alike: time, the trace, the
// pedals, and the wheel torque and brake of the last transmission step (the wheel torque
// is the one that accelerates the car against its road load, drag and brake).
struct DrivelineReading {
  const RunTotals& totals;
  double target_speed_m_s, speed_m_s, acceleration_m_s2, grade;
  const driver::DriverCommand& command;
  const transmission::Transmission& transmission;
  const transmission::StepResult& step;
  const transmission::MemberVector& applied_nm;
  Eigen::Index wheels;
  double wheel_radius_m;
};
DrivelineSample driveline_sample(const DrivelineReading& d);
// The powertrain's torque on the wheels in the last transmission step (what accelerates the car
// against its road load, drag and brake): the time series' wheel_torque_nm.
inline double wheel_drive_torque_nm(const transmission::Transmission& tx, const transmission::StepResult& step,
                                    const transmission::MemberVector& applied_nm, Eigen::Index wheels) {
  return tx.inertia_kgm2()(wheels) * step.acceleration_rad_s2(wheels) - applied_nm(wheels) - step.wheel_brake_nm -
         step.drag_nm(wheels);
}
// The drivability meter's reading of the same: speed, acceleration, traction force, pedals (the
// architecture adds the rest). Inline: the meter reads it every step, and inlined the
// DrivelineReading is not built.
inline DrivabilityReading driveline_drivability(const DrivelineReading& d) {
  DrivabilityReading r;
  r.speed_m_s = d.speed_m_s;
  r.acceleration_m_s2 = d.acceleration_m_s2;
  r.traction_force_n = wheel_drive_torque_nm(d.transmission, d.step, d.applied_nm, d.wheels) / d.wheel_radius_m;
  r.pedal = d.command.pedal;
  r.brake = d.command.brake;
  return r;
}

// The most time-series samples a run records (about 28 h of driving at the default 0.1 s; some
// 360 MB in memory, 550 MB as CSV): a run that would record more is refused before it starts.
inline constexpr double max_recorded_samples = 1e6;

// A cycle never asks the car to reverse: rolling back faster than this is a failed run (a
// take-off the powertrain or the hill hold could not manage), not a result.
inline constexpr double max_rollback_m_s = 0.5 / 3.6;
// Refuses (io::DataError) a run whose car rolled back beyond max_rollback_m_s.
void check_rollback(const std::string& cycle, double min_speed_m_s, double at_s);
// A car held at rest by its hill hold against full pedal this long cannot take off: the
// powertrain cannot hold it on the grade (an engine start and a mode engagement at rest take
// about a second).
inline constexpr double max_takeoff_stall_s = 5.0;
// Refuses (io::DataError) a run whose car stalled on its hill hold beyond max_takeoff_stall_s.
void check_takeoff(const std::string& cycle, double stall_s, double at_s);

// Refuses (io::DataError) a recording run beyond max_recorded_samples.
void check_recording(const std::string& cycle, double duration_s, const RunOptions& o);
// Refuses (io::DataError) a step outside [min_step_s, max_step_s] or not a finite number.
void check_step(double dt_s);
// Refuses a finished run that is not a result: a non-finite figure, or an energy audit that
// does not close to max_audit_residual of the turnover.
void check_run(const RunSummary& s);

// The cycle `repeat` times back to back (the shared standstill sample once).
cycle::DriveCycle repeated(const cycle::DriveCycle& c, int repeat);

// The cycle loop shared by the hybrid and the conventional car (Sim: hybrid::Simulation or
// conventional::ConventionalSimulation, constructed from (Vehicle&, InitialState), with its
// sample type Sim::Sample, sample(target), mode_time_s() and totals(); Vehicle offers
// driver_params, driver_feel(soc), engine, spec(), mass_kg()); its drivability_scope() and
// drivability_reading() feed the drivability meter. A Sim with set_cycle() is told
// the cycle (regulated gear tables); one with details_json() adds its own figures.
template <class Sim, class Vehicle>
RunResult run_cycle_with(const Vehicle& v, const cycle::DriveCycle& cycle_once, const RunOptions& o) {
  using units::m_s_to_kmh;
  const cycle::DriveCycle trace = repeated(cycle_once, o.repeat);
  check_step(o.dt_s);
  const double dt = o.dt_s;
  const double duration = trace.duration_s();
  check_recording(trace.name, duration, o);
  const long steps = StepPlan::exactly(duration, dt).steps;
  const double look = v.driver_params.look_ahead_s;
  const double fuel_density = v.engine.params().fuel_density_g_per_l;
  const double co2_per_l_g = v.engine.params().co2_kg_per_l * 1000.0;

  Sim sim(v, {o.soc_start, o.engine_temp_c, 0.0});
  if constexpr (requires { sim.set_cycle(cycle_once); }) sim.set_cycle(cycle_once);
  driver::Driver driver(v.driver_params, v.driver_feel(o.soc_start));

  RunResult result;
  RunSummary& s = result.summary;
  s.vehicle = v.spec().name;
  s.cycle = trace.name;
  s.dt_s = dt;
  s.mass_kg = v.mass_kg();
  s.cycle_distance_m = trace.distance_m();
  s.soc_start = o.soc_start;
  s.engine_temp_start_c = o.engine_temp_c;
  const long record_every = std::max(1L, std::lround(o.record_interval_s / dt));
  if (o.record) result.series.reserve<typename Sim::Sample>(static_cast<std::size_t>(steps / record_every + 2));

  double err_sq = 0.0, min_speed = 0.0, min_speed_t = 0.0;
  bool in_miss = false;
  const double rep_T = cycle_once.duration_s();
  RepetitionSummary rep{0, 0, o.soc_start, 0, 0, 0};
  double rep_fuel0 = 0, rep_dist0 = 0;
  int rep_index = 0;

  DrivabilityMeter drivability(sim.drivability_scope());
  cycle::TraceLookup lookup(trace);
  // 2. Driver: feedback on the trace at the end of the step, feed-forward from ahead.
  double target = 0.0;
  auto follow_trace = [&](const Sim& car, const StepTime& st) {
    target = lookup.speed_at(st.end_s());
    const auto ahead = lookup.point_at(st.t_s + look);
    let_driver_hear(driver, car);
    return RoadInput{driver.step(target, ahead.speed_m_s, ahead.accel_m_s2, car.speed_m_s(), ahead.grade, st.h_s),
                     lookup.grade_at(st.t_s)};
  };
  auto observe = [&](const Sim& car, const StepTime& st) {
    const long k = st.k;
    const double t = st.t_s, h = st.h_s;
    const double speed = car.speed_m_s();
    if (speed < min_speed) min_speed = speed, min_speed_t = t + h;
    drivability.observe(car.drivability_reading(), h);
    // Trace following.
    const double err_kmh = (speed - target) * m_s_to_kmh;
    err_sq += err_kmh * err_kmh * h;
    s.trace_error_max_kmh = std::max(s.trace_error_max_kmh, std::abs(err_kmh));
    const bool miss = std::abs(err_kmh) > o.trace_tolerance_kmh;
    if (miss) {
      s.missed_s += h;
      if (!in_miss) s.missed_intervals_s.emplace_back(t, t + h);
      else s.missed_intervals_s.back().second = t + h;
    }
    in_miss = miss;

    // Repetition boundaries (multicycle).
    const auto& tot = car.totals();
    if (o.repeat > 1 && (t + h >= (rep_index + 1) * rep_T - 1e-9 || k == steps - 1)) {
      rep.fuel_g = tot.fuel_g - rep_fuel0;
      rep.distance_m = tot.distance_m - rep_dist0;
      rep.soc_end = car.soc();
      rep.fuel_l_per_100km = rep.distance_m > 0 ? rep.fuel_g / fuel_density / (rep.distance_m / 1e5) : 0.0;
      rep.engine_temp_end_c = car.engine_temp_c();
      s.repetitions.push_back(rep);
      rep = RepetitionSummary{0, 0, car.soc(), 0, 0, 0};
      rep_fuel0 = tot.fuel_g;
      rep_dist0 = tot.distance_m;
      ++rep_index;
    }

    // 8. Record.
    if (o.record && (k % record_every == 0 || k == steps - 1)) result.series.append(car.sample(target));
    return LoopControl::proceed;
  };
  run_loop(sim, follow_trace, observe, StepPlan::exactly(duration, dt));

  const auto& tot = sim.totals();
  s.audit = sim.audit();
  s.duration_s = duration;
  s.distance_m = tot.distance_m;
  s.fuel_g = tot.fuel_g;
  s.fuel_l = s.fuel_g / fuel_density;
  s.fuel_l_per_100km = s.distance_m > 0 ? s.fuel_l / (s.distance_m / 1e5) : 0.0;
  s.co2_g_per_km = s.distance_m > 0 ? s.fuel_l * co2_per_l_g / (s.distance_m / 1000.0) : 0.0;
  s.soc_end = sim.soc();
  s.battery_energy_change_kj = s.audit.battery_stored_change_j / 1000.0;
  s.engine_temp_end_c = sim.engine_temp_c();
  s.trace_error_rms_kmh = duration > 0 ? std::sqrt(err_sq / duration) : 0.0;
  s.mode_time_s = sim.mode_time_s();
  s.engine_starts = tot.engine_starts;
  s.mode_shifts = tot.mode_shifts;
  s.max_shift_slip_relative = tot.max_shift_slip_relative;
  s.max_shift_slip_rad_s = tot.max_shift_slip_rad_s;
  s.battery_limited_steps = tot.battery_limited_steps;
  s.drivability = drivability.figures();
  if constexpr (requires { sim.details_json(); }) s.details = sim.details_json();
  check_run(s);
  s.min_speed_m_s = min_speed;
  s.min_speed_at_s = min_speed_t;
  s.takeoff_stall_s = tot.takeoff_stall_s;
  s.takeoff_stall_at_s = tot.takeoff_stall_at_s;
  if (o.refuse_failed_takeoff) {
    check_rollback(trace.name, min_speed, min_speed_t);
    check_takeoff(trace.name, s.takeoff_stall_s, s.takeoff_stall_at_s);
  }
  return result;
}

}  // namespace hevsim::sim

