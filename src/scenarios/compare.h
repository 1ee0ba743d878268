#pragma once
// hevsim compare: the same fuel cycles and performance tests on several vehicles (hybrid or
// conventional), one table with the differences in percent against the first vehicle.
//
// Fuel: the entries of the fuel test matrix (data/tests/fuel_matrix.toml: cycle and engine
// start temperature) and its combinations (US combined). A conventional car has no battery
// balance to correct: one run. A hybrid: the run from the matrix's multicycle start SOC, and
// the battery-corrected value from the regression to delta SOC = 0 (scenarios/fuel.h).
//
// Performance, at the vehicle's test mass:
//  - conventional car (here): 0-100 km/h with full pedal from rest (a driver's launch: the
//    engine held at the launch speed while the clutch slips with the engine's full-load torque
//    there, sim/conventional_control.h; upshifts at the power peak), 80-120 km/h after levelling at 80 km/h in the schedule's
//    gear (kickdown to the most powerful gear), both simulated; top speed and the gradient
//    held at 90 km/h as the highest speed / grade at which the full-load wheel force, through
//    the gearbox solver with its drag, still does not decelerate the car in the best gear
//    (sustained by construction); take-off grade: bisection on simulated full-pedal starts
//    that must reach takeoff_target_kmh within takeoff_within_s.
//  - hybrid: hybrid_performance(), the tests of scenarios/performance.h (hevsim perf) with
//    data/tests/performance.toml; a figure not reached is absent (null / "n/a").
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/energy_audit.h"
#include "vehicle/vehicle.h"

namespace hevsim::scenarios {

struct CompareSettings {
  std::vector<std::string> cycles{"ec-city", "ec-highway", "ec-combined", "us-city", "us-highway", "us-combined"};
  double dt_s = 0.01;
  bool hybrid_correction = true;  // run the SOC regression for hybrids
  // Conventional performance tests (same definitions as the hybrid's data/tests/performance.toml).
  double engine_temp_c = 90.0;
  double accel_time_limit_s = 60.0;
  double level_time_s = 10.0;        // 80-120: hold 80 km/h this long before the kickdown
  double takeoff_target_kmh = 15.0, takeoff_within_s = 10.0;
  double grade_speed_kmh = 90.0;
};

struct CycleFigures {
  std::string name, label, cycle;
  double engine_temp_c = 0;
  double fuel_l_per_100km = 0, co2_g_per_km = 0;
  std::optional<double> corrected_l_per_100km, corrected_co2_g_per_km;  // hybrids
  double distance_error_percent = 0, trace_error_max_kmh = 0, energy_residual = 0;
  double max_engine_speed_rpm = 0;  // conventional car
  std::optional<sim::EnergyAudit> audit;  // of the run (hybrid: the run from the multicycle start SOC); none for a combination
  nlohmann::json to_json() const;
};

struct PerformanceFigures {
  double mass_kg = 0;
  std::optional<double> accel_0_100_s, accel_80_120_s, top_speed_kmh, grade_at_90_percent, takeoff_grade_percent;
  std::string source;  // how they were obtained
  nlohmann::json to_json() const;
};

struct VehicleComparison {
  std::string name, architecture;
  std::vector<CycleFigures> cycles;
  PerformanceFigures performance;
  nlohmann::json to_json() const;  // {name, architecture, cycles: {name: {...}}, performance: {...}}
};

VehicleComparison compare_vehicle(const vehicle::VehicleSpec& spec, const CompareSettings& settings);
PerformanceFigures conventional_performance(const vehicle::VehicleSpec& spec, const CompareSettings& settings);
PerformanceFigures hybrid_performance(const vehicle::VehicleSpec& spec, const CompareSettings& settings);

// The table: one row per figure, one column per vehicle, then the difference of each
// vehicle against the first in percent.
std::string format_comparison(const std::vector<VehicleComparison>& vehicles);
nlohmann::json comparison_json(const std::vector<VehicleComparison>& vehicles);

}  // namespace hevsim::scenarios
