#include "optimal/compare.h"

#include "io/error.h"

namespace hevsim::optimal {

nlohmann::json RuleBasedFigure::to_json() const {
  return {{"method", method},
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
                           const scenarios::FuelSettings& settings, std::optional<double> record_soc) {
  if (spec.hybrid_control && spec.hybrid_control->strategy != control::StrategyKind::rule_based) {
    auto v = spec;  // the rule-based strategy whatever control.toml chooses
    v.hybrid_control->strategy = control::StrategyKind::rule_based;
    return corrected_figure(v, cycle, RuleBasedFigure{}.method, engine_temp_c, mass_kg, settings, record_soc);
  }
  return corrected_figure(spec, cycle, RuleBasedFigure{}.method, engine_temp_c, mass_kg, settings, record_soc);
}

RuleBasedFigure corrected_figure(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, std::string method,
                                 std::optional<double> engine_temp_c, std::optional<double> mass_kg,
                                 const scenarios::FuelSettings& settings, std::optional<double> record_soc) {
  if (!spec.engine) throw io::DataError(spec.file.string() + ": the strategies' comparison needs an engine");
  scenarios::FuelRunner runner;
  runner.spec = &spec;
  runner.mass_kg = mass_kg;
  RuleBasedFigure f;
  f.method = std::move(method);
  f.engine_temp_c = engine_temp_c.value_or(spec.engine->thermal.thermostat_temp_c);
  // scenarios::run_regression's runs, one of them recorded when asked (recording does not change a run).
  std::vector<scenarios::FuelPoint> points;
  for (double soc : settings.soc_list) {
    if (record_soc && !f.run && soc == *record_soc) {
      f.run = runner.run_recorded(cycle, soc, f.engine_temp_c);
      points.push_back(scenarios::fuel_point(f.run->summary, runner.co2_kg_per_l()));
    } else {
      points.push_back(runner.point(cycle, soc, f.engine_temp_c));
    }
  }
  if (record_soc && !f.run) f.run = runner.run_recorded(cycle, *record_soc, f.engine_temp_c);
  const auto reg = scenarios::regress(std::move(points), runner.co2_kg_per_l(), settings.r101_energy_tolerance);
  f.corrected_l_per_100km = reg.corrected_l_per_100km;
  f.corrected_co2_g_per_km = reg.corrected_co2_g_per_km;
  f.corrected_fuel_g = reg.corrected_l_per_100km / 100.0 * cycle.distance_m() / 1000.0 * runner.fuel_density_g_per_l();
  f.r101_valid = reg.r101.valid;
  f.extrapolated = reg.extrapolated;
  f.runs = reg.points.size();
  return f;
}

}  // namespace hevsim::optimal
