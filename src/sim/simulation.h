#pragma once
// The forward-facing step loop: driver -> control unit -> components -> transmission
// dynamics -> integration -> record, at a fixed step.
//
// Step order (one place, read top to bottom in simulation.cpp):
//   1. sensors: speeds from the transmission state, SOC, battery limits;
//   2. driver: pedal and brake from the trace ahead and the measured speed;
//   3. control unit: torque requests, fuel, brake torque, wanted mode;
//   4. mode shift, if the wanted mode's clutches are synchronous (slip recorded);
//   5. limits: engine, machines, then the battery; a request the battery cannot meet
//      is cut back at the traction motor (then the generator), so that the electric bus
//      balances exactly;
//   6. transmission dynamics with engine, machine, road-load and brake torques;
//   7. integrate the engine's thermal state and the battery's SOC; energy audit;
//   8. record (every record interval).
// The loop allocates nothing: the time series is reserved before it starts.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/control_unit.h"
#include "cycle/drive_cycle.h"
#include "sim/energy_audit.h"
#include "sim/hybrid_vehicle.h"
#include "sim/time_series.h"

namespace hevsim::sim {

// Default fixed step; the convergence study (sim tests) shows fuel and SOC change within
// 0.2 % of a run at a ten times smaller step.
inline constexpr double default_step_s = 0.01;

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
  double missed_s = 0;                                   // time outside the tolerance band
  std::vector<std::pair<double, double>> missed_intervals_s;  // [from, to) of the trace
  std::array<double, control::operating_mode_count> mode_time_s{};
  int engine_starts = 0, mode_shifts = 0;
  double max_shift_slip_relative = 0;
  int battery_limited_steps = 0;
  EnergyAudit audit;
  std::vector<RepetitionSummary> repetitions;
  nlohmann::json to_json() const;
};

struct RunResult {
  RunSummary summary;
  TimeSeries series;
};

RunResult run_cycle(HybridVehicle& vehicle, const cycle::DriveCycle& cycle, const RunOptions& options);

}  // namespace hevsim::sim
