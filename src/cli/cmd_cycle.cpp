// hevsim cycle VEHICLE CYCLE: one drive-cycle run of a hybrid, with its summary, energy
// audit and (with --out) the time series.
#include <fmt/format.h>

#include <iostream>

#include "cli/command.h"
#include "cli/options.h"
#include "cycle/drive_cycle.h"
#include "io/csv.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/output.h"
#include "report/figures.h"
#include "report/mat.h"
#include "scenarios/dimensioning.h"
#include "conventional/simulation.h"
#include "hybrid/simulation.h"
#include "vehicle/vehicle.h"

namespace hevsim::cli {
namespace {

struct CycleArgs {
  std::string vehicle, cycle, out_dir, report_file, mat_file, dimensioning;
  bool lift_limits = false;
  double soc_start = 0.6, engine_temp_c = 20.0, dt_s = sim::default_step_s, mass_kg = 0.0;
  int repeat = 1;
  bool json = false;
};

void print_text(const sim::RunSummary& s) {
  std::cout << fmt::format("{} on {}: {:.1f} km in {:.0f} s, dt {:.3f} s, mass {:.0f} kg\n", s.vehicle, s.cycle,
                           s.distance_m / 1000.0, s.duration_s, s.dt_s, s.mass_kg);
  std::cout << fmt::format("  fuel            {:8.1f} g   {:6.2f} l/100 km   {:6.1f} g CO2/km\n", s.fuel_g,
                           s.fuel_l_per_100km, s.co2_g_per_km);
  std::cout << fmt::format("  SOC             {:8.3f} -> {:.3f}   battery energy change {:+.0f} kJ\n", s.soc_start,
                           s.soc_end, s.battery_energy_change_kj);
  std::cout << fmt::format("  engine          {:.0f} C -> {:.0f} C, {} starts\n", s.engine_temp_start_c,
                           s.engine_temp_end_c, s.engine_starts);
  std::cout << fmt::format("  trace error     max {:.2f} km/h, rms {:.2f} km/h, {:.1f} s outside +-2 km/h\n",
                           s.trace_error_max_kmh, s.trace_error_rms_kmh, s.missed_s);
  const auto& d = s.drivability;
  std::cout << fmt::format("  drivability     {} stops, {} stalls, {} traction reversals under pedal, jerk rms {:.2f} p99 "
                           "{:.2f} m/s3\n",
                           d.engine_stops.value_or(0), d.stalls.value_or(0), d.traction_reversals, d.jerk_rms_m_s3,
                           d.jerk_p99_m_s3);
  std::cout << "  time in mode   ";
  for (const auto& [mode, t] : s.mode_time_s) std::cout << fmt::format(" {} {:.0f} s", mode, t);
  std::cout << "\n  energy audit (kJ):\n";
  const auto audit = s.audit.to_json();
  for (const auto& [k, val] : audit.items()) {
    if (k == "residual_relative") continue;
    std::cout << fmt::format("    {:28s} {:10.1f}\n", k, val.get<double>());
  }
  std::cout << fmt::format("    residual                     {:+.4f} %\n", 100.0 * s.audit.residual_relative());
}

const CommandRegistration cycle_command(30, "cycle", [](CLI::App& app) {
  auto args = std::make_shared<CycleArgs>();
  auto* cmd = app.add_subcommand("cycle", "Run one drive cycle (or a multicycle) and report fuel, SOC, trace error and the energy audit");
  cmd->add_option("vehicle", args->vehicle, "Vehicle: a shipped name (reference-hev) or a path")->required();
  cmd->add_option("cycle", args->cycle, "Cycle: a shipped name (nedc, ece15x4, eudc, ftp75, udds, hwfet, us06, wltc3b) or a CSV with time_s,speed_kmh")
      ->required();
  cmd->add_option("--soc-start", args->soc_start, "Battery SOC at the start (0..1)")->check(number_in(0.0, 1.0));
  cmd->add_option("--engine-temp-c", args->engine_temp_c, "Engine coolant temperature at the start, C")
      ->check(number_in(-40.0, 130.0, "C"));
  cmd->add_option("--repeat", args->repeat, "Run the cycle this many times back to back")->check(count_in(1, 1000));
  cmd->add_option("--dt-s", args->dt_s, "Fixed step, s")->check(number_in(sim::min_step_s, sim::max_step_s, "s"));
  cmd->add_option("--mass-kg", args->mass_kg, "Vehicle mass, kg (default: the vehicle's test mass)")
      ->check(number_in(components::min_mass_kg, components::max_mass_kg, "kg"));
  cmd->add_option("--out", args->out_dir, "Write timeseries.csv and summary.json to this folder");
  cmd->add_option("--report", args->report_file, "Write a self-contained HTML report (plots, key figures) to this file");
  cmd->add_option("--mat", args->mat_file, "Write a MATLAB .mat file: one vector per time-series column and a summary struct");
  add_dimensioning_options(*cmd, args->lift_limits, args->dimensioning);
  cmd->add_flag("--json", args->json, "Print the summary as JSON");
  cmd->callback([args] {
    if (!args->dimensioning.empty() && !args->lift_limits) throw io::DataError("cycle: --dimensioning needs --lift-limits");
    const auto vehicle_toml = io::resolve_vehicle(args->vehicle);
    const auto real = vehicle::load_vehicle(vehicle_toml);
    std::optional<scenarios::DutyLimits> real_limits;
    vehicle::VehicleSpec spec = real;
    if (args->lift_limits) {
      if (real.architecture == vehicle::Architecture::conventional)
        throw io::DataError(fmt::format("cycle: --lift-limits: {} is a conventional car (no machines or battery to lift)", real.name));
      const auto def = scenarios::load_dimensioning(args->dimensioning.empty() ? scenarios::default_dimensioning_file()
                                                                                : std::filesystem::path(args->dimensioning));
      spec = scenarios::load_lifted_vehicle(def, vehicle_toml);
      real_limits = scenarios::DutyLimits::of(real);
    }
    const auto trace = cycle::load_cycle(io::resolve_cycle(args->cycle));
    // Outputs are checked before the run (not onto a folder or an input file just read).
    for (const auto& f : {args->report_file, args->mat_file})
      if (!f.empty()) io::check_output_file(f);
    if (!args->out_dir.empty())
      for (const char* f : {"timeseries.csv", "summary.json"}) io::check_output_file(std::filesystem::path(args->out_dir) / f);
    vehicle::BuildOptions build;
    if (args->mass_kg > 0) build.mass_kg = args->mass_kg;
    sim::RunOptions run;
    run.soc_start = args->soc_start;
    run.engine_temp_c = args->engine_temp_c;
    run.repeat = args->repeat;
    run.dt_s = args->dt_s;
    run.record = !args->out_dir.empty() || !args->report_file.empty() || !args->mat_file.empty();
    if (!args->report_file.empty()) report::load_plotly_js();  // fail before the run, not after it
    if (!args->mat_file.empty()) report::require_matio();
    // The vehicle outlives the run: the report draws on its maps and calibration.
    std::unique_ptr<conventional::ConventionalVehicle> conv;
    std::unique_ptr<hybrid::HybridVehicle> hybrid;
    report::VehicleView view;
    view.wheel_radius_m = spec.body.wheel_radius_m;
    sim::RunResult result;
    if (spec.architecture == vehicle::Architecture::conventional) {
      conv = conventional::ConventionalVehicle::build(spec, build);
      result = run_cycle(*conv, trace, run);
      view.engine = &conv->engine;
    } else {
      hybrid = hybrid::HybridVehicle::build(spec, build);
      result = run_cycle(*hybrid, trace, run);
      view.engine = &hybrid->engine;
      view.hybrid = hybrid.get();
      if (real_limits) view.limits = &*real_limits;
    }
    if (!args->out_dir.empty()) {
      const std::filesystem::path dir = args->out_dir;
      result.series.write_csv(dir / "timeseries.csv");
      io::write_file_atomic(dir / "summary.json", result.summary.to_json().dump(2) + "\n");
    }
    if (!args->mat_file.empty()) {
      report::MatFile mat;
      mat.add_series(result.series);
      mat.add_struct("summary", result.summary.to_json());
      mat.write(args->mat_file);
    }
    if (!args->report_file.empty()) {
      report::Report rep{fmt::format("hevsim: {} on {}{}", result.summary.vehicle, result.summary.cycle,
                                     real_limits ? " (limits lifted)" : ""),
                         fmt::format("SOC start {:.3f}, engine {:.0f} C, dt {:.3f} s{}", run.soc_start, run.engine_temp_c, run.dt_s,
                                     real_limits ? "; a dimensioning run: the machines' and the battery's limits lifted, the duty "
                                                   "measured against the real ones"
                                                 : ""),
                         {},
                         {}};
      report::add_run(rep, result.summary, result.series, view);
      report::write_report(args->report_file, rep);
    }
    if (args->json) {
      print_json(result.summary.to_json());
    } else {
      print_text(result.summary);
      if (real_limits) std::cout << "  (a dimensioning run: the machines' and the battery's limits lifted)\n";
    }
  });
});

}  // namespace
}  // namespace hevsim::cli
