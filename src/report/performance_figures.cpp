// The reports of single performance tests (hevsim perf VEHICLE accel|top-speed|grade|takeoff
// --report): key figures first, then the plots of the run, made of the cycle run's builders.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "numerics/units.h"
#include "report/figures.h"
#include "report/plot.h"

namespace hevsim::report {
namespace {

using namespace plot;

struct KeyTable {
  Table t{"Key figures", {"figure", "value"}, {}};
  void add(std::string k, std::string v) { t.rows.push_back({std::move(k), std::move(v)}); }
};

scenarios::DutyLimits limits_of(const VehicleView& v) {
  return v.limits ? *v.limits : scenarios::DutyLimits::of(v.hybrid->spec());
}

// A performance run's plots: the time series, the operating maps and (hybrid) the duty.
void add_run_plots(Section& sec, const sim::TimeSeries& run, const VehicleView& v, const std::string& prefix,
                   const SeriesPlots& o) {
  add_time_series(sec, run, prefix, o);
  add_operating_maps(sec, run, v, prefix, false);
  if (v.hybrid) add_duty(sec, run, limits_of(v), prefix);
}

// The lowest grade among the trials that failed (0 when none did).
template <class Trials, class Failed>
double lowest_failed_grade(const Trials& trials, Failed failed) {
  double lowest = 0;
  bool any = false;
  for (const auto& t : trials)
    if (failed(t) && (!any || t.grade_percent < lowest)) lowest = t.grade_percent, any = true;
  return lowest;
}

std::string modes(int lo, int hi) { return lo == hi ? std::to_string(lo) : fmt::format("{} ... {}", lo, hi); }

// A shaded band over [t0, t1] (the sustained window).
json band(double t0, double t1) {
  return {{"type", "rect"}, {"xref", "x"}, {"yref", "paper"}, {"x0", t0}, {"x1", t1}, {"y0", 0}, {"y1", 1},
          {"fillcolor", "rgba(255, 200, 0, 0.15)"}, {"line", {{"width", 0}}}};
}

}  // namespace

void add_acceleration(Report& r, const scenarios::AccelerationResult& a, const VehicleView& v) {
  KeyTable k;
  k.add("test", fmt::format("{:.0f}-{:.0f} km/h, {}", a.from_kmh, a.to_kmh,
                            a.from_kmh > 0 ? "rolling start, kickdown after levelling" : "standing start, full pedal"));
  k.add("time, s", a.reached ? num(a.time_s, 2) : "NOT REACHED within " + num(a.time_s, 0) + " s");
  k.add("distance, m", num(a.distance_m, 1));
  k.add("mass, kg", num(a.mass_kg, 0));
  k.add("SOC start -> end", num(a.soc_start, 3) + " -> " + num(a.soc_end, 3));
  if (a.from_kmh > 0) {
    k.add("levelling before the kickdown, s", num(a.level_time_s, 1));
    k.add("lock-up at the kickdown", a.lockup_at_kickdown ? "yes" : "no");
  }
  k.add("transmission modes during the test", modes(a.min_transmission_mode, a.max_transmission_mode));
  for (std::size_t m = 0; m < a.transmission_mode_time_s.size(); ++m) k.add(fmt::format("time in transmission mode {}, s", m + 1), num(a.transmission_mode_time_s[m], 2));
  Section sec{fmt::format("Acceleration {:.0f}-{:.0f} km/h", a.from_kmh, a.to_kmh),
              "Time 0 is the first full-pedal step (a rolling start levels at the start speed before it).", {k.t}, {}};
  SeriesPlots o;
  o.trace = false;
  // The thesis' figures of the same runs: 0-100 km/h figs. 5.4 (acceleration and speed) and 5.5
  // (engine speed), 80-120 km/h figs. 5.6 and 5.7.
  const bool rolling = a.from_kmh > 0;
  o.speed_title = fmt::format("Vehicle speed and acceleration ({}; thesis fig. {})",
                              rolling ? "dashed: the start and end speeds" : "dashed: the end speed", rolling ? "5.6" : "5.4");
  o.speed_lines_kmh = {a.to_kmh};
  if (rolling) o.speed_lines_kmh.push_back(a.from_kmh);
  add_run_plots(sec, a.series, v, "accel", o);
  for (auto& f : sec.figures) {
    if (f.id == "accel-speed") {
      f.data.push_back(series(col(a.series, "time_s"), col(a.series, "acceleration_m_s2"),
                              "acceleration, m/s2", {{"yaxis", "y2"}, {"line", {{"color", "gray"}}}}));
      f.layout["yaxis2"] = {{"title", {{"text", "acceleration, m/s2"}}}, {"overlaying", "y"}, {"side", "right"}};
    }
    if (f.id == "accel-engine-speed") f.title += fmt::format(" (thesis fig. {})", rolling ? "5.7" : "5.5");
  }
  r.sections.push_back(std::move(sec));
}

void add_top_speed(Report& r, const scenarios::TopSpeedResult& t, const scenarios::PerformanceDefinition& def,
                   const VehicleView& v) {
  const auto& st = t.state;
  KeyTable k;
  k.add("top speed, km/h", t.sustained ? num(t.top_speed_kmh, 1) : "NOT SUSTAINED");
  k.add(t.sustained ? "steady after, s" : "run length, s", num(t.time_to_steady_s, 0));
  k.add("momentary peak speed, km/h", num(t.peak_speed_kmh, 1));
  k.add("mass, kg", num(t.mass_kg, 0));
  k.add("SOC start", num(t.soc_start, 3));
  k.add(fmt::format("last {:.0f} s: speed, km/h", def.sustained.window_s),
        fmt::format("{} ({} ... {})", num(st.mean_speed_kmh, 2), num(st.speed_min_kmh, 2), num(st.speed_max_kmh, 2)));
  k.add("engine power, kW (mean)", num(st.engine_mean_power_w * 1e-3, 1));
  k.add("engine reserve, kW (full load minus power, mean)", num(st.engine_reserve_w * 1e-3, 1));
  k.add("engine load, % of full load; speed, rpm", num(100.0 * st.engine_load_fraction, 1) + " %; " + num(st.engine_speed_rpm, 0));
  k.add("battery power, kW (mean, > 0 discharge)", num(st.battery_mean_w * 1e-3, 2));
  k.add("traction force against road load, N", num(st.traction_force_n, 0) + " / " + num(st.road_load_n, 0));
  k.add("SOC over the window", num(st.soc_start, 3) + " -> " + num(st.soc_end, 3));
  k.add("transmission mode at the end", std::to_string(st.transmission_mode));
  const auto& run = t.series;
  Section sec{"Top speed", "Criterion: " + t.criterion + ".", {k.t}, {}};
  SeriesPlots o;
  o.trace = false;
  o.speed_title = "Approach to the top speed (kickdown from a rolling start; dashed: the top speed)";
  if (t.sustained) o.speed_lines_kmh = {t.top_speed_kmh};
  add_time_series(sec, run, "top-speed", o);

  // The power balance over the run, and its mean over the window that decided the result.
  std::vector<double> time, engine, wheels;
  {
    const auto times = run.column("time_s"), torque = run.column("engine_torque_nm"), n = run.column("engine_speed_rpm"),
               force = run.column("traction_force_n"), speed = run.column("speed_kmh");
    for (std::size_t i = 0; i < run.size(); ++i) {
      time.push_back(times[i]);
      engine.push_back(torque[i] * n[i] / rpm_per_rad_s * 1e-3);
      wheels.push_back(force[i] * speed[i] * units::kmh_to_m_s * 1e-3);
    }
  }
  auto lines = json::array({series(time, engine, "engine (torque x speed)"), series(time, wheels, "at the wheels (traction force x speed)")});
  if (run.has("battery_power_w")) {  // a hybrid: its machines and battery
    lines.push_back(series(time, col(run, "battery_power_w", 1e-3), "battery (> 0 discharge)"));
    lines.push_back(series(time, col(run, "generator_electric_power_w", 1e-3), "generator electric"));
    lines.push_back(series(time, col(run, "traction_motor_electric_power_w", 1e-3), "traction motor electric"));
  }
  auto f = figure("top-speed-power", "Power balance: engine, machines, battery and traction power at the wheels (shaded: the window)",
                  lines, "time, s", "power, kW");
  if (!time.empty()) f.layout["shapes"] = json::array({band(time.back() - def.sustained.window_s, time.back())});
  sec.figures.push_back(std::move(f));
  const double v_m_s = st.mean_speed_kmh * units::kmh_to_m_s;
  const std::vector<std::string> names{"engine power", "engine reserve", "battery power", "traction power (force x speed)",
                                       "road-load power"};
  const std::vector<double> kw{st.engine_mean_power_w * 1e-3, st.engine_reserve_w * 1e-3, st.battery_mean_w * 1e-3,
                               st.traction_force_n * v_m_s * 1e-3, st.road_load_n * v_m_s * 1e-3};
  sec.figures.push_back(figure("top-speed-balance",
                               fmt::format("Sustained power balance, mean over the last {:.0f} s", def.sustained.window_s),
                               json::array({{{"type", "bar"}, {"x", names}, {"y", kw}, {"name", "kW"}}}), "", "power, kW"));
  add_operating_maps(sec, run, v, "top-speed", false);
  r.sections.push_back(std::move(sec));
}

void add_grade(Report& r, const scenarios::GradeResult& g, const VehicleView& v) {
  KeyTable k;
  k.add("largest grade held, %", g.grade_percent ? num(*g.grade_percent, 1) + (g.at_search_limit ? " (the search limit)" : "")
                                                 : "none (not held on the lowest grade searched)");
  k.add("speed, km/h", num(g.speed_kmh, 0));
  k.add("mass, kg", num(g.mass_kg, 0));
  k.add("SOC start", num(g.soc_start, 3));
  k.add("trials", std::to_string(g.trials.size()));
  Table trials{"Trials (bisection on the grade)",
               {"grade %", "held", "speed km/h (mean)", "min km/h", "change km/h", "battery kW (mean)", "engine reserve kW",
                "transmission mode"},
               {}};
  auto sorted = g.trials;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.grade_percent < b.grade_percent; });
  std::vector<double> gx, sp, bat;
  std::vector<std::string> color;
  for (const auto& t : sorted) {
    trials.rows.push_back({num(t.grade_percent, 2), t.held ? "held" : "not held", num(t.state.mean_speed_kmh, 2),
                           num(t.state.speed_min_kmh, 2), num(t.state.speed_change_kmh, 2), num(t.state.battery_mean_w * 1e-3, 1),
                           num(t.state.engine_reserve_w * 1e-3, 1), std::to_string(t.state.transmission_mode)});
    gx.push_back(t.grade_percent);
    sp.push_back(t.state.mean_speed_kmh);
    bat.push_back(t.state.battery_mean_w * 1e-3);
    color.push_back(t.held ? "green" : "red");
  }
  Section sec{fmt::format("Largest grade at {:.0f} km/h", g.speed_kmh), "Criterion: " + g.criterion, {k.t, trials}, {}};
  auto f = figure("grade-trials", "Trials: speed over the last window per grade (green held, red not) and battery power",
                  json::array({{{"type", "scatter"}, {"mode", "markers"}, {"name", "speed (mean over the window)"}, {"x", gx}, {"y", sp},
                                {"marker", {{"size", 9}, {"color", color}}}},
                               {{"type", "scatter"}, {"mode", "markers"}, {"name", "battery power, kW (mean)"}, {"x", gx}, {"y", bat},
                                {"yaxis", "y2"}, {"marker", {{"size", 7}, {"symbol", "diamond-open"}, {"color", "gray"}}}}}),
                  "grade, %", "speed, km/h");
  f.layout["yaxis2"] = {{"title", {{"text", "battery power, kW"}}}, {"overlaying", "y"}, {"side", "right"}};
  sec.figures.push_back(std::move(f));
  const bool held = g.grade_percent && !g.series.empty();
  const auto& run = held ? g.series : g.failing_series;
  if (!run.empty()) {
    SeriesPlots o;
    o.trace_name = "target speed";
    o.speed_title = held ? fmt::format("The run at the largest grade held, {:.1f} %", *g.grade_percent)
                         : "The run at the lowest grade tried (not held)";
    const double failing = lowest_failed_grade(g.trials, [](const auto& t) { return !t.held; });
    if (held && !g.failing_series.empty())
      o.others.push_back({fmt::format("lowest grade not held, {:.1f} %", failing), &g.failing_series});
    add_run_plots(sec, run, v, "grade", o);
  }
  r.sections.push_back(std::move(sec));
}

