// hevsim study VEHICLE --out DIR: the reference study in one go (an NEDC run with its time
// series, the fuel test matrix with regression and multicycle, the performance summary at
// both masses, the traction diagrams, the dimensioning runs with the limits lifted, the
// comparison with the shipped conventional cars) written
// as DIR/report.html with JSON, CSV and .mat exports beside it. The work is the scenario functions'; this only runs and writes them.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "cycle/drive_cycle.h"
#include "io/csv.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/output.h"
#include "optimal/comparison.h"
#include "report/figures.h"
#include "report/mat.h"
#include "report/progress.h"
#include "scenarios/compare.h"
#include "scenarios/dimensioning.h"
#include "scenarios/fuel.h"
#include "scenarios/performance.h"
#include "hybrid/simulation.h"
#include "vehicle/vehicle.h"

namespace hevsim::cli {
namespace {

namespace sc = scenarios;

struct StudyArgs {
  std::string vehicle, out_dir, cycle = "nedc", dimensioning, optimal_grid;
  std::vector<std::string> compare{"conventional-120kw", "conventional-96kw"};
  std::vector<std::string> optimal_cycles{"nedc", "ftp75"};
  bool no_traction = false, no_compare = false, no_optimal = false;
};

void print_table(const report::Table& t) {
  std::vector<std::size_t> w(t.header.size(), 0);
  for (std::size_t j = 0; j < t.header.size(); ++j) w[j] = t.header[j].size();
  for (const auto& r : t.rows)
    for (std::size_t j = 0; j < r.size() && j < w.size(); ++j) w[j] = std::max(w[j], r[j].size());
  std::cout << t.title << "\n";
  auto line = [&](const std::vector<std::string>& cells) {
    std::cout << " ";
    for (std::size_t j = 0; j < cells.size() && j < w.size(); ++j)
      std::cout << (j == 0 ? fmt::format(" {:<{}}", cells[j], w[j]) : fmt::format("  {:>{}}", cells[j], w[j]));
    std::cout << "\n";
  };
  line(t.header);
  for (const auto& r : t.rows) line(r);
  std::cout << "\n";
}

void run_study(const StudyArgs& a) {
  const auto vehicle_toml = io::resolve_vehicle(a.vehicle);
  const auto spec = vehicle::load_vehicle(vehicle_toml);
  if (spec.architecture == vehicle::Architecture::conventional)
    throw io::DataError(fmt::format("study: {} is a conventional car; the reference study is for a hybrid (use cycle, fuel, compare)",
                                    spec.name));
  report::load_plotly_js();  // a missing Plotly.js is an error before minutes of work, not after
  report::require_matio();    // and so is a missing libmatio (the .mat exports)
  // Written into a fresh folder beside --out and moved into place at the end: an interrupted
  // study leaves the earlier one whole (or nothing), never a mix of two runs.
  io::StagedFolder out(a.out_dir, "study.json");
  const std::filesystem::path dir = out.staging();
  const auto matrix = sc::load_fuel_matrix(sc::default_fuel_matrix_file());
  const auto def = sc::load_performance_definition(sc::default_performance_file());
  const auto cond = sc::default_conditions(spec, def);
  const auto trace = cycle::load_cycle(io::resolve_cycle(a.cycle));
  const auto dim_def = sc::load_dimensioning(a.dimensioning.empty() ? sc::default_dimensioning_file()
                                                                     : std::filesystem::path(a.dimensioning));
  const auto lifted = sc::load_lifted_vehicle(dim_def, vehicle_toml);  // bad overrides: an error before the work

  std::vector<vehicle::VehicleSpec> others;  // loaded before the work: a bad name is an error first
  if (!a.no_compare)
    for (const auto& v : a.compare) others.push_back(vehicle::load_vehicle(io::resolve_vehicle(v)));

  // The optimal sections' grid and cycles, read before the work: a bad file is an error first.
  std::optional<optimal::GridSettings> grid;
  std::vector<cycle::DriveCycle> optimal_traces;
  if (!a.no_optimal) {
    grid = optimal::load_grid(a.optimal_grid.empty() ? optimal::default_grid_file() : std::filesystem::path(a.optimal_grid));
    for (const auto& c : a.optimal_cycles) optimal_traces.push_back(cycle::load_cycle(io::resolve_cycle(c)));
  }

  report::Progress progress("study", static_cast<int>(matrix.entries.size()) + (a.no_traction ? 4 : 5) +
                                         (others.empty() ? 0 : 1) + static_cast<int>(optimal_traces.size()));

  // 1. The cycle run with its time series.
  progress.step(trace.name);
  auto hybrid = hybrid::HybridVehicle::build(spec);
  const auto run = run_cycle(*hybrid, trace, sim::RunOptions{});
  const report::VehicleView view{&hybrid->engine, hybrid.get(), spec.body.wheel_radius_m};
  run.series.write_csv(dir / trace.name / "timeseries.csv");
  io::write_file_atomic(dir / trace.name / "summary.json", run.summary.to_json().dump(2) + "\n");
  {
    report::MatFile mat;
    mat.add_series(run.series);
    mat.add_struct("summary", run.summary.to_json());
    mat.write(dir / (trace.name + ".mat"));
  }

  // 2. The fuel test matrix.
  sc::FuelRunner runner;
  runner.spec = &spec;
  std::vector<sc::CycleFuelResult> entries;
  for (const auto& e : matrix.entries) {
    progress.step("fuel " + e.name);
    auto r = sc::run_fuel(runner, cycle::load_cycle(io::resolve_cycle(e.cycle)), e.name, e.engine_temp_c, e.settings);
    r.label = e.label;
    entries.push_back(std::move(r));
  }
  std::vector<sc::CombinedFuelResult> combined;
  for (const auto& c : matrix.combinations) {
    std::vector<sc::CycleFuelResult> parts;
    for (const auto& p : c.parts)
      for (const auto& r : entries)
        if (r.name == p) parts.push_back(r);
    combined.push_back(sc::combine(c, std::move(parts), runner.co2_kg_per_l()));
  }
  nlohmann::json fuel{{"vehicle", spec.name}, {"matrix_file", matrix.file.string()}, {"dt_s", runner.dt_s},
                      {"entries", nlohmann::json::array()}, {"combined", nlohmann::json::array()}};
  for (const auto& r : entries) fuel["entries"].push_back(r.to_json());
  for (const auto& c : combined) fuel["combined"].push_back(c.to_json());
  const auto fuel_table = report::fuel_table(entries, combined);
  io::write_file_atomic(dir / "fuel.json", fuel.dump(2) + "\n");
  io::write_file_atomic(dir / "fuel_matrix.csv", report::table_csv(fuel_table));

  // 3. Performance: the summary at both masses, and the traction diagrams.
  progress.step("performance summary");
  const auto rows = sc::run_summary(spec, def, cond);
  nlohmann::json perf = nlohmann::json::array();
  for (const auto& r : rows) perf.push_back(r.to_json());
  const auto perf_table = report::performance_table(rows);
  io::write_file_atomic(dir / "performance.json", perf.dump(2) + "\n");
  io::write_file_atomic(dir / "performance.csv", report::table_csv(perf_table));
  std::optional<sc::TractionResult> traction;
  if (!a.no_traction) {
    progress.step("traction");
    traction = sc::run_traction(spec, def, cond);
    io::write_file_atomic(dir / "traction.json", traction->to_json().dump(2) + "\n");
    io::write_file_atomic(dir / "traction_curves.csv", traction->curves_csv());
    io::write_file_atomic(dir / "road_load.csv", traction->road_load_csv());
  }

  // 4. Dimensioning: the cycles and the accelerations again with the limits lifted.
  progress.step("dimensioning");
  const auto real_limits = sc::DutyLimits::of(spec);
  const auto dims = sc::run_dimensioning(dim_def, spec, lifted, def, cond, sim::RunOptions{}, &run);
  const auto dim_table = report::dimensioning_table(dims);
  io::write_file_atomic(dir / "dimensioning.json", dims.to_json().dump(2) + "\n");
  io::write_file_atomic(dir / "dimensioning.csv", report::table_csv(dim_table));

  // 5. The comparison with other cars (by default the shipped conventional cars).
  std::vector<sc::VehicleComparison> comparison;
  if (!others.empty()) {
    progress.step("comparison");
    const sc::CompareSettings cs;
    comparison.push_back(sc::compare_vehicle(spec, cs));
    for (const auto& o : others) comparison.push_back(sc::compare_vehicle(o, cs));
    io::write_file_atomic(dir / "compare.json", sc::comparison_json(comparison).dump(2) + "\n");
  }

  // 6. The DP fuel bound beside the strategies (warm engine, SOC 0.6), with each strategy's run
  // recorded for the report.
  std::vector<optimal::Comparison> bounds;
  nlohmann::json optimal_json = nlohmann::json::object();
  for (const auto& t : optimal_traces) {
    progress.step("optimal " + t.name);
    optimal::ComparisonOptions o;
    o.solve.threads = 0;  // all cores; the result does not depend on it
    o.record = true;
    bounds.push_back(optimal::compare_strategies(spec, t, 0.6, *grid, o));
    const auto summary = bounds.back().to_json();
    io::write_file_atomic(dir / "optimal" / t.name / "summary.json", summary.dump(2) + "\n");
    io::write_file_atomic(dir / "optimal" / t.name / "trajectory.csv", bounds.back().dp.trajectory_csv());
    optimal_json[t.name] = summary;
  }

  // 7. The report and the summary exports.
  progress.step("report");
  const auto key = report::run_key_figures(run.summary);
  io::write_file_atomic(dir / "key_figures.csv", report::table_csv(key));
  nlohmann::json study{{"vehicle", spec.name},   {"cycle_run", run.summary.to_json()}, {"fuel", fuel},
                       {"performance", perf}, {"dimensioning", dims.to_json()}};
  if (traction) study["traction"] = traction->to_json();
  if (!bounds.empty()) study["optimal"] = optimal_json;
  io::write_file_atomic(dir / "study.json", study.dump(2) + "\n");
  {
    report::MatFile mat;
    mat.add_struct("cycle_run", run.summary.to_json());
    mat.add_struct("fuel", fuel);
    mat.add_struct("performance", perf);
    mat.add_struct("dimensioning", dims.to_json());
    mat.write(dir / "study.mat");
  }
  report::Report rep{fmt::format("hevsim reference study: {}", spec.name),
                     fmt::format("{} run (SOC 0.6, 20 C), fuel test matrix {}, performance {}", trace.name,
                                 matrix.file.filename().string(), def.file.filename().string()),
                     {"study.json", "study.mat", "key_figures.csv", "fuel.json", "fuel_matrix.csv", "performance.json",
                      "performance.csv", "dimensioning.json", "dimensioning.csv", trace.name + "/timeseries.csv",
                      trace.name + "/summary.json", trace.name + ".mat"},
                     {}};
  if (traction) rep.files.insert(rep.files.end(), {"traction.json", "traction_curves.csv", "road_load.csv"});
  if (!comparison.empty()) rep.files.push_back("compare.json");
  for (const auto& t : optimal_traces)
    rep.files.insert(rep.files.end(), {"optimal/" + t.name + "/summary.json", "optimal/" + t.name + "/trajectory.csv"});
  rep.sections.push_back(report::Section{"Key figures", "", {fuel_table, perf_table, key}, {}});
  report::add_run(rep, run.summary, run.series, view, "cycle");
  rep.sections.back().tables.erase(rep.sections.back().tables.begin());  // the key figures are at the top already
  report::add_fuel(rep, entries, combined);
  rep.sections.back().tables.clear();
  report::add_performance(rep, rows, traction ? &*traction : nullptr);
  rep.sections.back().tables.clear();
  report::add_comparison(rep, comparison);
  report::add_dimensioning(rep, dims, real_limits);
  for (const auto& c : bounds) report::add_optimal(rep, c, hybrid->engine, "optimal-" + c.dp.cycle);
  report::write_report(dir / "report.html", rep);
  out.commit();
  progress.done();

  print_table(fuel_table);
  print_table(perf_table);
  print_table(dim_table);
  print_table(key);
  if (!comparison.empty()) std::cout << scenarios::format_comparison(comparison) << "\n";
  if (!bounds.empty()) {
    report::Table t{"Optimal fuel bound (DP, warm engine, quasi-static) and the strategies, l/100 km (gap to the bound)",
                    {"cycle", "DP", "rule-based", "ECMS tuned", "ECMS adaptive", "bound below all"},
                    {}};
    for (const auto& c : bounds) {
      std::vector<std::string> row{c.dp.cycle, fmt::format("{:.3f}", c.dp.fuel_l_per_100km)};
      for (const auto& [label, f] : c.strategies())
        row.push_back(fmt::format("{:.3f} ({:+.1f} %)", f->corrected_l_per_100km,
                                  optimal::gap_percent(f->corrected_l_per_100km, c.dp.fuel_l_per_100km)));
      row.push_back(c.above_bound().empty() ? "yes" : "NO");
      t.rows.push_back(std::move(row));
    }
    print_table(t);
  }
  std::cout << fmt::format("report: {}\nexports beside it: {}\n", (std::filesystem::path(a.out_dir) / "report.html").string(), fmt::join(rep.files, ", "));
}

const CommandRegistration study_command(60, "study", [](CLI::App& app) {
  auto a = std::make_shared<StudyArgs>();
  auto* cmd = app.add_subcommand("study", "The reference study (cycle run, fuel matrix, performance) as an HTML report with JSON, CSV and .mat exports");
  cmd->add_option("vehicle", a->vehicle, "Vehicle: a shipped name (reference-hev) or a path")->required();
  cmd->add_option("--out", a->out_dir, "Folder for report.html and the exports")->required();
  cmd->add_option("--cycle", a->cycle, "The cycle of the time-series run (default nedc)");
  cmd->add_flag("--no-traction", a->no_traction, "Leave out the traction-force diagrams");
  cmd->add_option("--compare", a->compare,
                  "Vehicles to compare the study's vehicle with (default: conventional-120kw conventional-96kw)");
  cmd->add_flag("--no-compare", a->no_compare, "Leave out the comparison with other cars");
  cmd->add_option("--optimal-cycles", a->optimal_cycles, "Cycles of the optimal-bound sections (default: nedc ftp75)");
  cmd->add_option("--optimal-grid", a->optimal_grid, "The DP grid of the optimal-bound sections (default data/optimal/default.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-optimal", a->no_optimal, "Leave out the optimal-bound sections (the DP and the strategies beside it)");
  cmd->add_option("--dimensioning", a->dimensioning,
                  "The dimensioning runs' definition (default data/tests/dimensioning.toml: the limits lifted, the runs)")
      ->check(CLI::ExistingFile);
  cmd->callback([a] { run_study(*a); });
});

}  // namespace
}  // namespace hevsim::cli
