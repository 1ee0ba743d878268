#pragma once
// Duty for dimensioning: what a run demands of the generator, the traction motor and the
// battery, measured against their real limits, and dimensioning runs made with those limits
// lifted (data/tests/dimensioning.toml), so that the demand is the drive's, not what the
// components could deliver.
//
// Lifting is data: the definition file's [scale] multiplies numbers of the vehicle's own files
// by factors ("traction_motor.peak_torque_nm" = 4, "battery.max_discharge_power_kw" = 4, ...),
// its optional [overrides] set keys to values; both go through the loaders' override layer
// (vehicle::load_vehicle's overrides, as a sweep does), so the lifted vehicle is loaded, checked and
// built like any other; nothing about the limits is written in the code. (Finite factors,
// not the machines' limits_lifted switch: with no torque limit at all the speed control's
// torques run away within a second and the run ends in NaN.)
//
// Duty figures from a recorded time series (each sample weighted by the time to the next):
// peak and RMS torque (machines), peak motoring and generating power and RMS power (DC electric
// power, > 0 drawn from the bus; battery terminal power, > 0 discharge), peak and RMS current
// (battery), and the shares of time and of energy (|P| dt) spent beyond the real limits: for a
// machine outside its peak torque-speed envelope T_max(w) = min(T_peak, P_peak / |w|) by more
// than 1 % (the torque is limited at the step's start speed, a sample holds its end speed), and
// outside the continuous one; for the battery beyond its power or current limits or outside
// its terminal voltage window.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cycle/drive_cycle.h"
#include "scenarios/performance.h"
#include "hybrid/simulation.h"
#include "sim/time_series.h"
#include "vehicle/vehicle.h"

namespace hevsim::scenarios {

struct DimensioningOverride {
  std::string path;             // ROLE.KEY as written
  int line = 0;                 // in the definition file
  bool scale = false;           // [scale]: value is a factor on the vehicle's own number
  double value = 0;
  std::optional<bool> boolean;  // [overrides] of a true/false key
  std::string text() const;     // "traction_motor.peak_torque_nm x 4", "battery.soc_min = 0.1"
};

struct DimensioningDefinition {
  std::filesystem::path file;
  std::vector<DimensioningOverride> overrides;  // [scale], then [overrides]
  std::vector<std::filesystem::path> cycles;  // drive cycles run again, lifted
  std::vector<std::string> accelerations;     // "standing", "rolling" (of the performance definition)
};

// data/tests/dimensioning.toml (under the data folder).
std::filesystem::path default_dimensioning_file();
DimensioningDefinition load_dimensioning(const std::filesystem::path& toml);

// The vehicle loaded with the definition's overrides. A path whose role or key the vehicle's
// files do not hold, or a value the loaders refuse, is an error naming the definition's
// file:line:key.
vehicle::VehicleSpec load_lifted_vehicle(const DimensioningDefinition& d, const std::filesystem::path& vehicle_toml);

// The start and end speeds of "standing" or "rolling" in the performance definition.
std::pair<double, double> acceleration_speeds(const PerformanceDefinition& def, const std::string& which);

// The real limits a run is measured against (taken from the vehicle as loaded without
// overrides; a machine's limits_lifted switch is ignored here: its rated envelope counts).
struct DutyLimits {
  components::MachineParams generator, traction_motor;
  components::BatteryParams battery;
  static DutyLimits of(const vehicle::VehicleSpec& real);
};

struct ComponentDuty {
  std::string component;  // "generator", "traction_motor", "battery"
  bool machine = true;
  double peak_torque_nm = 0, rms_torque_nm = 0;                        // |T| (machines)
  double peak_motoring_kw = 0, peak_generating_kw = 0, rms_power_kw = 0;  // battery: discharge, charge
  double peak_discharge_current_a = 0, peak_charge_current_a = 0, rms_current_a = 0;  // battery
  double limit_torque_nm = 0, limit_motoring_kw = 0, limit_generating_kw = 0, limit_continuous_kw = 0;
  double limit_current_a = 0;  // battery, per pack
  double time_s = 0, energy_kj = 0;            // the run's duration and its |P| dt
  double time_above_share = 0;                 // beyond the peak limits
  double energy_above_share = 0;
  double time_above_continuous_share = 0;      // machines: outside the continuous envelope
  double time_at_run_limit_s = 0;              // machines: at the limits the run had (a lifted run: its demand
                                               // there is bounded by the factor, not by the drive)
  nlohmann::json to_json() const;
};

// Generator, traction motor and battery, in that order; `run_limits` (when given) are the
// limits the run had, for time_at_run_limit_s (within 1 % of the machine's envelope).
std::vector<ComponentDuty> duty_of(const sim::TimeSeries& ts, const DutyLimits& limits,
                                   const DutyLimits* run_limits = nullptr);

// One dimensioning run: the same run with the real limits and with them lifted.
struct DimensioningOutcome {
  std::string figure;  // with its unit, e.g. "trace error rms, km/h"
  double real = 0, lifted = 0;  // NaN: not reached
};
struct DimensioningRun {
  std::string id;     // "cycle-nedc", "accel-0-100" (figure ids)
  std::string title;  // "nedc", "acceleration 0-100 km/h"
  bool trace = false; // the samples' target speed is a cycle's trace
  sim::TimeSeries real, lifted;
  std::vector<DimensioningOutcome> outcome;
  std::vector<ComponentDuty> real_duty, lifted_duty;
  nlohmann::json to_json() const;  // outcome and duty, no time series
};
struct DimensioningResult {
  std::filesystem::path file;
  std::vector<std::string> overrides;  // as text
  std::vector<DimensioningRun> runs;
  nlohmann::json to_json() const;
};

// The definition's runs on a hybrid, each with the real limits and lifted: its cycles under
// `cycle_options` (a cycle whose name is that of `real_cycle_run`, when given, takes that run
// as its real one, not run again) and its accelerations under `c`.
DimensioningResult run_dimensioning(const DimensioningDefinition& d, const vehicle::VehicleSpec& real,
                                    const vehicle::VehicleSpec& lifted, const PerformanceDefinition& perf,
                                    const PerformanceConditions& c, const sim::RunOptions& cycle_options,
                                    const sim::RunResult* real_cycle_run = nullptr);

}  // namespace hevsim::scenarios
