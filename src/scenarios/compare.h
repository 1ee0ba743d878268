#pragma once
// hevsim compare: the same fuel cycles and performance tests on several vehicles (hybrid or
// conventional), one table with the differences in percent against the first vehicle.
//
// Fuel: the entries of the fuel test matrix (data/tests/fuel_matrix.toml: cycle and engine
// start temperature) and its combinations (US combined). A conventional car has no battery
// balance to correct: one run. A hybrid: the run from the matrix's multicycle start SOC, and
// the battery-corrected value from the regression to delta SOC = 0 (scenarios/fuel.h).
//
// Performance: the tests of scenarios/performance.h (hevsim perf) with
// data/tests/performance.toml at the vehicle's test mass, the same for every architecture
// (0-100 and 80-120 km/h, sustained top speed, the grade held at the file's grade speed, the
// take-off grade); a figure not reached is absent (null / "n/a").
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
// The performance tests of hevsim perf on the vehicle (either architecture), at the settings' step.
PerformanceFigures vehicle_performance(const vehicle::VehicleSpec& spec, const CompareSettings& settings);

// The table: one row per figure, one column per vehicle, then the difference of each
// vehicle against the first in percent.
std::string format_comparison(const std::vector<VehicleComparison>& vehicles);
nlohmann::json comparison_json(const std::vector<VehicleComparison>& vehicles);

}  // namespace hevsim::scenarios
