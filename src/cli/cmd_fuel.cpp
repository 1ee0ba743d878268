// hevsim fuel VEHICLE [CYCLE]: fuel consumption corrected to zero battery balance
// (regression over start SOCs, multicycle, balanced start SOC), one cycle or the whole
// fuel test matrix (data/tests/fuel_matrix.toml).
#include <fmt/format.h>

#include <iostream>
#include <sstream>

#include "cli/command.h"
#include "cli/options.h"
#include "cycle/drive_cycle.h"
#include "io/csv.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/output.h"
#include "report/figures.h"
#include "scenarios/fuel.h"
#include "vehicle/vehicle.h"

namespace hevsim::cli {
namespace {

namespace sc = scenarios;

struct FuelArgs {
  std::string vehicle, cycle, matrix_file, out_dir, report_file;
  std::vector<std::string> methods;
  std::vector<double> soc;
  double engine_temp_c = 20.0, dt_s = sim::default_step_s, mass_kg = 0.0;
  double soc_tolerance = 0, multicycle_soc = 0, balanced_tolerance = 0;
  int max_repeats = 0;
  bool matrix = false, json = false;
  CLI::Option *temp_opt = nullptr, *soc_tol_opt = nullptr, *mc_soc_opt = nullptr, *bal_tol_opt = nullptr,
              *repeats_opt = nullptr;
};

// The options given on the command line (the others: the matrix file's).
sc::FuelOverrides overrides_of(const FuelArgs& a) {
  sc::FuelOverrides o;
  o.soc_list = a.soc;
  o.methods = sc::parse_fuel_methods(a.methods);
  if (a.temp_opt->count()) o.engine_temp_c = a.engine_temp_c;
  if (a.soc_tol_opt->count()) o.soc_tolerance = a.soc_tolerance;
  if (a.mc_soc_opt->count()) o.multicycle_soc = a.multicycle_soc;
  if (a.repeats_opt->count()) o.max_repeats = a.max_repeats;
  if (a.bal_tol_opt->count()) o.balanced_tolerance = a.balanced_tolerance;
  return o;
}

std::string pct(double x) { return fmt::format("{:+.3f} %", 100.0 * x); }

void print_audit(const sim::EnergyAudit& audit, const std::string& what) {
  std::cout << "  energy audit (kJ), " << what << ":\n";
  const auto j = audit.to_json();  // items() of a temporary would dangle
  for (const auto& [k, val] : j.items()) {
    if (k == "residual_relative") continue;
    std::cout << fmt::format("    {:28s} {:10.1f}\n", k, val.get<double>());
  }
  std::cout << fmt::format("    residual                     {}\n", pct(audit.residual_relative()));
}

void print_result(const sc::CycleFuelResult& r) {
  std::cout << fmt::format("{} ({}), engine start {:.0f} C\n", r.label.empty() ? r.name : r.label, r.cycle,
                           r.engine_temp_c);
  if (const auto& g = r.regression) {
    std::cout << fmt::format(
        "  regression over {} start SOCs: {:.3f} l/100 km at delta SOC 0 ({:.1f} g CO2/km){}\n"
        "    l/100km = {:.4f} {:+.4f} x delta_soc, R^2 {:.4f}; against battery energy: {:.3f} l/100 km, R^2 {:.4f}\n",
        g->points.size(), g->corrected_l_per_100km, g->corrected_co2_g_per_km,
        g->extrapolated ? " (extrapolated)" : "", g->vs_delta_soc.intercept, g->vs_delta_soc.slope, g->vs_delta_soc.r2,
        g->corrected_by_energy_l_per_100km, g->vs_battery_energy.r2);
    std::cout << fmt::format("    R101: {} (charging and discharging runs: {}; best |dE_batt|/E_fuel {:.2f} %{})\n",
                             g->r101.valid ? "valid" : "NOT valid", g->r101.brackets_zero ? "yes" : "no",
                             100.0 * g->r101.best_energy_ratio,
                             g->r101.balanced_run >= 0 ? fmt::format(", run {} within {:.0f} %", g->r101.balanced_run + 1,
                                                                     100.0 * g->r101.energy_tolerance)
                                                       : "");
    std::cout << "    soc_start  soc_end  delta_soc  l/100km  dE_batt kJ  dE/E_fuel  residual   distance km  T_end C\n";
    for (const auto& p : g->points)
      std::cout << fmt::format("    {:9.3f} {:8.3f} {:+10.4f} {:8.3f} {:+11.0f} {:+9.2f} % {:>10s} {:8.3f}/{:.3f} {:6.0f}\n",
                               p.soc_start, p.soc_end, p.delta_soc, p.fuel_l_per_100km, p.battery_energy_change_kj,
                               100.0 * p.battery_energy_change_kj / p.fuel_energy_kj, pct(p.audit.residual_relative()),
                               p.distance_km, p.cycle_distance_km, p.engine_temp_end_c);
  }
  if (const auto& m = r.multicycle) {
    std::cout << fmt::format(
        "  multicycle, {} cycles from SOC {:.3f}: settled {:.3f} l/100 km ({:.1f} g CO2/km, {}, delta SOC {:+.4f}); "
        "first cycle {:.3f} l/100 km (delta SOC {:+.4f}); all {:.3f}\n",
        m->repetitions.size(), m->repetitions.front().soc_start, m->settled_l_per_100km, m->settled_co2_g_per_km,
        m->settled ? fmt::format("cycles {}-{}", m->settled_from + 1, m->repetitions.size())
                   : fmt::format("NOT settled within {} cycles, last cycle", m->repetitions.size()),
        m->settled_delta_soc, m->first_l_per_100km, m->first_delta_soc, m->all_l_per_100km);
    std::cout << "    cycle  soc_start  soc_end  l/100km  T_end C\n";
    for (std::size_t k = 0; k < m->repetitions.size(); ++k) {
      const auto& x = m->repetitions[k];
      std::cout << fmt::format("    {:5d} {:10.4f} {:8.4f} {:8.3f} {:8.0f}\n", k + 1, x.soc_start, x.soc_end,
                               x.fuel_l_per_100km, x.engine_temp_end_c);
    }
  }
  if (const auto& b = r.balanced) {
    std::cout << fmt::format("  balanced: start SOC {:.4f}, delta SOC {:+.5f}: {:.3f} l/100 km ({:.1f} g CO2/km){}, {} new runs\n",
                             b->point.soc_start, b->point.delta_soc, b->point.fuel_l_per_100km, b->point.co2_g_per_km,
                             b->found ? "" : (b->bracketed ? " (NOT within tolerance: delta SOC jumps across 0)"
                                                           : " (NOT bracketed)"),
                             b->evaluations.size());
    if (b->interpolated_l_per_100km)
      std::cout << fmt::format("    bracket SOC {:.4f}..{:.4f}: interpolated {:.3f} l/100 km{}\n", b->bracket_lo,
                               b->bracket_hi, *b->interpolated_l_per_100km,
                               b->consistent ? "" : "  ** the balanced run differs: fuel is not smooth in start SOC here **");
  }
  // The audit of the run that best stands for the result.
  if (r.balanced) print_audit(r.balanced->point.audit, fmt::format("balanced run (SOC {:.3f})", r.balanced->point.soc_start));
  else if (r.regression) {
    const auto& pts = r.regression->points;
    const auto& best = *std::min_element(pts.begin(), pts.end(), [](const auto& x, const auto& y) {
      return std::abs(x.delta_soc) < std::abs(y.delta_soc);
    });
    print_audit(best.audit, fmt::format("regression run nearest balance (SOC {:.3f})", best.soc_start));
  } else if (r.multicycle && r.multicycle->run)
    print_audit(r.multicycle->run->audit, "whole multicycle");
}

std::string opt_num(const std::optional<double>& v, int width, int prec = 2) {
  return v ? fmt::format("{:{}.{}f}", *v, width, prec) : fmt::format("{:>{}}", "-", width);
}

struct TableRow {
  std::string name, cycle;
  std::optional<double> temp_c;
  std::optional<double> regression, r2, settled, first, balanced, balanced_soc, co2, residual_max;
  std::optional<int> settled_from;
  std::string r101 = "-";
  bool balanced_suspect = false;
};

TableRow row_of(const sc::CycleFuelResult& r) {
  TableRow t{r.name, r.cycle, r.engine_temp_c, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  double resid = 0;
  const auto see = [&](const sc::FuelPoint& p) { resid = std::max(resid, std::abs(p.audit.residual_relative())); };
  if (r.regression) {
    t.regression = r.regression->corrected_l_per_100km;
    t.r2 = r.regression->vs_delta_soc.r2;
    t.co2 = r.regression->corrected_co2_g_per_km;
    t.r101 = r.regression->r101.valid ? "valid" : "NOT";
    for (const auto& p : r.regression->points) see(p);
  }
  if (r.multicycle) {
    t.settled = r.multicycle->settled_l_per_100km;
    t.first = r.multicycle->first_l_per_100km;
    if (r.multicycle->settled) t.settled_from = r.multicycle->settled_from + 1;
    if (r.multicycle->run) see(*r.multicycle->run);
  }
  if (r.balanced) {
    if (r.balanced->found) t.balanced = r.balanced->point.fuel_l_per_100km;
    t.balanced_soc = r.balanced->point.soc_start;
    t.balanced_suspect = !r.balanced->consistent;
    for (const auto& p : r.balanced->evaluations) see(p);
  }
  t.residual_max = resid;
  return t;
}

const char* const table_header =
    "name          cycle      T0 C  regression  R^2    R101   mc settled (from)  mc first  balanced (SOC)   CO2 g/km  resid max\n";

void print_row(const TableRow& t) {
  std::cout << fmt::format("{:13s} {:10s} {}  {}  {}  {:5s}  {}  ({})  {}  {}  ({})  {}  {}\n", t.name, t.cycle,
                           opt_num(t.temp_c, 4, 0), opt_num(t.regression, 10), opt_num(t.r2, 5, 3), t.r101, opt_num(t.settled, 10),
                           t.settled_from ? fmt::format("{:4d}", *t.settled_from) : std::string("   -"),
                           opt_num(t.first, 8), opt_num(t.balanced, 7) + (t.balanced_suspect ? "*" : " "), opt_num(t.balanced_soc, 5, 3),
                           opt_num(t.co2, 9, 1), t.residual_max ? pct(*t.residual_max) : "-");
}

std::string csv_num(const std::optional<double>& v) { return v ? fmt::format("{:.6g}", *v) : ""; }

std::string row_csv(const TableRow& t) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", t.name, t.cycle, csv_num(t.temp_c), csv_num(t.regression),
                     csv_num(t.r2), t.r101, csv_num(t.settled), t.settled_from ? std::to_string(*t.settled_from) : "",
                     csv_num(t.first), csv_num(t.balanced), csv_num(t.balanced_soc), csv_num(t.co2));
}

const CommandRegistration fuel_command(35, "fuel", [](CLI::App& app) {
  auto a = std::make_shared<FuelArgs>();
  auto* cmd = app.add_subcommand(
      "fuel", "Fuel consumption corrected to zero battery balance: regression over start SOCs, multicycle, balanced start SOC");
  cmd->add_option("vehicle", a->vehicle, "Vehicle: a shipped name (reference-hev) or a path")->required();
  cmd->add_option("cycle", a->cycle,
                  "A fuel-matrix entry (ec-city, ec-highway, ec-combined, us-city, us-highway, us-combined, us06, "
                  "wltc3b), a shipped cycle (nedc, ...) or a CSV; not with --matrix");
  cmd->add_option("--method", a->methods, "regression, multicycle, balanced or all (repeatable; default: the matrix "
                                          "file's methods for an entry, regression otherwise)")
      ->check(CLI::IsMember({"regression", "multicycle", "balanced", "all"}));
  cmd->add_option("--soc", a->soc, "Start SOCs for the regression, comma separated (default from the matrix file)")
      ->delimiter(',')
      ->check(number_in(0.01, 0.99));
  a->temp_opt = cmd->add_option("--engine-temp-c", a->engine_temp_c,
                                "Engine start temperature, C (overrides the matrix; default 20 C for a cycle not in it)")
                    ->check(number_in(-40.0, 130.0, "C"));
  a->soc_tol_opt = cmd->add_option("--soc-tolerance", a->soc_tolerance, "Multicycle: |SOC_end(k) - SOC_end(k-1)| counted as settled")
                       ->check(number_in(1e-6, 0.1));
  a->repeats_opt = cmd->add_option("--max-repeats", a->max_repeats, "Multicycle: cycles run")->check(count_in(2, 100));
  a->mc_soc_opt = cmd->add_option("--multicycle-soc", a->multicycle_soc, "Multicycle: start SOC")->check(number_in(0.01, 0.99));
  a->bal_tol_opt = cmd->add_option("--balanced-tolerance", a->balanced_tolerance, "Balanced: |delta SOC| accepted")
                       ->check(number_in(1e-6, 0.1));
  cmd->add_option("--dt-s", a->dt_s, "Fixed step, s")->check(number_in(sim::min_step_s, sim::max_step_s, "s"));
  cmd->add_option("--mass-kg", a->mass_kg, "Vehicle mass, kg (default: the vehicle's test mass)")->check(number_in(components::min_mass_kg, components::max_mass_kg, "kg"));
  cmd->add_flag("--matrix", a->matrix, "Run every entry of the fuel test matrix and print one table");
  cmd->add_option("--matrix-file", a->matrix_file, "The fuel test matrix (default: data/tests/fuel_matrix.toml)");
  cmd->add_option("--out", a->out_dir, "Write fuel.json (and for --matrix fuel_matrix.csv) to this folder");
  cmd->add_option("--report", a->report_file, "Write a self-contained HTML report (table, regression plots) to this file");
  cmd->add_flag("--json", a->json, "Print the result as JSON");
  cmd->callback([a] {
    if (a->matrix == !a->cycle.empty()) throw io::DataError("fuel: give either a CYCLE or --matrix");
    const auto spec = vehicle::load_vehicle(io::resolve_vehicle(a->vehicle));
    const auto matrix = sc::load_fuel_matrix(a->matrix_file.empty() ? sc::default_fuel_matrix_file() : std::filesystem::path(a->matrix_file));
    sc::FuelRunner runner;
    runner.spec = &spec;
    if (a->mass_kg > 0) runner.mass_kg = a->mass_kg;
    runner.dt_s = a->dt_s;
    const double co2 = runner.co2_kg_per_l();

    if (!a->report_file.empty()) {
      report::load_plotly_js();  // fail before the runs, not after them
      io::check_output_file(a->report_file);
    }
    const auto result = sc::run_fuel_request(runner, matrix, a->matrix ? std::string() : a->cycle, overrides_of(*a));
    const nlohmann::json& out = result.json;
    std::vector<TableRow> rows;
    if (a->matrix) {
      for (const auto& r : result.entries) rows.push_back(row_of(r));
      for (const auto& comb : result.combined) {
        TableRow t{comb.name, "derived", {}, comb.regression_l_per_100km, {}, comb.multicycle_settled_l_per_100km,
                   comb.multicycle_first_l_per_100km, comb.balanced_l_per_100km, {}, {}, {}, {}};
        if (comb.regression_l_per_100km) t.co2 = sc::co2_g_per_km(*comb.regression_l_per_100km, co2);
        t.r101 = comb.r101_valid ? "valid" : "NOT";
        rows.push_back(t);
      }
    } else if (!a->json && !result.combined.empty()) {
      const auto& comb = result.combined.front();
      for (const auto& p : comb.parts) print_result(p);
      std::cout << fmt::format("{}: regression {} l/100 km (R101 {}), multicycle settled {}, first {}, balanced {}\n",
                               comb.label, opt_num(comb.regression_l_per_100km, 0, 3), comb.r101_valid ? "valid" : "NOT valid",
                               opt_num(comb.multicycle_settled_l_per_100km, 0, 3),
                               opt_num(comb.multicycle_first_l_per_100km, 0, 3), opt_num(comb.balanced_l_per_100km, 0, 3));
    } else if (!a->json) {
      print_result(result.entries.front());
    }

    if (a->matrix && !a->json) {
      std::cout << fmt::format("{}: fuel test matrix {} (l/100 km; dt {:.3f} s)\n", spec.name, matrix.file.string(), a->dt_s);
      std::cout << table_header;
      for (const auto& t : rows) print_row(t);
      std::cout << "  * balanced run differs from its bracket's interpolation by more than the tolerance (see JSON)\n";
    }
    if (!a->out_dir.empty()) {
      const std::filesystem::path dir = a->out_dir;
      io::write_file_atomic(dir / "fuel.json", out.dump(2) + "\n");
      if (a->matrix) {
        std::string csv = "name,cycle,engine_temp_c,regression_l_per_100km,r2,r101,multicycle_settled_l_per_100km,"
                          "settled_from,multicycle_first_l_per_100km,balanced_l_per_100km,balanced_soc_start,co2_g_per_km\n";
        for (const auto& t : rows) csv += row_csv(t);
        io::write_file_atomic(dir / "fuel_matrix.csv", csv);
      }
    }
    if (!a->report_file.empty()) {
      report::Report rep{fmt::format("hevsim fuel: {}", spec.name), fmt::format("dt {:.3f} s", a->dt_s), {}, {}};
      report::add_fuel(rep, result.entries, result.combined);
      report::write_report(a->report_file, rep);
    }
    if (a->json) print_json(out);
  });
});

}  // namespace
}  // namespace hevsim::cli
