#pragma once
// The strategies beside the DP bound on one cycle (hevsim optimal, the study's section): the
// bound, the rule-based strategy's and ECMS's battery-corrected figures (ECMS with its constant
// factor tuned to the cycle, and adaptive), the DP's decisions replayed, the checks, and the
// summary JSON the command prints and writes. With `record`, each strategy keeps its run from
// the start SOC with its time series, which the report draws.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cycle/drive_cycle.h"
#include "optimal/compare.h"
#include "optimal/dp.h"
#include "optimal/ecms_tuning.h"
#include "optimal/replay.h"
#include "vehicle/vehicle.h"

namespace hevsim::optimal {

struct ComparisonOptions {
  SolveOptions solve;
  std::optional<double> engine_temp_c;  // the strategies' start (nullopt: the thermostat's, warm as the DP)
  std::optional<double> mass_kg;
  bool rule_based = true, ecms = true, replay = false;
  bool replay_series = false;          // keep the replay's forward run, every step
  bool record = false;                 // keep each strategy's run from the start SOC (the report's)
  scenarios::FuelSettings fuel;        // the SOC regression's start SOCs
  TuningSettings tuning;               // ECMS's bisection
};

struct Comparison {
  Result dp;
  std::optional<RuleBasedFigure> rule_based, ecms_tuned, ecms_adaptive;
  std::optional<EcmsTuning> tuning;
  std::optional<ReplayResult> replay;
  // The strategies computed, in the order printed and plotted: (label, figure).
  std::vector<std::pair<std::string, const RuleBasedFigure*>> strategies() const;
  // The strategies whose corrected figure the bound does not lie below (a strategy is a
  // feasible control of the same car, so none should be).
  std::vector<std::string> above_bound() const;
  // summary.json: the DP's result, each strategy with its gap, the tuning, the replay, the checks.
  nlohmann::json to_json() const;
};

Comparison compare_strategies(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, double soc_start,
                              const GridSettings& grid, const ComparisonOptions& options = {});

// The quasi-static plant's simplifications against the forward model, one sentence each (the
// report states them; README "The optimal fuel bound" explains them).
std::vector<std::string> simplifications(const Result& dp);

}  // namespace hevsim::optimal
