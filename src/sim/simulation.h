#pragma once
// The forward-facing step loop: driver -> control unit -> components -> transmission
// dynamics -> integration -> record, at a fixed step.
//
// Simulation::step() is the one place where the parts are wired together, in this order:
//   1. sensors: speeds from the transmission state, SOC, battery limits;
//   2. (the caller's driver has given pedal and brake);
//   3. control unit: torque requests, fuel, brake torque, wanted mode;
//   4. mode shift, if the wanted mode's clutches are synchronous (slip recorded);
//   5. limits: engine, machines, then the battery; a request the battery cannot meet
//      is cut back at the traction motor (then the generator), so that the electric bus
//      balances exactly;
//   6. transmission dynamics with engine, machine, road-load and brake torques; a step whose
//      machines draw more than the battery's bound at the speeds the step used is cut back
//      the same way and taken again;
//   7. integrate the engine's thermal state and the battery's SOC; energy audit.
// Scenarios drive it through one loop (sim/run_loop.h): run_cycle() with the driver model on
// a speed trace, the performance manoeuvres with their own pedal programmes, each with an
// observer for what it records. The step allocates nothing.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/control_unit.h"
#include "cycle/drive_cycle.h"
#include "driver/driver.h"
#include "sim/energy_audit.h"
#include "sim/hybrid_vehicle.h"
#include "numerics/units.h"
#include "sim/run_loop.h"
#include "sim/time_series.h"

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

// Running totals of a simulation (the part of a run summary the step loop keeps).
struct RunTotals {
  double time_s = 0, distance_m = 0, fuel_g = 0;
  std::array<double, control::operating_mode_count> mode_time_s{};
  int engine_starts = 0, mode_shifts = 0, battery_limited_steps = 0;
  double max_shift_slip_relative = 0, max_shift_slip_rad_s = 0;  // at engagement
  // The longest time the hill hold kept the car at rest against full pedal, and when it ended
  // (a take-off the powertrain cannot make; zero for a car without a hill hold).
  double takeoff_stall_s = 0, takeoff_stall_at_s = 0;
  EnergyAudit audit;
};

// Everything that changes during a hybrid run, apart from the vehicle: the transmission's
// state, the components' states, the control unit's state, the last step's readings and the
// running totals. Copying it takes a snapshot; assigning it back resumes the run bit for bit.
struct HybridRunState {
  transmission::TransmissionState transmission;
  components::EngineState engine;
  components::BatteryState battery;
  components::Machine::Lookup generator, traction_motor;
  control::ControlState control;
  // The last step: what the recorded sample shows, and what the next step measures.
  transmission::MemberVector applied_nm;
  transmission::StepResult step;
  control::ControlOutputs control_out;
  components::EngineOutput engine_out;
  components::MachineOutput generator_out, traction_motor_out;
  components::BatteryOutput battery_out;
  driver::DriverCommand command;
  double acceleration_m_s2 = 0, grade = 0;
  control::EngineState last_engine_state = control::EngineState::off;
  // The last transmission step stood still (speeds zero before and after, the same mode and
  // holds): its inputs, to repeat it without solving.
  struct Rest {
    bool at_rest = false, engine_held = false;
    std::size_t mode = 0;
    double step_s = 0, brake_nm = 0;
  } rest;
  double takeoff_stall_s = 0;  // the hill hold's present time against full pedal
  RunTotals totals;
  double kinetic_energy_start_j = 0;
};

// One run of a hybrid vehicle. The vehicle is read only (many simulations may share it, in any
// threads); the run's state is this object's.
class Simulation {
 public:
  Simulation(const HybridVehicle& vehicle, const InitialState& initial);
  Simulation(const Simulation&) = delete;  // the machine maps refer to this run's state
  Simulation& operator=(const Simulation&) = delete;

  // One step of length dt_s with the driver's pedals, on a road of the given grade.
  void step(const driver::DriverCommand& command, double grade, double dt_s);

