#include "optimal/comparison.h"

#include <fmt/format.h>

#include "io/error.h"
#include "scenarios/scenario.h"

namespace hevsim::optimal {

std::vector<std::pair<std::string, const RuleBasedFigure*>> Comparison::strategies() const {
  std::vector<std::pair<std::string, const RuleBasedFigure*>> out;
  if (rule_based) out.emplace_back("rule-based", &*rule_based);
  if (ecms_tuned) out.emplace_back("ECMS tuned", &*ecms_tuned);
  if (ecms_adaptive) out.emplace_back("ECMS adaptive", &*ecms_adaptive);
  return out;
}

std::vector<std::string> Comparison::above_bound() const {
  std::vector<std::string> out;
  for (const auto& [label, f] : strategies())
    if (!(dp.fuel_l_per_100km <= f->corrected_l_per_100km)) out.push_back(label);
  return out;
}

nlohmann::json Comparison::to_json() const {
  auto summary = dp.to_json();
  if (replay) summary["replay"] = replay->to_json();
  auto add = [&](const char* key, const std::optional<RuleBasedFigure>& f) {
    if (!f) return;
    summary[key] = f->to_json();
    summary[key]["gap_percent"] = gap_percent(f->corrected_l_per_100km, dp.fuel_l_per_100km);
  };
  add("rule_based", rule_based);
  if (rule_based) summary["gap_percent"] = summary["rule_based"]["gap_percent"];
  add("ecms_tuned", ecms_tuned);
  add("ecms_adaptive", ecms_adaptive);
  if (tuning) summary["ecms_tuning"] = tuning->to_json();
  const auto bad = above_bound();
  summary["checks"] = {{"bound_below_strategies", bad.empty()}, {"above_bound", bad}};
  return summary;
}

Comparison compare_strategies(const vehicle::VehicleSpec& spec, const cycle::DriveCycle& cycle, double soc_start,
                              const GridSettings& grid, const ComparisonOptions& o) {
  if (!spec.engine) throw io::DataError(spec.file.string() + ": the strategies' comparison needs an engine");
  Comparison c;
  {
    const auto car = scenarios::build_hybrid(spec, o.mass_kg);
    c.dp = solve(*car, cycle, soc_start, grid, o.solve);
  }
  const auto record = o.record ? std::optional<double>(soc_start) : std::nullopt;
  const double t0 = o.engine_temp_c.value_or(spec.engine->thermal.thermostat_temp_c);
  if (o.rule_based) c.rule_based = rule_based(spec, cycle, o.engine_temp_c, o.mass_kg, o.fuel, record);
  if (o.ecms) {
    c.tuning = tune_equivalence(spec, cycle, soc_start, t0, o.mass_kg, o.tuning);
    c.ecms_tuned = corrected_figure(with_ecms(spec, control::Equivalence::constant, c.tuning->s), cycle,
                                    fmt::format("ECMS, constant factor s = {} tuned to the cycle, SOC regression to zero "
                                                "battery balance",
                                                c.tuning->s),
                                    o.engine_temp_c, o.mass_kg, o.fuel, record);
    c.ecms_adaptive = corrected_figure(with_ecms(spec, control::Equivalence::adaptive), cycle,
                                       "ECMS, adaptive factor (SOC feedback), SOC regression to zero battery balance",
                                       o.engine_temp_c, o.mass_kg, o.fuel, record);
  }
  if (o.replay) c.replay = optimal::replay(spec, cycle, c.dp, t0, o.mass_kg, o.replay_series);
  return c;
}

std::vector<std::string> simplifications(const Result& dp) {
  return {
      "Warm engine: the hot fuel map, no cold-start enrichment (a cold start is not modelled; the strategies beside the "
      "bound start warm too).",
      dp.grid.engine_start_g > 0
          ? fmt::format("Engine starts cost {:.2f} g of fuel each (the on/off state is part of the DP's state); no cranking "
                        "energy or start transient beyond that.",
                        dp.grid.engine_start_g)
          : std::string("Engine starts and stops are free: no cranking energy, no start fuel, no minimum run or off time."),
      "The engine may change speed between stages for free: the rotating parts' inertia is charged only through the "
      "wheels' acceleration, not for the engine's own speed changes.",
      "Mode shifts are free and not tied to the synchronous points; no clutch or shift losses.",
      "At rest the brake holds the wheels and the engine may charge the battery through the generator.",
      fmt::format("One step per cycle sample ({} stages): the car follows the trace exactly (no driver model, no trace "
                  "error); the SOC advances by an explicit Euler step at the stage's battery power.",
                  dp.stages),
      "No thermal state: the engine at its hot map throughout, no warm-up (the battery has no temperature in either model).",
  };
}

}  // namespace hevsim::optimal
