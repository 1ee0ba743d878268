// hevsim optimal VEHICLE CYCLE: the dynamic-programming bound on fuel over a cycle for a
// battery that ends where it started (src/optimal/dp.h), beside the battery-corrected figures
// of the rule-based strategy and of ECMS (its factor tuned to the cycle, and adaptive) on the
// same cycle, each strategy's gap to the bound, and the check that the bound lies below them;
// --report writes them as an HTML report (report::add_optimal) with each strategy's run drawn.
#include <fmt/format.h>

#include <iostream>
#include <stdexcept>
#include <vector>

#include <fmt/ranges.h>

#include "cli/command.h"
#include "cli/options.h"
#include "cycle/drive_cycle.h"
#include "io/csv.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/output.h"
#include "optimal/comparison.h"
#include "report/figures.h"
#include "scenarios/scenario.h"
#include "vehicle/vehicle.h"

namespace hevsim::cli {
namespace {

struct OptimalArgs {
  std::string vehicle, cycle, out_dir, grid_file, report_file;
  double soc_start = 0.6, soc_step = 0.0, start_cost_g = -1.0, rule_engine_temp_c = -1000.0, mass_kg = 0.0;
  unsigned threads = 0;
  bool json = false, no_rule_based = false, no_ecms = false, replay = false;
};

void print_text(const optimal::Comparison& c) {
  const auto& r = c.dp;
  std::cout << fmt::format("{} on {}: {:.2f} km, {} stages; dynamic-programming fuel bound (warm engine, quasi-static)\n",
                           r.vehicle, r.cycle, r.distance_m / 1000.0, r.stages);
  std::cout << fmt::format("  DP minimum      {:8.1f} g   {:6.3f} l/100 km   {:6.1f} g CO2/km\n", r.fuel_g,
                           r.fuel_l_per_100km, r.co2_g_per_km);
  std::cout << fmt::format("  cost-to-go      {:8.1f} g at SOC {:.3f} (backward pass)\n", r.cost_to_go_g, r.soc_start);
  std::cout << fmt::format("  SOC             {:8.4f} -> {:.4f}   battery energy change {:+.1f} kJ\n", r.soc_start,
                           r.soc_end, r.battery_energy_change_kj);
  std::cout << fmt::format("  grid            SOC {:.3f} ... {:.3f} step {:.5f} ({} nodes); engine {} speeds x {} torques; "
                           "{} generator torques; {} brake shares\n",
                           r.grid.soc_min, r.grid.soc_max, r.soc_step, r.soc_nodes, r.grid.engine_speed_points,
                           r.grid.engine_torque_points, r.grid.split_points, r.grid.brake_fraction_points);
  std::cout << fmt::format("  engine          {} starts{}\n", r.engine_starts,
                           r.grid.engine_start_g > 0
                               ? fmt::format(", {:.2f} g each, {:.1f} g of the minimum", r.grid.engine_start_g, r.start_cost_g)
                               : std::string(" (free: no start cost)"));
  std::cout << fmt::format("  engine speed    {}\n",
                           r.grid.engine_speed_bins > 0
                               ? fmt::format("{} bins in the state; its changes, starts and stops {:.1f} g of the minimum "
                                             "(driveline kinetic energy through the machines at {:.2f})",
                                             r.grid.engine_speed_bins, r.inertia_cost_g, r.grid.inertia_efficiency)
                               : std::string("changes free (not in the state)"));
  std::cout << fmt::format("  controls        {:.0f} per stage, {:.0f} kept after pruning; {} threads, {:.2f} s\n",
                           r.mean_controls, r.mean_kept, r.threads, r.solve_s);
  std::cout << fmt::format("  physical floor  {:8.1f} g   (road load at the engine's best efficiency, lossless regeneration)\n",
                           r.floor_g);
  for (const auto& [label, f] : c.strategies()) {
    std::cout << fmt::format("  {:<15} {:8.1f} g   {:6.3f} l/100 km   {:6.1f} g CO2/km   gap {:+6.1f} % of the bound "
                             "(battery-corrected, {} runs{})\n",
                             label, f->corrected_fuel_g, f->corrected_l_per_100km, f->corrected_co2_g_per_km,
                             optimal::gap_percent(f->corrected_l_per_100km, r.fuel_l_per_100km), f->runs,
                             f->extrapolated ? ", extrapolated" : "");
  }
  if (c.tuning)
    std::cout << fmt::format("  ECMS factor     s = {:.4f} tuned by bisection ({} runs): SOC {:.4f} -> {:.4f}{}\n", c.tuning->s,
                             c.tuning->runs, c.tuning->soc_start, c.tuning->soc_end,
                             c.tuning->found ? "" : " (not within the tolerance)");
  if (c.replay)
    std::cout << fmt::format("  DP replay       {:8.1f} g   {:+.2f} % of the DP's own (the DP's decisions through the forward model; "
                             "SOC {:.4f} -> {:.4f}, {} starts, trace error max {:.2f} km/h)\n",
                             c.replay->fuel_g, c.replay->error_percent, c.replay->soc_start, c.replay->soc_end,
                             c.replay->engine_starts, c.replay->trace_error_max_kmh);
  if (c.replay)
    std::cout << fmt::format("  replay at DP SOC {:8.1f} g   {:+.2f} % of the DP's own (corrected to the DP's end SOC at the DP's "
                             "value of charge, {:.1f} g per 0.01 SOC)\n",
                             c.replay->corrected_fuel_g, c.replay->corrected_error_percent, c.replay->soc_value_g / 100.0);
  if (!c.strategies().empty()) {
    const auto& f = *c.strategies().front().second;
    std::cout << fmt::format("  strategies      warm start ({:.0f} C), SOC regression to zero battery balance\n", f.engine_temp_c);
  }
}

const CommandRegistration optimal_command(36, "optimal", [](CLI::App& app) {
  auto args = std::make_shared<OptimalArgs>();
  auto* cmd = app.add_subcommand(
      "optimal", "The dynamic-programming minimum fuel over a cycle with the battery ending where it started, beside the "
                 "battery-corrected figures of the rule-based strategy and of ECMS (tuned and adaptive)");
  cmd->add_option("vehicle", args->vehicle, "Vehicle: a shipped name (reference-hev) or a path")->required();
  cmd->add_option("cycle", args->cycle, "Cycle: a shipped name (nedc, ece15x4, eudc, ftp75, udds, hwfet, us06, wltc3b) or a CSV with time_s,speed_kmh")
      ->required();
  cmd->add_option("--soc-start", args->soc_start, "Battery SOC at the start and the end (within the grid's SOC range)")
      ->check(number_in(0.0, 1.0));
  cmd->add_option("--grid", args->grid_file, "The DP grid (TOML; default data/optimal/default.toml)");
  cmd->add_option("--soc-step", args->soc_step, "SOC node spacing, instead of the grid file's soc.step")
      ->check(number_in(1e-4, 0.1));
  cmd->add_option("--start-cost-g", args->start_cost_g,
                  "Fuel charged per engine start, g, instead of the grid file's cost.engine_start_g (above 0 the engine's "
                  "on/off state joins the SOC in the DP's state)")
      ->check(number_in(0.0, 100.0, "g"));
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores; the result does not depend on it)")
      ->check(count_in(1, 1024));
  cmd->add_option("--mass-kg", args->mass_kg, "Vehicle mass, kg (default: the vehicle's test mass)")
      ->check(number_in(components::min_mass_kg, components::max_mass_kg, "kg"));
  cmd->add_option("--rule-based-engine-temp-c", args->rule_engine_temp_c,
                  "Coolant temperature at the start of the rule-based runs, C (default: the thermostat's, a warm start as the DP's)")
      ->check(number_in(-40.0, 130.0, "C"));
  cmd->add_flag("--no-rule-based", args->no_rule_based, "Skip the rule-based comparison");
  cmd->add_flag("--replay", args->replay, "Replay the DP's decisions through the forward model and compare its fuel");
  cmd->add_flag("--no-ecms", args->no_ecms, "Skip the ECMS comparison (its factor's tuning and the adaptive variant)");
  cmd->add_option("--out", args->out_dir, "Write summary.json and trajectory.csv (the optimal trajectory) to this folder, with --replay also "
                  "replay_timeseries.csv (the forward run of the replay, every step)");
  cmd->add_option("--report", args->report_file,
                  "Also write an HTML report: the figures and the grid, the SOC trajectories, the engine operating points on "
                  "the fuel map, the mode use and the fuel of every strategy beside the bound");
  cmd->add_flag("--json", args->json, "Print the summary as JSON");
  cmd->callback([args] {
    const auto spec = vehicle::load_vehicle(io::resolve_vehicle(args->vehicle));
    if (spec.architecture != vehicle::Architecture::power_split)
      throw io::DataError(fmt::format("optimal: {} is not a power-split hybrid (the DP bound is for the hybrid)", spec.name));
    auto grid = optimal::load_grid(args->grid_file.empty() ? optimal::default_grid_file()
                                                           : std::filesystem::path(args->grid_file));
    if (args->soc_step > 0) grid.soc_step = args->soc_step;
    if (args->start_cost_g >= 0) grid.engine_start_g = args->start_cost_g;
    const auto trace = cycle::load_cycle(io::resolve_cycle(args->cycle));
    if (!args->out_dir.empty())
      for (const char* f : {"trajectory.csv", "summary.json", "replay_timeseries.csv"})
        io::check_output_file(std::filesystem::path(args->out_dir) / f);
    if (!args->report_file.empty()) {
      io::check_output_file(args->report_file);
      report::load_plotly_js();  // a missing Plotly.js is an error before the work, not after
    }
    optimal::ComparisonOptions opt;
    opt.solve.threads = args->threads;
    opt.engine_temp_c = args->rule_engine_temp_c > -100 ? std::optional<double>(args->rule_engine_temp_c) : std::nullopt;
    opt.mass_kg = args->mass_kg > 0 ? std::optional<double>(args->mass_kg) : std::nullopt;
    opt.rule_based = !args->no_rule_based;
    opt.ecms = !args->no_ecms;
    opt.replay = args->replay;
    opt.replay_series = args->replay && !args->out_dir.empty();
    opt.record = !args->report_file.empty();
    const auto c = optimal::compare_strategies(spec, trace, args->soc_start, grid, opt);
    const auto& result = c.dp;
    const auto summary = c.to_json();
    const auto bad = c.above_bound();
    if (!args->out_dir.empty()) {
      const std::filesystem::path dir = args->out_dir;
      io::write_file_atomic(dir / "trajectory.csv", result.trajectory_csv());
      io::write_file_atomic(dir / "summary.json", summary.dump(2) + "\n");
      if (c.replay) c.replay->series.write_csv(dir / "replay_timeseries.csv");
    }
    if (!args->report_file.empty()) {
      const auto engine = components::Engine(*spec.engine);
      report::Report rep{fmt::format("hevsim optimal: {} on {}", spec.name, trace.name),
                         fmt::format("the DP fuel bound (warm engine, quasi-static) beside the strategies, SOC {:.2f}",
                                     args->soc_start),
                         {},
                         {}};
      report::add_optimal(rep, c, engine);
      report::write_report(args->report_file, rep);
    }
    if (args->json) print_json(summary);
    else print_text(c);
    // After the output (which shows the figures), a failed check is an error (exit code 3).
    if (!bad.empty())
      throw std::runtime_error(fmt::format("optimal: check failed: the DP bound {:.3f} l/100 km lies above the {} figure (a "
                                           "strategy cannot beat the optimum: a grid too coarse, or a plant mismatch)",
                                           result.fuel_l_per_100km, fmt::join(bad, ", ")));
  });
});

}  // namespace
}  // namespace hevsim::cli
