// The comparison section (hevsim compare --report, the study): the figures of every car with
// the differences against the first, as a table and as grouped bar charts, and the cars'
// energy flows side by side.
#include <fmt/format.h>

#include "report/figures.h"
#include "report/plot.h"

namespace hevsim::report {
namespace {

using namespace plot;
using scenarios::PerformanceFigures;
using scenarios::VehicleComparison;

struct Row {
  std::string what, axis;  // the table's name, the bar chart's category
  std::vector<std::optional<double>> values;
  int digits = 1;
};

std::vector<Row> fuel_rows(const std::vector<VehicleComparison>& vs) {
  std::vector<Row> rows;
  for (std::size_t c = 0; c < vs.front().cycles.size(); ++c) {
    Row r{vs.front().cycles[c].label + ", l/100 km (hybrid: battery-corrected)", vs.front().cycles[c].name, {}, 2};
    for (const auto& v : vs) r.values.emplace_back(v.cycles[c].corrected_l_per_100km.value_or(v.cycles[c].fuel_l_per_100km));
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<Row> performance_rows(const std::vector<VehicleComparison>& vs) {
  std::vector<Row> rows;
  auto perf = [&](const std::string& what, const std::string& axis, std::optional<double> PerformanceFigures::*m) {
    Row r{what, axis, {}, 1};
    for (const auto& v : vs) r.values.push_back(v.performance.*m);
    rows.push_back(std::move(r));
  };
  perf("0-100 km/h, s", "0-100 km/h", &PerformanceFigures::accel_0_100_s);
  perf("80-120 km/h, s", "80-120 km/h", &PerformanceFigures::accel_80_120_s);
  perf("top speed, km/h", "top speed", &PerformanceFigures::top_speed_kmh);
  perf("gradient held at 90 km/h, %", "held at 90 km/h", &PerformanceFigures::grade_at_90_percent);
  perf("take-off gradient, %", "take-off", &PerformanceFigures::takeoff_grade_percent);
  return rows;
}

std::optional<double> difference_percent(const Row& r, std::size_t i) {
  const auto& a = r.values.front();
  const auto& b = r.values[i];
  if (!a || !b || *a == 0.0) return std::nullopt;
  return 100.0 * (*b - *a) / *a;
}

json value(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }

// One bar trace per vehicle over the rows' categories (a figure not reached: no bar).
Figure grouped_bars(const std::string& id, const std::string& title, const std::vector<VehicleComparison>& vs,
                    const std::vector<Row>& rows, const std::string& ylabel) {
  json data = json::array();
  for (std::size_t i = 0; i < vs.size(); ++i) {
    json x = json::array(), y = json::array();
    for (const auto& r : rows) x.push_back(r.axis), y.push_back(value(r.values[i]));
    data.push_back({{"type", "bar"}, {"name", vs[i].name}, {"x", x}, {"y", y}});
  }
  auto f = figure(id, title, data, "", ylabel);
  f.layout["barmode"] = "group";
  return f;
}

}  // namespace

void add_comparison(Report& r, const std::vector<VehicleComparison>& vs) {
  if (vs.empty()) return;
  const auto fuel = fuel_rows(vs);
  const auto perf = performance_rows(vs);
  Table t{"Fuel and performance", {"figure"}, {}};
  for (const auto& v : vs) t.header.push_back(fmt::format("{} ({}, {:.0f} kg)", v.name, v.architecture, v.performance.mass_kg));
  for (std::size_t i = 1; i < vs.size(); ++i) t.header.push_back(vs[i].name + " against " + vs.front().name + ", %");
  for (const auto* rows : {&fuel, &perf})
    for (const auto& row : *rows) {
      std::vector<std::string> cells{row.what};
      for (const auto& x : row.values) cells.push_back(opt(x, row.digits));
      for (std::size_t i = 1; i < vs.size(); ++i) {
        const auto d = difference_percent(row, i);
        cells.push_back(d ? fmt::format("{:+.1f}", *d) : "-");
      }
      t.rows.push_back(std::move(cells));
    }
  std::string sources;
  for (const auto& v : vs) sources += fmt::format("{}{}: {}", sources.empty() ? "" : "; ", v.name, v.performance.source);
  Section sec{"Comparison of the cars",
              "The same fuel cycles (data/tests/fuel_matrix.toml, hybrids corrected to zero battery balance by the SOC "
              "regression) and performance tests on every car, each at its own test mass; differences against " +
                  vs.front().name + " (fuel and times: more is worse; speed and gradients: more is better). Performance: " +
                  sources + ".",
              {t},
              {}};
  sec.figures.push_back(grouped_bars("compare-fuel", "Fuel per cycle (hybrid: battery-corrected)", vs, fuel, "fuel, l/100 km"));
  if (vs.size() > 1) {
    std::vector<Row> all = fuel;
    all.insert(all.end(), perf.begin(), perf.end());
    json data = json::array();
    for (std::size_t i = 1; i < vs.size(); ++i) {
      json x = json::array(), y = json::array();
      for (const auto& row : all) x.push_back(row.axis), y.push_back(value(difference_percent(row, i)));
      data.push_back({{"type", "bar"}, {"name", vs[i].name}, {"x", x}, {"y", y}});
    }
    auto f = figure("compare-difference", fmt::format("Differences against {}, %", vs.front().name), data, "",
                    "difference, %");
    f.layout["barmode"] = "group";
    sec.figures.push_back(std::move(f));
  }
  sec.figures.push_back(grouped_bars("compare-acceleration", "Acceleration times", vs, {perf[0], perf[1]}, "time, s"));
  sec.figures.push_back(grouped_bars("compare-top-speed", "Top speed", vs, {perf[2]}, "speed, km/h"));
  sec.figures.push_back(grouped_bars("compare-gradient", "Gradients: held at 90 km/h and take-off", vs, {perf[3], perf[4]},
                                     "gradient, %"));
  r.sections.push_back(std::move(sec));

  Section flows{"Energy flows of the cars side by side",
                "Per cycle, each car's run (a hybrid's from the multicycle start SOC, before the battery correction): "
                "where the fuel's energy went, in kJ and as a share of that car's fuel energy; the names are those of "
                "the energy-flow Sankey of a cycle report.",
                {},
                {}};
  for (std::size_t c = 0; c < vs.front().cycles.size(); ++c) {
    std::vector<std::pair<std::string, const sim::EnergyAudit*>> runs;
    for (const auto& v : vs)
      if (v.cycles[c].audit) runs.emplace_back(v.name, &*v.cycles[c].audit);
    if (runs.size() == vs.size())
      flows.tables.push_back(audit_table("Energy flows on " + vs.front().cycles[c].label, runs));
  }
  if (!flows.tables.empty()) r.sections.push_back(std::move(flows));
}

}  // namespace hevsim::report
