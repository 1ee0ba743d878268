#include "optimal/compare.h"

#include "io/error.h"

namespace hevsim::optimal {

nlohmann::json RuleBasedFigure::to_json() const {
  return {{"method", "rule-based forward simulation, SOC regression to zero battery balance"},
          {"engine_temp_c", engine_temp_c},
          {"corrected_l_per_100km", corrected_l_per_100km},
          {"corrected_co2_g_per_km", corrected_co2_g_per_km},
          {"corrected_fuel_g", corrected_fuel_g},
          {"r101_valid", r101_valid},
          {"extrapolated", extrapolated},
          {"runs", runs}};
}

RuleBasedFigure rule_based(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle,
                           std::optional<double> engine_temp_c, std::optional<double> mass_kg,
                           const scenarios::FuelSettings& settings) {
  if (!spec.engine) throw io::DataError(spec.file.string() + ": the rule-based comparison needs an engine");
  scenarios::FuelRunner runner;
  runner.spec = &spec;
  runner.mass_kg = mass_kg;
  RuleBasedFigure f;
  f.engine_temp_c = engine_temp_c.value_or(spec.engine->thermal.thermostat_temp_c);
  const auto reg = scenarios::run_regression(runner, cycle, f.engine_temp_c, settings);
  f.corrected_l_per_100km = reg.corrected_l_per_100km;
  f.corrected_co2_g_per_km = reg.corrected_co2_g_per_km;
  f.corrected_fuel_g = reg.corrected_l_per_100km / 100.0 * cycle.distance_m() / 1000.0 * runner.fuel_density_g_per_l();
  f.r101_valid = reg.r101.valid;
  f.extrapolated = reg.extrapolated;
  f.runs = reg.points.size();
  return f;
}

}  // namespace hevsim::optimal
