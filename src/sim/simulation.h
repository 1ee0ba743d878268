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
//   6. transmission dynamics with engine, machine, road-load and brake torques;
//   7. integrate the engine's thermal state and the battery's SOC; energy audit.
// Scenarios drive it: run_cycle() with the driver model on a speed trace, the
// performance manoeuvres with their own pedal programmes. The step allocates nothing.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/control_unit.h"
#include "cycle/drive_cycle.h"
#include "driver/driver.h"
#include "sim/energy_audit.h"
#include "sim/hybrid_vehicle.h"
#include "sim/time_series.h"

namespace hevsim::sim {

// Default fixed step; the convergence study (sim tests) shows fuel and SOC change within
// 0.2 % of a run at a ten times smaller step.
inline constexpr double default_step_s = 0.01;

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
  EnergyAudit audit;
};

class Simulation {
 public:
  Simulation(HybridVehicle& vehicle, const InitialState& initial);

  // One step of length dt_s with the driver's pedals, on a road of the given grade.
  void step(const driver::DriverCommand& command, double grade, double dt_s);

  double time_s() const { return totals_.time_s; }
  double speed_m_s() const;
  double acceleration_m_s2() const { return accel_; }
  double soc() const { return v_.battery.soc(); }
  const RunTotals& totals() const { return totals_; }
  const control::ControlOutputs& control_outputs() const { return out_; }
  int transmission_mode() const;  // 1, 2, 3
  // Closes the audit (kinetic energy change) up to now.
  EnergyAudit audit() const;
  // The last step as a time-series sample (target speed is the caller's).
  Sample sample(double target_speed_m_s) const;
  HybridVehicle& vehicle() { return v_; }

 private:
  HybridVehicle& v_;
  transmission::TransmissionState state_;
  transmission::MemberVector applied_;
  transmission::StepResult res_;
  control::ControlOutputs out_;
  components::EngineOutput eng_;
  components::MachineOutput gen_, tm_;
  components::BatteryOutput batt_;
  driver::DriverCommand cmd_;
  Eigen::Index ie_, ig_, it_, iw_;
  double ke_start_ = 0, accel_ = 0, grade_ = 0;
  control::EngineState last_engine_state_ = control::EngineState::off;
  RunTotals totals_;
};

struct RunOptions {
  double dt_s = default_step_s;
  double soc_start = 0.6;
  double engine_temp_c = 20.0;
  int repeat = 1;                   // run the cycle this many times back to back (multicycle)
  bool record = true;
  double record_interval_s = 0.1;
  double trace_tolerance_kmh = 2.0;  // |speed - trace| beyond this counts as a missed second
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
  EnergyAudit audit;
  std::vector<RepetitionSummary> repetitions;
  nlohmann::json to_json() const;
};

struct RunResult {
  RunSummary summary;
  TimeSeries series;
};

// The cycle `repeat` times back to back (the shared standstill sample once).
cycle::DriveCycle repeated(const cycle::DriveCycle& c, int repeat);

RunResult run_cycle(HybridVehicle& vehicle, const cycle::DriveCycle& cycle, const RunOptions& options);

}  // namespace hevsim::sim