void add_takeoff(Report& r, const scenarios::TakeoffResult& t, const VehicleView& v) {
  KeyTable k;
  k.add("largest take-off grade, %", t.grade_percent ? num(*t.grade_percent, 1) + (t.at_search_limit ? " (the search limit)" : "")
                                                     : "none (no take-off on the lowest grade searched)");
  k.add("target", fmt::format("{:.0f} km/h within {:.0f} s", t.target_kmh, t.within_s));
  k.add("mass, kg", num(t.mass_kg, 0));
  k.add("SOC start", num(t.soc_start, 3));
  k.add("trials", std::to_string(t.trials.size()));
  Table trials{"Trials (bisection on the grade)", {"grade %", "reached", "time s"}, {}};
  auto sorted = t.trials;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.grade_percent < b.grade_percent; });
  std::vector<double> gx, time;
  std::vector<std::string> color;
  for (const auto& x : sorted) {
    trials.rows.push_back({num(x.grade_percent, 2), x.reached ? "yes" : "no", num(x.time_s, 2)});
    gx.push_back(x.grade_percent);
    time.push_back(x.time_s);
    color.push_back(x.reached ? "green" : "red");
  }
  Section sec{"Take-off grade", "Criterion: " + t.criterion, {k.t, trials}, {}};
  auto f = figure("takeoff-trials",
                  fmt::format("Trials: time to {:.0f} km/h per grade (green reached within {:.0f} s, red not: the run's length)",
                              t.target_kmh, t.within_s),
                  json::array({{{"type", "scatter"}, {"mode", "markers"}, {"name", "time"}, {"x", gx}, {"y", time},
                                {"marker", {{"size", 9}, {"color", color}}}}}),
                  "grade, %", "time, s");
  f.layout["shapes"] = json::array({hline(t.within_s)});
  sec.figures.push_back(std::move(f));
  const bool reached = t.grade_percent && !t.series.empty();
  const auto& run = reached ? t.series : t.failing_series;
  if (!run.empty()) {
    SeriesPlots o;
    o.trace = false;
    o.speed_title = reached ? fmt::format("The take-off at the largest grade, {:.1f} % (dashed: the target speed)", *t.grade_percent)
                            : "The take-off at the lowest grade tried (not reached)";
    o.speed_lines_kmh = {t.target_kmh};
    const double failing = lowest_failed_grade(t.trials, [](const auto& x) { return !x.reached; });
    if (reached && !t.failing_series.empty())
      o.others.push_back({fmt::format("lowest grade not reached, {:.1f} %", failing), &t.failing_series});
    add_run_plots(sec, run, v, "takeoff", o);
  }
  r.sections.push_back(std::move(sec));
}

}  // namespace hevsim::report