  double time_s() const { return run_.totals.time_s; }
  double speed_m_s() const;
  double acceleration_m_s2() const { return run_.acceleration_m_s2; }
  double soc() const { return run_.battery.soc; }
  double engine_temp_c() const { return run_.engine.coolant_temp_c; }
  const RunTotals& totals() const { return run_.totals; }
  const control::ControlOutputs& control_outputs() const { return run_.control_out; }
  int transmission_mode() const;  // 1, 2, 3
  // Closes the audit (kinetic energy change) up to now.
  EnergyAudit audit() const;
  // The last step as a time-series sample (target speed is the caller's).
  Sample sample(double target_speed_m_s) const;
  const HybridVehicle& vehicle() const { return v_; }

  // The run's state, to copy (a snapshot) and to restore (resume from the snapshot).
  const HybridRunState& state() const { return run_; }
  void restore(const HybridRunState& snapshot) { run_ = snapshot; }

 private:
  const HybridVehicle& v_;
  HybridRunState run_;
  ComponentMaps maps_;  // the machines with this run's lookup memory
  Eigen::Index ie_, ig_, it_, iw_;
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
  std::array<double, control::operating_mode_count> mode_time_s{};
  int engine_starts = 0, mode_shifts = 0;
  double max_shift_slip_relative = 0, max_shift_slip_rad_s = 0;  // at clutch engagement
  int battery_limited_steps = 0;
  double min_speed_m_s = 0, min_speed_at_s = 0;        // rolling back when negative
  double takeoff_stall_s = 0, takeoff_stall_at_s = 0;  // RunTotals
  EnergyAudit audit;
  std::vector<RepetitionSummary> repetitions;
  nlohmann::json details;  // architecture-specific figures (conventional car: gears, clutch); null for the hybrid
  nlohmann::json to_json() const;
};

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
Sample driveline_sample(const DrivelineReading& d);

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

RunResult run_cycle(const HybridVehicle& vehicle, const cycle::DriveCycle& cycle, const RunOptions& options);

// The cycle loop shared by the hybrid and the conventional car (Sim: Simulation or
// ConventionalSimulation, constructed from (Vehicle&, InitialState); Vehicle offers
// driver_params, driver_feel(), engine, spec(), mass_kg()). A Sim with set_cycle() is told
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
  driver::Driver driver(v.driver_params, v.driver_feel());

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
  if (o.record) result.series.samples.reserve(static_cast<std::size_t>(steps / record_every + 2));

  double err_sq = 0.0, min_speed = 0.0, min_speed_t = 0.0;
  bool in_miss = false;
  const double rep_T = cycle_once.duration_s();
  RepetitionSummary rep{0, 0, o.soc_start, 0, 0, 0};
  double rep_fuel0 = 0, rep_dist0 = 0;
  int rep_index = 0;

  cycle::TraceLookup lookup(trace);
  // 2. Driver: feedback on the trace at the end of the step, feed-forward from ahead.
  double target = 0.0;
  auto follow_trace = [&](const Sim& car, const StepTime& st) {
    target = lookup.speed_at(st.end_s());
    const auto ahead = lookup.point_at(st.t_s + look);
    return RoadInput{driver.step(target, ahead.speed_m_s, ahead.accel_m_s2, car.speed_m_s(), ahead.grade, st.h_s),
                     lookup.grade_at(st.t_s)};
  };
  auto observe = [&](const Sim& car, const StepTime& st) {
    const long k = st.k;
    const double t = st.t_s, h = st.h_s;
    if (car.speed_m_s() < min_speed) min_speed = car.speed_m_s(), min_speed_t = t + h;
    // Trace following.
    const double err_kmh = (car.speed_m_s() - target) * m_s_to_kmh;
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
    if (o.record && (k % record_every == 0 || k == steps - 1)) result.series.samples.push_back(car.sample(target));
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
  s.mode_time_s = tot.mode_time_s;
  s.engine_starts = tot.engine_starts;
  s.mode_shifts = tot.mode_shifts;
  s.max_shift_slip_relative = tot.max_shift_slip_relative;
  s.max_shift_slip_rad_s = tot.max_shift_slip_rad_s;
  s.battery_limited_steps = tot.battery_limited_steps;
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
