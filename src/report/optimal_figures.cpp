// The strategies against the DP bound (hevsim optimal --report, the study's optimal sections):
// the figures and the grid as tables, the quasi-static plant's simplifications, and four plots
// with one series per strategy: the SOC against time, the engine operating points on the fuel
// map, the time share of each operating mode, and the fuel figures as bars with their gaps.
#include <fmt/format.h>

#include <array>

#include "hybrid/control/modes.h"
#include "numerics/units.h"
#include "report/figures.h"
#include "report/plot.h"

namespace hevsim::report {
namespace {

using namespace plot;

// One colour per strategy in every plot of the section.
constexpr const char* dp_colour = "black";
const char* colour_of(const std::string& label) {
  if (label == "rule-based") return "#1f77b4";
  if (label == "ECMS tuned") return "#2ca02c";
  return "#d62728";  // ECMS adaptive
}

constexpr std::array<const char*, control::operating_mode_count> mode_labels{
    "electric 1 (mode 1, engine held)", "electric 2 (mode 2, engine held)", "hybrid 1 (mode 1)", "hybrid 2 (mode 2)",
    "lock-up (mode 3)"};
// The same, short enough for the bar chart's axis.
constexpr std::array<const char*, control::operating_mode_count> mode_axis{"electric 1", "electric 2", "hybrid 1", "hybrid 2",
                                                                            "lock-up"};

// A strategy's plotted run (the one from the bound's start SOC).
struct Plotted {
  std::string label;
  const optimal::RuleBasedFigure* figure;
  const sim::RunResult* run;
};

std::vector<Plotted> plotted(const optimal::Comparison& c) {
  std::vector<Plotted> out;
  for (const auto& [label, f] : c.strategies())
    if (f->run) out.push_back({label, f, &*f->run});
  return out;
}

// Time share of each operating mode, per cent of the cycle's time.
std::array<double, control::operating_mode_count> dp_mode_share(const optimal::Result& dp) {
  std::array<double, control::operating_mode_count> t{};
  double total = 0;
  for (const auto& p : dp.trajectory) {
    t[static_cast<std::size_t>(p.control.mode)] += p.stage.dt_s;
    total += p.stage.dt_s;
  }
  for (auto& x : t) x = total > 0 ? 100.0 * x / total : 0.0;
  return t;
}

std::array<double, control::operating_mode_count> run_mode_share(const sim::RunSummary& s) {
  std::array<double, control::operating_mode_count> t{};
  for (std::size_t m = 0; m < t.size() && m < s.mode_time_s.size(); ++m)
    t[m] = s.duration_s > 0 ? 100.0 * s.mode_time_s[m].second / s.duration_s : 0.0;
  return t;
}

Table figures_table(const optimal::Comparison& c) {
  const auto& dp = c.dp;
  Table t{"Fuel over the cycle: the bound and the strategies (battery-corrected to zero balance)",
          {"", "fuel g", "l/100 km", "g CO2/km", "gap to the bound %", "how", "plotted run: SOC start -> end",
           "plotted run: engine starts"},
          {}};
  t.rows.push_back({"DP minimum (the bound)", num(dp.fuel_g, 1), num(dp.fuel_l_per_100km, 3), num(dp.co2_g_per_km, 1), "0",
                    "backward dynamic programming, warm engine, quasi-static",
                    num(dp.soc_start, 4) + " -> " + num(dp.soc_end, 4), std::to_string(dp.engine_starts)});
  for (const auto& [label, f] : c.strategies()) {
    const auto* run = f->run ? &f->run->summary : nullptr;
    t.rows.push_back({label, num(f->corrected_fuel_g, 1), num(f->corrected_l_per_100km, 3),
                      num(f->corrected_co2_g_per_km, 1),
                      fmt::format("{:+.1f}", optimal::gap_percent(f->corrected_l_per_100km, dp.fuel_l_per_100km)),
                      fmt::format("{} ({} runs{}, start {:.0f} C)", f->method, f->runs, f->extrapolated ? ", extrapolated" : "",
                                  f->engine_temp_c),
                      run ? num(run->soc_start, 4) + " -> " + num(run->soc_end, 4) : "-",
                      run ? std::to_string(run->engine_starts) : "-"});
  }
  const double l_per_g = dp.fuel_g > 0 ? dp.fuel_l_per_100km / dp.fuel_g : 0.0;
  t.rows.push_back({"physical floor", num(dp.floor_g, 1), num(dp.floor_g * l_per_g, 3), "-", "-",
                    "road load, kinetic energy and auxiliaries at the engine's best efficiency, lossless regeneration", "-",
                    "-"});
  if (c.replay)
    t.rows.push_back({"DP replayed in the forward model (not corrected)", num(c.replay->fuel_g, 1), "-", "-",
                      fmt::format("{:+.1f} (fuel against the DP's own)", c.replay->error_percent),
                      "the DP's decisions through the forward model",
                      num(c.replay->soc_start, 4) + " -> " + num(c.replay->soc_end, 4),
                      std::to_string(c.replay->engine_starts)});
  if (c.tuning)
    t.rows.push_back({"ECMS factor", "-", "-", "-", "-",
                      fmt::format("s = {:.4f} by bisection ({} runs: SOC {:.4f} -> {:.4f}){}", c.tuning->s, c.tuning->runs,
                                  c.tuning->soc_start, c.tuning->soc_end, c.tuning->found ? "" : ", NOT within the tolerance"),
                      "-", "-"});
  const auto bad = c.above_bound();
  std::string above;
  for (const auto& b : bad) above += (above.empty() ? "" : ", ") + b;
  t.rows.push_back({"check: the bound below every strategy", "-", "-", "-", "-",
                    bad.empty() ? std::string("yes") : "NO: above the bound: " + above, "-", "-"});
  return t;
}

Table grid_table(const optimal::Result& dp) {
  const auto& g = dp.grid;
  Table t{"The DP's grid", {"", "value"}, {}};
  auto add = [&](std::string k, std::string v) { t.rows.push_back({std::move(k), std::move(v)}); };
  add("grid file", g.file.empty() ? std::string("(built in code)") : g.file.filename().string());
  add("SOC nodes", fmt::format("{:.3f} ... {:.3f}, step {:.5f} ({} nodes)", g.soc_min, g.soc_max, dp.soc_step, dp.soc_nodes));
  add("engine operating points", fmt::format("{} speeds x {} torques", g.engine_speed_points, g.engine_torque_points));
  add("generator torques (one equation, two machines)", std::to_string(g.split_points));
  add("friction-brake shares", std::to_string(g.brake_fraction_points));
  add("fuel per engine start, g", g.engine_start_g > 0 ? num(g.engine_start_g, 2) : "0 (free)");
  add("engine speed bins in the state (its changes charged), g of the minimum",
      g.engine_speed_bins > 0 ? fmt::format("{}, {}", g.engine_speed_bins, num(dp.inertia_cost_g, 1)) : "0 (changes free)");
  add("stages", fmt::format("{} (the cycle's samples)", dp.stages));
  add("controls per stage: generated / kept after pruning", num(dp.mean_controls, 0) + " / " + num(dp.mean_kept, 0));
  add("cost-to-go at the start SOC (backward pass), g", num(dp.cost_to_go_g, 1));
  add("threads, solve time", fmt::format("{}, {:.2f} s", dp.threads, dp.solve_s));
  return t;
}

Table mode_table(const optimal::Comparison& c, const std::vector<Plotted>& runs) {
  Table t{"Time share of each operating mode, % of the cycle (DP: its stages; strategies: the plotted run)",
          {"mode"},
          {}};
  t.header.push_back("DP");
  for (const auto& p : runs) t.header.push_back(p.label);
  const auto dp = dp_mode_share(c.dp);
  std::vector<std::array<double, control::operating_mode_count>> shares;
  for (const auto& p : runs) shares.push_back(run_mode_share(p.run->summary));
  for (std::size_t m = 0; m < mode_labels.size(); ++m) {
    std::vector<std::string> row{mode_labels[m], num(dp[m], 1)};
    for (const auto& s : shares) row.push_back(num(s[m], 1));
    t.rows.push_back(std::move(row));
  }
  return t;
}

Figure soc_figure(const std::string& id, const optimal::Comparison& c, const std::vector<Plotted>& runs) {
  std::vector<double> t, soc;
  for (const auto& p : c.dp.trajectory) t.push_back(p.stage.time_s), soc.push_back(p.soc_start);
  if (!c.dp.trajectory.empty()) {
    const auto& last = c.dp.trajectory.back();
    t.push_back(last.stage.time_s + last.stage.dt_s);
    soc.push_back(last.soc_end);
  }
  json data = json::array({line(t, soc, "DP", {{"line", {{"color", dp_colour}, {"width", 2.5}}}})});
  for (const auto& p : runs)
    data.push_back(series(col(p.run->series, "time_s"), col(p.run->series, "soc"), p.label,
                          {{"line", {{"color", colour_of(p.label)}}}}));
  return figure(id,
                fmt::format("SOC against time from SOC {:.2f}: the DP's optimal trajectory and each strategy's run (before "
                            "the battery correction)",
                            c.dp.soc_start),
                data, "time, s", "SOC, -");
}

Figure engine_figure(const std::string& id, const optimal::Comparison& c, const components::Engine& engine,
                     const std::vector<Plotted>& runs) {
  json data = engine_map_traces(engine);
  std::vector<double> w, tq;
  for (const auto& p : c.dp.trajectory)
    if (p.control.fuel_on && p.control.engine_torque_nm > 0)
      w.push_back(p.control.engine_speed_rad_s * units::rad_s_to_rpm), tq.push_back(p.control.engine_torque_nm);
  data.push_back(points(w, tq, "DP", {{"marker", {{"size", 7}, {"color", dp_colour}, {"symbol", "x"}, {"opacity", 0.6}}}}));
  for (const auto& p : runs) {
    const auto [sw, st] = engine_running_points(p.run->series);
    data.push_back(points(sw, st, p.label, {{"marker", {{"size", 4}, {"color", colour_of(p.label)}, {"opacity", 0.4}}}}));
  }
  auto f = figure(id,
                  "Engine operating points of each strategy on the fuel map (BSFC contours of the hot map, full-load line; "
                  "DP: one point per stage with fuel)",
                  data, "engine speed, rpm", "engine torque, N m");
  f.layout["legend"] = {{"orientation", "h"}, {"y", -0.2}};  // clear of the colour bar
  return f;
}

Figure mode_figure(const std::string& id, const optimal::Comparison& c, const std::vector<Plotted>& runs) {
  json x = json::array();
  for (const char* m : mode_axis) x.push_back(m);
  auto bars = [&](const std::string& name, const std::array<double, control::operating_mode_count>& share, const char* colour) {
    return json{{"type", "bar"}, {"name", name}, {"x", x}, {"y", share}, {"marker", {{"color", colour}}}};
  };
  json data = json::array({bars("DP", dp_mode_share(c.dp), dp_colour)});
  for (const auto& p : runs) data.push_back(bars(p.label, run_mode_share(p.run->summary), colour_of(p.label)));
  auto f = figure(id, "Mode use: time share of each operating mode (electric: the engine held; modes 1, 2 and lock-up)", data, "",
                  "time, % of the cycle");
  f.layout["barmode"] = "group";
  return f;
}

Figure fuel_figure(const std::string& id, const optimal::Comparison& c) {
  const auto& dp = c.dp;
  auto bar = [](const std::string& name, double l, const std::string& text, const char* colour) {
    return json{{"type", "bar"},          {"name", name},          {"x", json::array({name})}, {"y", json::array({l})},
                {"text", json::array({text})}, {"textposition", "outside"}, {"marker", {{"color", colour}}}};
  };
  json data = json::array({bar("DP", dp.fuel_l_per_100km, fmt::format("{:.3f} (bound)", dp.fuel_l_per_100km), dp_colour)});
  for (const auto& [label, f] : c.strategies())
    data.push_back(bar(label, f->corrected_l_per_100km,
                       fmt::format("{:.3f}, {:+.1f} %", f->corrected_l_per_100km,
                                   optimal::gap_percent(f->corrected_l_per_100km, dp.fuel_l_per_100km)),
                       colour_of(label)));
  auto f = figure(id, "Fuel: the DP bound and each strategy's battery-corrected figure, with its gap to the bound (dashed: the "
                      "physical floor)",
                  data, "", "fuel, l/100 km");
  f.layout["barmode"] = "overlay";  // one bar per category: full width, none hidden
  if (dp.fuel_g > 0) f.layout["shapes"] = json::array({hline(dp.floor_g * dp.fuel_l_per_100km / dp.fuel_g)});
  f.layout["yaxis"]["rangemode"] = "tozero";
  return f;
}

}  // namespace

void add_optimal(Report& r, const optimal::Comparison& c, const components::Engine& engine, const std::string& prefix) {
  const auto runs = plotted(c);
  Section sec{fmt::format("Optimal fuel bound and strategies: {} on {}", c.dp.vehicle, c.dp.cycle),
              fmt::format("The least fuel over the cycle for a battery that ends where it started (SOC {:.2f}), by dynamic "
                          "programming on a quasi-static plant built from the forward model's components, beside the "
                          "battery-corrected figures of the strategies on the same cycle. The plots show each strategy's run "
                          "from the same start SOC (the regression's run there, before the correction).",
                          c.dp.soc_start),
              {figures_table(c), grid_table(c.dp)},
              {}};
  Table simp{"Quasi-static simplifications against the forward model (so the figure is a bound, not a prediction)",
             {"simplification"},
             {}};
  for (auto& s : optimal::simplifications(c.dp)) simp.rows.push_back({std::move(s)});
  sec.tables.push_back(std::move(simp));
  sec.tables.push_back(mode_table(c, runs));
  sec.figures.push_back(soc_figure(prefix + "-soc", c, runs));
  sec.figures.push_back(engine_figure(prefix + "-engine-map", c, engine, runs));
  sec.figures.push_back(mode_figure(prefix + "-mode-use", c, runs));
  sec.figures.push_back(fuel_figure(prefix + "-fuel", c));
  r.sections.push_back(std::move(sec));
}

}  // namespace hevsim::report
