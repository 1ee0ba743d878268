// hevsim optimal VEHICLE CYCLE: the dynamic-programming bound on fuel over a cycle for a
// battery that ends where it started (src/optimal/dp.h), beside the rule-based strategy's
// battery-corrected figure on the same cycle.
#include <fmt/format.h>

#include <iostream>

#include "cli/command.h"
#include "cli/options.h"
#include "cycle/drive_cycle.h"
#include "io/csv.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/output.h"
#include "optimal/compare.h"
#include "optimal/dp.h"
#include "scenarios/scenario.h"
#include "vehicle/vehicle.h"

namespace hevsim::cli {
namespace {

struct OptimalArgs {
  std::string vehicle, cycle, out_dir, grid_file;
  double soc_start = 0.6, soc_step = 0.0, start_cost_g = -1.0, rule_engine_temp_c = -1000.0, mass_kg = 0.0;
  unsigned threads = 0;
  bool json = false, no_rule_based = false;
};

void print_text(const optimal::Result& r, const std::optional<optimal::RuleBasedFigure>& rb) {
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
  std::cout << fmt::format("  controls        {:.0f} per stage, {:.0f} kept after pruning; {} threads, {:.2f} s\n",
                           r.mean_controls, r.mean_kept, r.threads, r.solve_s);
  std::cout << fmt::format("  physical floor  {:8.1f} g   (road load at the engine's best efficiency, lossless regeneration)\n",
                           r.floor_g);
  if (rb) {
    std::cout << fmt::format("  rule-based      {:8.1f} g   {:6.3f} l/100 km   {:6.1f} g CO2/km   (battery-corrected, "
                             "{} runs, engine {:.0f} C at the start{})\n",
                             rb->corrected_fuel_g, rb->corrected_l_per_100km, rb->corrected_co2_g_per_km, rb->runs,
                             rb->engine_temp_c, rb->extrapolated ? ", extrapolated" : "");
    std::cout << fmt::format("  gap             {:+.1f} % of the bound\n",
                             optimal::gap_percent(rb->corrected_l_per_100km, r.fuel_l_per_100km));
  }
}

const CommandRegistration reg(36, [](CLI::App& app) {
  auto args = std::make_shared<OptimalArgs>();
  auto* cmd = app.add_subcommand(
      "optimal", "The dynamic-programming minimum fuel over a cycle with the battery ending where it started, beside the "
                 "rule-based strategy's battery-corrected figure");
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
  cmd->add_option("--out", args->out_dir, "Write summary.json and trajectory.csv (the optimal trajectory) to this folder");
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
      for (const char* f : {"trajectory.csv", "summary.json"}) io::check_output_file(std::filesystem::path(args->out_dir) / f);
    const auto car = scenarios::build_hybrid(spec, args->mass_kg > 0 ? std::optional<double>(args->mass_kg) : std::nullopt);
    optimal::SolveOptions opt;
    opt.threads = args->threads;
    const auto result = optimal::solve(*car, trace, args->soc_start, grid, opt);
    std::optional<optimal::RuleBasedFigure> rb;
    if (!args->no_rule_based) {
      rb = optimal::rule_based(spec, trace,
                               args->rule_engine_temp_c > -100 ? std::optional<double>(args->rule_engine_temp_c) : std::nullopt,
                               args->mass_kg > 0 ? std::optional<double>(args->mass_kg) : std::nullopt);
    }
    auto summary = result.to_json();
    if (rb) {
      summary["rule_based"] = rb->to_json();
      summary["gap_percent"] = optimal::gap_percent(rb->corrected_l_per_100km, result.fuel_l_per_100km);
    }
    if (!args->out_dir.empty()) {
      const std::filesystem::path dir = args->out_dir;
      io::write_file_atomic(dir / "trajectory.csv", result.trajectory_csv());
      io::write_file_atomic(dir / "summary.json", summary.dump(2) + "\n");
    }
    if (args->json) print_json(summary);
    else print_text(result, rb);
  });
});

}  // namespace
}  // namespace hevsim::cli
