#pragma once
// The rule-based strategy's figure beside the DP bound: the forward model (the control unit of
// control.toml, driver model, 0.01 s step) on the same cycle, its fuel corrected to zero battery
// balance by the SOC regression of scenarios/fuel.h (the figure `hevsim fuel --method
// regression` and `hevsim compare` report), started warm unless told otherwise so that it
// compares like for like with the DP's warm engine.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cycle/drive_cycle.h"
#include "scenarios/fuel.h"
#include "sim/run.h"
#include "vehicle/vehicle.h"

namespace hevsim::optimal {

struct RuleBasedFigure {
  std::string method = "rule-based forward simulation, SOC regression to zero battery balance";
  double engine_temp_c = 0;
  double corrected_l_per_100km = 0, corrected_co2_g_per_km = 0;
  double corrected_fuel_g = 0;  // the corrected figure over the cycle's distance
  bool r101_valid = false, extrapolated = false;
  std::size_t runs = 0;
  // The run from the start SOC asked for (record_soc below) with its time series: what the
  // report draws for the strategy (SOC against time, engine operating points, modes). Not in
  // to_json().
  std::optional<sim::RunResult> run;
  nlohmann::json to_json() const;
};

// engine_temp_c: the coolant temperature at the start (nullopt: the engine's thermostat
// temperature, a warm start).
// record_soc: also keep the run from this start SOC with its time series (`run`): the
// regression's own run when the SOC is one of its start SOCs, else one run more beside them.
RuleBasedFigure rule_based(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle,
                           std::optional<double> engine_temp_c = std::nullopt,
                           std::optional<double> mass_kg = std::nullopt, const scenarios::FuelSettings& settings = {},
                           std::optional<double> record_soc = std::nullopt);

// The same figure for the strategy the vehicle's control.toml (or a variant of it) chooses.
RuleBasedFigure corrected_figure(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, std::string method,
                                 std::optional<double> engine_temp_c = std::nullopt,
                                 std::optional<double> mass_kg = std::nullopt,
                                 const scenarios::FuelSettings& settings = {},
                                 std::optional<double> record_soc = std::nullopt);

// How far the rule-based figure lies above the bound, in per cent of the bound.
inline double gap_percent(double rule_based_l_per_100km, double bound_l_per_100km) {
  return 100.0 * (rule_based_l_per_100km - bound_l_per_100km) / bound_l_per_100km;
}

}  // namespace hevsim::optimal
