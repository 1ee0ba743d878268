// hevsim perf VEHICLE {accel|top-speed|grade|takeoff|traction|summary}: the performance
// tests of thesis section 5.1 on the simulated car (scenarios/performance.h), a hybrid or a
// conventional car (traction: the hybrid only). The test definitions are
// data/tests/performance.toml (--tests for another file).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "cli/options.h"
#include "io/csv.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/output.h"
#include "report/figures.h"
#include "scenarios/dimensioning.h"
#include "scenarios/performance.h"
#include "hybrid/vehicle.h"
#include "vehicle/vehicle.h"

namespace hevsim::cli {
namespace {

using scenarios::PerformanceConditions;
using scenarios::PerformanceDefinition;

struct PerfArgs {
  std::string vehicle, tests, out_dir, report_file, dimensioning;
  bool lift_limits = false;
  double mass_kg = 0.0, soc_start = 0.0, engine_temp_c = 0.0, dt_s = 0.0;
  CLI::Option *soc_opt = nullptr, *temp_opt = nullptr, *dt_opt = nullptr, *from_opt = nullptr, *to_opt = nullptr,
              *speed_opt = nullptr;
  double from_kmh = 0.0, to_kmh = 0.0, grade_speed_kmh = 0.0;
  bool json = false;
};

std::string opt(const std::optional<double>& x, const char* format) {
  return x ? fmt::format(fmt::runtime(format), *x) : std::string("-");
}

void write_out(const PerfArgs& a, const nlohmann::json& j, const sim::TimeSeries* series, const char* name) {
  if (a.out_dir.empty()) return;
  const std::filesystem::path dir = a.out_dir;
  if (series) series->write_csv(dir / fmt::format("{}_timeseries.csv", name));
  io::write_file_atomic(dir / fmt::format("{}.json", name), j.dump(2) + "\n");
}

void print_state(const scenarios::SustainedState& s) {
  std::cout << fmt::format(
      "  last window: speed {:.2f} km/h ({:.2f} ... {:.2f}, change {:+.2f}), mode {}, engine {:.0f} rpm at {:.1f} % "
      "load, {:.1f} kW (reserve {:.1f} kW)\n",
      s.mean_speed_kmh, s.speed_min_kmh, s.speed_max_kmh, s.speed_change_kmh, s.transmission_mode, s.engine_speed_rpm,
      100.0 * s.engine_load_fraction, s.engine_mean_power_w / 1000.0, s.engine_reserve_w / 1000.0);
  std::cout << fmt::format(
      "               battery {:+.2f} kW mean, SOC {:.3f} -> {:.3f}; traction {:.0f} N vs road load {:.0f} N\n",
      s.battery_mean_w / 1000.0, s.soc_start, s.soc_end, s.traction_force_n, s.road_load_n);
}

// The vehicle the report draws on (maps, variogram, machines) and the real limits of the duty.
struct ReportVehicle {
  std::unique_ptr<hybrid::HybridVehicle> hybrid;
  scenarios::DutyLimits limits;
  report::VehicleView view() const { return {&hybrid->engine, hybrid.get(), hybrid->spec().body.wheel_radius_m, &limits}; }
};

void run(const PerfArgs& a, CLI::App& perf) {
  if (!a.dimensioning.empty() && !a.lift_limits) throw io::DataError("perf: --dimensioning needs --lift-limits");
  const auto vehicle_toml = io::resolve_vehicle(a.vehicle);
  const auto real = vehicle::load_vehicle(vehicle_toml);
  vehicle::VehicleSpec spec = real;
  if (a.lift_limits) {
    if (real.architecture != vehicle::Architecture::power_split)
      throw io::DataError(fmt::format("perf: --lift-limits: {} is not a hybrid (no machines or battery to lift)", real.name));
    spec = scenarios::load_lifted_vehicle(
        scenarios::load_dimensioning(a.dimensioning.empty() ? scenarios::default_dimensioning_file()
                                                            : std::filesystem::path(a.dimensioning)),
        vehicle_toml);
  }
  const auto def = scenarios::load_performance_definition(a.tests.empty() ? scenarios::default_performance_file()
                                                                          : std::filesystem::path(a.tests));
  PerformanceConditions c = scenarios::default_conditions(spec, def);
  if (a.mass_kg > 0) c.mass_kg = a.mass_kg;
  if (a.soc_opt->count() > 0) c.soc_start = a.soc_start;
  if (a.temp_opt->count() > 0) c.engine_temp_c = a.engine_temp_c;
  if (a.dt_opt->count() > 0) {
    c.dt_s = a.dt_s;
    c.record_interval_s = std::max(c.record_interval_s, c.dt_s);
  }
  const bool want_report = !a.report_file.empty();
  // The conventional car runs the same tests (not the traction diagrams, which end at the
  // hybrid's lock-up); the reports draw a hybrid's machines and battery.
  const bool conventional = spec.architecture == vehicle::Architecture::conventional;
  if (conventional && want_report)
    throw io::DataError(fmt::format("perf: --report: {} is a conventional car; the reports draw a hybrid's machines "
                                    "and battery (use --out or --json for the results)", spec.name));
  if (conventional && perf.got_subcommand("traction"))
    throw io::DataError(fmt::format("perf traction: {} is a conventional car; the traction diagrams run a power-split "
                                    "hybrid (they end at its lock-up)", spec.name));
  if (want_report) io::check_output_file(a.report_file);  // before the runs: not onto a folder or an input
  if (want_report) report::load_plotly_js();  // a missing Plotly.js is an error before the runs, not after
  const std::string head = fmt::format("{}, {:.0f} kg, SOC start {:.2f}, engine {:.0f} C, dt {:.3f} s{}", spec.name,
                                       c.mass_kg, c.soc_start, c.engine_temp_c, c.dt_s, a.lift_limits ? ", limits lifted" : "");
  auto report_vehicle = [&] {
    vehicle::BuildOptions b;
    b.mass_kg = c.mass_kg;
    return ReportVehicle{hybrid::HybridVehicle::build(spec, b), scenarios::DutyLimits::of(real)};
  };
  auto write = [&](const std::string& title, auto&& add) {
    if (!want_report) return;
    const auto rv = report_vehicle();
    report::Report rep{fmt::format("hevsim perf {}: {}", title, spec.name), head, {}, {}};
    add(rep, rv.view());
    report::write_report(a.report_file, rep);
  };

  if (perf.got_subcommand("accel")) {
    const double from = a.from_opt->count() > 0 ? a.from_kmh : def.acceleration.standing_from_kmh;
    const double to = a.to_opt->count() > 0 ? a.to_kmh : def.acceleration.standing_to_kmh;
    if (!(to > from)) throw io::DataError(fmt::format("--to ({} km/h) must be greater than --from ({} km/h)", to, from));
    const auto r = scenarios::run_acceleration(spec, def, c, from, to);
    const auto j = r.to_json();
    write_out(a, j, &r.series, fmt::format("accel_{:.0f}_{:.0f}", from, to).c_str());
    write(fmt::format("accel {:.0f}-{:.0f} km/h", from, to),
          [&](report::Report& rep, const report::VehicleView& v) { report::add_acceleration(rep, r, v); });
    if (a.json) return print_json(j);
    std::cout << fmt::format("acceleration {:.0f}-{:.0f} km/h: {}\n", from, to, head);
    if (from > 0)
      std::cout << fmt::format("  levelled at {:.0f} km/h for {:.1f} s, {} at the kickdown: {}\n", from,
                               r.level_time_s, conventional ? "clutch locked" : "lock-up", r.lockup_at_kickdown ? "yes" : "no");
    if (r.reached)
      std::cout << fmt::format("  time {:.2f} s, distance {:.1f} m\n", r.time_s, r.distance_m);
    else
      std::cout << fmt::format("  NOT REACHED within {:.0f} s ({:.1f} m)\n", r.time_s, r.distance_m);
    std::string mode_times;
    for (std::size_t m = 0; m < r.transmission_mode_time_s.size(); ++m)
      mode_times += fmt::format("{}{} {:.2f} s", m == 0 ? (conventional ? "gear " : "mode ") : ", ", m + 1,
                                r.transmission_mode_time_s[m]);
    std::cout << fmt::format("  {} during the test: {} ... {} ({}); SOC end {:.3f}\n",
                             conventional ? "gears" : "transmission modes", r.min_transmission_mode,
                             r.max_transmission_mode, mode_times, r.soc_end);
  } else if (perf.got_subcommand("top-speed")) {
    const auto r = scenarios::run_top_speed(spec, def, c);
    const auto j = r.to_json();
    write_out(a, j, &r.series, "top_speed");
    write("top-speed", [&](report::Report& rep, const report::VehicleView& v) { report::add_top_speed(rep, r, def, v); });
    if (a.json) return print_json(j);
    std::cout << fmt::format("top speed: {}\n  criterion: {}\n", head, r.criterion);
    if (r.sustained)
      std::cout << fmt::format("  top speed {:.1f} km/h (steady after {:.0f} s; momentary peak {:.1f} km/h)\n",
                               r.top_speed_kmh, r.time_to_steady_s, r.peak_speed_kmh);
    else
      std::cout << fmt::format("  NOT SUSTAINED within {:.0f} s (momentary peak {:.1f} km/h)\n", r.time_to_steady_s,
                               r.peak_speed_kmh);
    print_state(r.state);
  } else if (perf.got_subcommand("grade")) {
    const double speed = a.speed_opt->count() > 0 ? a.grade_speed_kmh : def.grade.speed_kmh;
    const auto r = scenarios::run_grade_at_speed(spec, def, c, speed);
    const auto j = r.to_json();
    write_out(a, j, r.grade_percent ? &r.series : nullptr, fmt::format("grade_{:.0f}", speed).c_str());
    if (!a.out_dir.empty() && !r.failing_series.empty())
      r.failing_series.write_csv(std::filesystem::path(a.out_dir) / fmt::format("grade_{:.0f}_failing_timeseries.csv", speed));
    write(fmt::format("grade at {:.0f} km/h", speed), [&](report::Report& rep, const report::VehicleView& v) { report::add_grade(rep, r, v); });
    if (a.json) return print_json(j);
    std::cout << fmt::format("grade at {:.0f} km/h: {}\n  criterion: {}\n", speed, head, r.criterion);
    for (const auto& t : r.trials)
      std::cout << fmt::format("  trial {:6.2f} %: {:8s} speed {:.2f} km/h (min {:.2f}, change {:+.2f}), battery {:+.1f} kW, reserve {:.1f} kW, mode {}\n",
                               t.grade_percent, t.held ? "held" : "not held", t.state.mean_speed_kmh,
                               t.state.speed_min_kmh, t.state.speed_change_kmh, t.state.battery_mean_w / 1000.0,
                               t.state.engine_reserve_w / 1000.0, t.state.transmission_mode);
    if (r.grade_percent)
      std::cout << fmt::format("  largest grade held: {:.1f} %{}\n", *r.grade_percent,
                               r.at_search_limit ? " (the search limit)" : "");
    else
      std::cout << "  not held even on the lowest grade searched\n";
  } else if (perf.got_subcommand("takeoff")) {
    const auto r = scenarios::run_takeoff(spec, def, c);
    const auto j = r.to_json();
    write_out(a, j, r.grade_percent ? &r.series : nullptr, "takeoff");
    if (!a.out_dir.empty() && !r.failing_series.empty())
      r.failing_series.write_csv(std::filesystem::path(a.out_dir) / "takeoff_failing_timeseries.csv");
    write("takeoff", [&](report::Report& rep, const report::VehicleView& v) { report::add_takeoff(rep, r, v); });
    if (a.json) return print_json(j);
    std::cout << fmt::format("take-off: {}\n  criterion: {}\n", head, r.criterion);
    for (const auto& t : r.trials)
      std::cout << fmt::format("  trial {:6.2f} %: {}\n", t.grade_percent,
                               t.reached ? fmt::format("{:.0f} km/h after {:.2f} s", r.target_kmh, t.time_s)
                                         : std::string("not reached"));
    if (r.grade_percent)
      std::cout << fmt::format("  largest take-off grade: {:.1f} %{}\n", *r.grade_percent,
                               r.at_search_limit ? " (the search limit)" : "");
    else
      std::cout << "  no take-off even on the lowest grade searched\n";
  } else if (perf.got_subcommand("traction")) {
    const auto r = scenarios::run_traction(spec, def, c);
    const auto j = r.to_json();
    if (!a.report_file.empty()) {
      report::Report rep{fmt::format("hevsim perf traction: {}", spec.name), "", {}, {}};
      report::add_performance(rep, {}, &r);
      report::write_report(a.report_file, rep);
    }
    if (!a.out_dir.empty()) {
      const std::filesystem::path dir = a.out_dir;
      io::write_file_atomic(dir / "traction.json", j.dump(2) + "\n");
      io::write_file_atomic(dir / "traction_curves.csv", r.curves_csv());
      io::write_file_atomic(dir / "road_load.csv", r.road_load_csv());
    }
    if (a.json) return print_json(j);
    std::cout << fmt::format("traction force at the wheels during acceleration from rest: {}\n", head);
    auto show = [](const scenarios::TractionCurve& cu, const char* label) {
      double peak = 0, peak_v = 0;
      for (const auto& p : cu.points)
        if (p.traction_force_n > peak) peak = p.traction_force_n, peak_v = p.speed_kmh;
      const double v_end = cu.points.empty() ? 0.0 : cu.points.back().speed_kmh;
      const double f_end = cu.points.empty() ? 0.0 : cu.points.back().traction_force_n;
      std::cout << fmt::format("  {} {:.1f} SOC {:.2f}: peak {:6.0f} N at {:5.1f} km/h, last {:6.0f} N at {:5.1f} km/h ({}), {} points\n",
                               label, cu.pedal, cu.soc_start, peak, peak_v, f_end, v_end, cu.end, cu.points.size());
    };
    for (const auto& cu : r.pedal_curves) show(cu, "pedal");
    for (const auto& cu : r.soc_curves) show(cu, "SOC  ");
    std::cout << "  road load (N) at 50 / 100 km/h:";
    for (const auto& rl : r.road_load) {
      double f50 = 0, f100 = 0;
      for (const auto& [v, f] : rl.points) {
        if (std::abs(v - 50.0) < 1e-6) f50 = f;
        if (std::abs(v - 100.0) < 1e-6) f100 = f;
      }
      std::cout << fmt::format("  {:.0f} %: {:.0f} / {:.0f}", rl.grade_percent, f50, f100);
    }
    std::cout << "\n  (--json or --out DIR for the curves as data)\n";
  } else if (perf.got_subcommand("summary")) {
    const auto rows = scenarios::run_summary(spec, def, c);
    if (!a.report_file.empty()) {
      report::Report rep{fmt::format("hevsim perf summary: {}", spec.name), "", {}, {}};
      report::add_performance(rep, rows, nullptr);
      report::write_report(a.report_file, rep);
    }
    nlohmann::json j = nlohmann::json::array();
    for (const auto& r : rows) j.push_back(r.to_json());
    write_out(a, j, nullptr, "summary");
    if (a.json) return print_json(j);
    std::cout << fmt::format("performance summary: {}, engine {:.0f} C, dt {:.3f} s\n", spec.name, c.engine_temp_c,
                             c.dt_s);
    std::cout << fmt::format("  {:>9s} {:>9s} {:>5s}  {:>10s} {:>11s} {:>10s} {:>11s} {:>12s}\n", "mass", "kg", "SOC",
                             "0-100 s", "80-120 s", "top km/h", "grade@90 %", "take-off %");
    for (const auto& r : rows)
      std::cout << fmt::format("  {:>9s} {:9.0f} {:5.2f}  {:>10s} {:>11s} {:>10s} {:>11s} {:>12s}\n", r.mass_selector,
                               r.mass_kg, r.soc_start, opt(r.accel_0_100_s, "{:.2f}"), opt(r.accel_80_120_s, "{:.2f}"),
                               opt(r.top_speed_kmh, "{:.1f}"), opt(r.grade_at_90_percent, "{:.1f}"),
                               opt(r.takeoff_grade_percent, "{:.1f}"));
    std::cout << "  (- : not reached / not sustained; criteria: hevsim perf VEHICLE top-speed|grade|takeoff)\n";
  }
}

const CommandRegistration perf_command(40, "perf", [](CLI::App& app) {
  auto a = std::make_shared<PerfArgs>();
  auto* perf = app.add_subcommand("perf", "Performance tests (thesis 5.1): accel, top-speed, grade, takeoff, traction, summary");
  perf->add_option("vehicle", a->vehicle, "Vehicle: a shipped name (reference-hev) or a path")->required();
  perf->add_option("--mass-kg", a->mass_kg, "Vehicle mass, kg (default: the vehicle's test mass)")
      ->check(number_in(components::min_mass_kg, components::max_mass_kg, "kg"));
  a->soc_opt = perf->add_option("--soc-start", a->soc_start, "Battery SOC at the start (default: the test file's)")
                   ->check(number_in(0.0, 1.0));
  a->temp_opt = perf->add_option("--engine-temp-c", a->engine_temp_c, "Engine coolant temperature at the start, C (default: the test file's)")
                    ->check(number_in(-40.0, 130.0, "C"));
  a->dt_opt = perf->add_option("--dt-s", a->dt_s, "Fixed step, s (default: the test file's)")->check(number_in(sim::min_step_s, sim::max_step_s, "s"));
  perf->add_option("--tests", a->tests, "Performance test definitions (default: data/tests/performance.toml)")
      ->check(CLI::ExistingFile);
  perf->add_option("--report", a->report_file, "Write a self-contained HTML report (key figures, plots of the run) to this file");
  add_dimensioning_options(*perf, a->lift_limits, a->dimensioning);
  perf->add_option("--out", a->out_dir, "Write the result (JSON) and its time series (CSV) to this folder");
  perf->add_flag("--json", a->json, "Print the result as JSON");
  perf->require_subcommand(1, 1);

  auto* accel = perf->add_subcommand("accel", "Full-pedal acceleration: from 0 (maximum performance) or rolling (kickdown after levelling)");
  a->from_opt = accel->add_option("--from", a->from_kmh, "Start speed, km/h (default: the test file's standing start)")
                    ->check(number_in(0.0, 300.0, "km/h"));
  a->to_opt = accel->add_option("--to", a->to_kmh, "End speed, km/h")->check(number_in(1.0, 400.0, "km/h"));
  perf->add_subcommand("top-speed", "Sustained top speed (kickdown on a level road until steady, not from the battery)");
  auto* grade = perf->add_subcommand("grade", "Largest grade held at a speed");
  a->speed_opt = grade->add_option("--speed", a->grade_speed_kmh, "Speed, km/h (default: the test file's)")
                     ->check(number_in(1.0, 300.0, "km/h"));
  perf->add_subcommand("takeoff", "Largest grade for a standing start");
  perf->add_subcommand("traction", "Traction force against speed by pedal and by start SOC, with road-load curves");
  perf->add_subcommand("summary", "Every test at the test mass and the gross mass and the test file's start SOCs");
  for (auto* sub : perf->get_subcommands({})) sub->fallthrough();
  perf->callback([a, perf] { run(*a, *perf); });
});

}  // namespace
}  // namespace hevsim::cli
