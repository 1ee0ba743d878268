// hevsim compare VEHICLE...: the same fuel cycles and performance tests on each vehicle, one
// table with the differences in percent against the first (--json: one object per vehicle;
// --report FILE: the same as an HTML report with grouped bar charts and the energy flows).
#include <fmt/format.h>

#include <iostream>

#include "cli/command.h"
#include "cli/options.h"
#include "io/data_paths.h"
#include "report/figures.h"
#include "scenarios/compare.h"
#include "vehicle/vehicle.h"

namespace hevsim::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> vehicles;
  std::vector<std::string> cycles;
  std::string report_file;
  bool json = false, no_correction = false;
  double dt_s = 0.01;
};

const CommandRegistration compare_command(70, "compare", [](CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand("compare", "Run the same fuel cycles and performance tests on several vehicles and compare them");
  cmd->add_option("vehicles", a->vehicles, "Vehicles: shipped names or paths (the first is the reference for the differences)")
      ->required();
  cmd->add_option("--cycles", a->cycles,
                  "Fuel matrix entries or combinations (data/tests/fuel_matrix.toml), default: ec-city ec-highway "
                  "ec-combined us-city us-highway us-combined");
  cmd->add_option("--dt-s", a->dt_s, "Fixed step, s")->check(number_in(sim::min_step_s, sim::max_step_s, "s"));
  cmd->add_flag("--no-correction", a->no_correction, "Hybrids: skip the SOC regression (raw fuel only; faster)");
  cmd->add_flag("--json", a->json, "Print as JSON");
  cmd->add_option("--report", a->report_file, "Also write an HTML report: the table, grouped bar charts, the energy flows");
  cmd->callback([a] {
    if (!a->report_file.empty()) report::load_plotly_js();  // fail before the runs, not after them
    scenarios::CompareSettings s;
    if (!a->cycles.empty()) s.cycles = a->cycles;
    s.dt_s = a->dt_s;
    s.hybrid_correction = !a->no_correction;
    std::vector<scenarios::VehicleComparison> out;
    for (const auto& v : a->vehicles) out.push_back(scenarios::compare_vehicle(vehicle::load_vehicle(io::resolve_vehicle(v)), s));
    if (a->json) print_json(scenarios::comparison_json(out));
    else std::cout << scenarios::format_comparison(out);
    if (!a->report_file.empty()) {
      std::string names;
      for (const auto& v : out) names += (names.empty() ? "" : ", ") + v.name;
      report::Report rep{"hevsim compare: " + names, fmt::format("differences against {}", out.front().name), {}, {}};
      report::add_comparison(rep, out);
      report::write_report(a->report_file, rep);
    }
  });
});

}  // namespace
}  // namespace hevsim::cli
