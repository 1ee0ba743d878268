#pragma once
// Building blocks of the report's figures, shared by the run, performance and dimensioning
// sections (internal to the report library).
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "components/engine.h"
#include "components/machine.h"
#include "report/decimate.h"
#include "report/html.h"
#include "scenarios/dimensioning.h"
#include "sim/time_series.h"

namespace hevsim::report::plot {

using nlohmann::json;
inline constexpr double rpm_per_rad_s = 30.0 / std::numbers::pi;

// A column of a run's time series, scaled.
inline std::vector<double> col(const sim::TimeSeries& ts, std::string_view name, double scale = 1.0) {
  std::vector<double> v;
  v.reserve(ts.size());
  for (double x : ts.column(name)) v.push_back(x * scale);
  return v;
}

inline json line(const std::vector<double>& x, const std::vector<double>& y, const std::string& name,
                 json extra = json::object()) {
  json t = {{"type", "scatter"}, {"mode", "lines"}, {"name", name}, {"x", x}, {"y", y}};
  t.update(extra);
  return t;
}

// A time-series line decimated for display (report/decimate.h): its shape and every turning
// point of 1 % of its range kept.
inline json series(const std::vector<double>& x, const std::vector<double>& y, const std::string& name,
                   json extra = json::object()) {
  const auto idx = decimate_for_display(x, y);
  return line(pick(x, idx), pick(y, idx), name, std::move(extra));
}

// A step line (modes, states; Plotly's shape "hv" is set here, `line_style` adds to it): the
// samples where the value changes, which draw the same steps.
inline json steps(const std::vector<double>& x, const std::vector<double>& y, const std::string& name,
                  json line_style = json::object()) {
  const auto idx = decimate_steps(y);
  line_style["shape"] = "hv";
  return line(pick(x, idx), pick(y, idx), name, {{"line", std::move(line_style)}});
}

// A cloud of operating points, one per display cell (report/decimate.h).
inline json points(const std::vector<double>& x, const std::vector<double>& y, const std::string& name,
                   json extra = json::object()) {
  const auto idx = decimate_cloud(x, y, cloud_grid_x, cloud_grid_y);
  json t = {{"type", "scattergl"}, {"mode", "markers"}, {"name", name}, {"x", pick(x, idx)}, {"y", pick(y, idx)},
            {"marker", {{"size", 3}, {"opacity", 0.5}}}};
  t.update(extra);
  return t;
}

inline Figure figure(std::string id, std::string title, json data, const std::string& xlabel, const std::string& ylabel) {
  Figure f{std::move(id), std::move(title), std::move(data), json::object()};
  f.layout = {{"xaxis", {{"title", {{"text", xlabel}}}}}, {"yaxis", {{"title", {{"text", ylabel}}}}}};
  return f;
}

// A vertical dashed marker line across the plot at x (limits on histograms).
inline json vline(double x, const std::string& color = "gray") {
  return {{"type", "line"}, {"xref", "x"}, {"yref", "paper"}, {"x0", x}, {"x1", x}, {"y0", 0}, {"y1", 1},
          {"line", {{"dash", "dash"}, {"color", color}, {"width", 1.5}}}};
}
inline json hline(double y, const std::string& color = "gray") {
  return {{"type", "line"}, {"xref", "paper"}, {"yref", "y"}, {"x0", 0}, {"x1", 1}, {"y0", y}, {"y1", y},
          {"line", {{"dash", "dash"}, {"color", color}, {"width", 1.5}}}};
}

inline std::string num(double v, int prec = 2) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, prec) : "-"; }
template <class Opt>
std::string opt(const Opt& v, int prec = 2) {
  return v ? num(*v, prec) : "-";
}

// Time step of each sample (to the next one), for time and energy weights.
inline std::vector<double> sample_dt(const sim::TimeSeries& ts) {
  std::vector<double> dt(ts.size(), 0.0);
  const auto t = ts.column("time_s");
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) dt[i] = t[i + 1] - t[i];
  return dt;
}

// The engine's fuel map as the run plots draw it: BSFC contours (g/kWh, hot map, inside the
// full-load line) and the full-load line, over speed in rpm and torque in N m.
json engine_map_traces(const components::Engine& e);
// A hybrid run's engine operating points while running and delivering torque: (rpm, N m), the
// speed the engine model evaluated the torque at (engine_operating_speed_rpm).
std::pair<std::vector<double>, std::vector<double>> engine_running_points(const sim::TimeSeries& ts);

// Operating points of one run on a machine's envelope.
struct PointSet {
  std::string name;
  std::vector<double> speed_rpm, torque_nm;
  std::string color;  // empty: Plotly's
};

// The machine's real peak and continuous torque-speed envelope (its limits_lifted switch is
// ignored: the rated envelope is drawn) with the runs' operating points.
Figure machine_envelope(const std::string& id, const std::string& title, const components::MachineParams& real,
                        const std::vector<PointSet>& runs);

// Time (s) and energy (kJ, |P| dt) per power bin: the dimensioning histograms; `limits_kw`
// are drawn as dashed lines (a machine's rated peak power, a battery's power limits).
Figure power_histogram(const std::string& id, const std::string& title, const std::vector<double>& p_kw,
                       const std::vector<double>& dt, const std::vector<double>& limits_kw = {});

// The duty table: one row per (label, duty); a battery gives a power and a current row.
Table duty_table(const std::string& title, const std::vector<std::pair<std::string, scenarios::ComponentDuty>>& rows);

}  // namespace hevsim::report::plot
