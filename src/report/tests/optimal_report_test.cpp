// The optimal section of a report (report::add_optimal, hevsim optimal --report and the study):
// its four figures draw one series per strategy, from the runs the comparison recorded (the
// SOC from the bound's start SOC to the run's end, engine points within the full-load line,
// mode shares covering the cycle, the fuel bars at the figures); recording the start run leaves
// the battery-corrected figure bit for bit as it was. The first ECE-15 on a coarse grid with a
// short regression keeps it within seconds (also under the sanitizers).
// GCC 12 at -O3 reports a null dereference inside nlohmann::json's string conversion where the
// value is known to be a string (a false positive of the inlined variant access).
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "cycle/drive_cycle.h"
#include "numerics/units.h"
#include "optimal/comparison.h"
#include "report/figures.h"
#include "report/html.h"
#include "vehicle/vehicle.h"

namespace hevsim::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const fs::path kData = HEVSIM_TEST_DATA_DIR;

const vehicle::VehicleSpec& spec() {
  static const auto s = vehicle::load_vehicle(kData / "vehicles" / "reference-hev" / "vehicle.toml");
  return s;
}

// The first ECE-15 (195 s) of the shipped EC city cycle.
const cycle::DriveCycle& ece15() {
  static const auto first = [] {
    auto c = cycle::load_cycle(kData / "cycles" / "ece15x4.csv");
    std::size_t n = 0;
    while (n < c.time_s.size() && c.time_s[n] <= 195.0) ++n;
    c.time_s.resize(n);
    c.speed_m_s.resize(n);
    if (!c.grade.empty()) c.grade.resize(n);
    c.name = "ece15";
    return c;
  }();
  return first;
}

// The optimal tests' coarse grid (src/optimal/tests/coarse_grid.toml).
optimal::GridSettings coarse() {
  static const optimal::GridSettings g = optimal::load_grid(HEVSIM_COARSE_GRID);
  return g;
}

scenarios::FuelSettings short_regression() {
  scenarios::FuelSettings s;
  s.soc_list = {0.55, 0.6, 0.65};
  return s;
}

const optimal::Comparison& comparison() {
  static const auto c = [] {
    optimal::ComparisonOptions o;
    o.record = true;
    o.fuel = short_regression();
    o.tuning.max_runs = 8;
    return optimal::compare_strategies(spec(), ece15(), 0.6, coarse(), o);
  }();
  return c;
}

// The figures' data embedded in the rendered report (what the browser draws), by id.
json figures_of(const Report& r) {
  const auto html = render_html(r, "/* Plotly */");
  const std::string open = "<script type=\"application/json\" id=\"hevsim-data\">";
  const auto a = html.find(open) + open.size();
  const auto doc = json::parse(html.substr(a, html.find("</script>", a) - a));
  json by_id = json::object();
  for (const auto& f : doc["figures"]) by_id[f["id"].get<std::string>()] = f;
  return by_id;
}

std::vector<std::string> names(const json& fig, const std::string& type = "") {
  std::vector<std::string> out;
  for (const auto& t : fig["data"])
    if (t.contains("name") && (type.empty() || t.value("type", "") == type)) out.push_back(t["name"].get<std::string>());
  return out;
}

const json* trace(const json& fig, const std::string& name) {
  for (const auto& t : fig["data"])
    if (t.value("name", "") == name) return &t;
  return nullptr;
}

const std::vector<std::string> kStrategies{"DP", "rule-based", "ECMS tuned", "ECMS adaptive"};

TEST(OptimalReport, FourFiguresWithOneSeriesPerStrategyFromTheRecordedRuns) {
  const auto& c = comparison();
  ASSERT_TRUE(c.rule_based && c.ecms_tuned && c.ecms_adaptive);
  Report r{"t", "", {}, {}};
  const components::Engine engine(*spec().engine);
  add_optimal(r, c, engine, "opt");
  ASSERT_EQ(r.sections.size(), 1u);
  EXPECT_EQ(r.figure_ids(), (std::vector<std::string>{"opt-soc", "opt-engine-map", "opt-mode-use", "opt-fuel"}));
  const auto figs = figures_of(r);

  // SOC: the DP's trajectory from the start SOC to its end, each strategy's run from the same
  // start to that run's own end.
  const auto& soc = figs["opt-soc"];
  EXPECT_EQ(names(soc), kStrategies);
  const auto& dp_soc = *trace(soc, "DP");
  EXPECT_NEAR(dp_soc["y"].front().get<double>(), 0.6, 1e-6);
  EXPECT_NEAR(dp_soc["y"].back().get<double>(), c.dp.soc_end, 1e-5);
  EXPECT_GE(dp_soc["y"].back().get<double>(), 0.6 - 1e-6);  // the terminal set: SOC_N >= SOC_0
  EXPECT_NEAR(dp_soc["x"].back().get<double>(), ece15().duration_s(), 1e-9);
  for (const auto& [label, f] : c.strategies()) {
    const auto& t = *trace(soc, label);
    EXPECT_NEAR(t["y"].front().get<double>(), 0.6, 1e-6) << label;
    EXPECT_NEAR(t["y"].back().get<double>(), f->run->summary.soc_end, 2e-5) << label;
  }

  // Engine map: the BSFC contours and the full-load line, then one cloud per strategy, every
  // point within the full-load line (the DP's included: its controls are the engine's own).
  const auto& map = figs["opt-engine-map"];
  EXPECT_EQ(names(map, "scattergl"), kStrategies);
  EXPECT_NE(trace(map, "full load"), nullptr);
  for (const auto& name : kStrategies) {
    const auto& t = *trace(map, name);
    if (name == "DP") {
      ASSERT_FALSE(t["x"].empty()) << "the bound burnt fuel without an engine point";
    }
    for (std::size_t i = 0; i < t["x"].size(); ++i) {
      const double w = t["x"][i].get<double>() / units::rad_s_to_rpm;
      EXPECT_LE(t["y"][i].get<double>(), engine.max_torque_nm(w) * (1 + 1e-4) + 1e-6) << name << " at " << t["x"][i];
    }
  }

  // Mode use: five operating modes per strategy, the shares covering the whole cycle.
  const auto& modes = figs["opt-mode-use"];
  EXPECT_EQ(names(modes, "bar"), kStrategies);
  for (const auto& name : kStrategies) {
    const auto& y = (*trace(modes, name))["y"];
    ASSERT_EQ(y.size(), 5u) << name;
    double sum = 0;
    for (const auto& v : y) sum += v.get<double>();
    EXPECT_NEAR(sum, 100.0, 0.01) << name;
  }

  // Fuel: one bar per strategy at its figure, labelled with its gap to the bound.
  const auto& fuel = figs["opt-fuel"];
  EXPECT_EQ(names(fuel, "bar"), kStrategies);
  EXPECT_NEAR((*trace(fuel, "DP"))["y"][0].get<double>(), c.dp.fuel_l_per_100km, 1e-5);
  for (const auto& [label, f] : c.strategies()) {
    const auto& t = *trace(fuel, label);
    EXPECT_NEAR(t["y"][0].get<double>(), f->corrected_l_per_100km, 1e-5) << label;
    const auto gap = fmt::format("{:+.1f} %", optimal::gap_percent(f->corrected_l_per_100km, c.dp.fuel_l_per_100km));
    EXPECT_NE(t["text"][0].get<std::string>().find(gap), std::string::npos) << t["text"][0];
  }

  // The tables: the figures, the grid used and the simplifications stated.
  std::vector<std::string> titles;
  for (const auto& t : r.sections[0].tables) titles.push_back(t.title);
  ASSERT_EQ(titles.size(), 4u);
  EXPECT_EQ(titles[1], "The DP's grid");
  EXPECT_NE(titles[2].find("Quasi-static simplifications"), std::string::npos);
  EXPECT_EQ(r.sections[0].tables[2].rows.size(), optimal::simplifications(c.dp).size());
}

TEST(OptimalReport, RecordingTheStartRunLeavesTheCorrectedFigureBitForBit) {
  const auto s = short_regression();
  const auto plain = optimal::rule_based(spec(), ece15(), std::nullopt, std::nullopt, s);
  EXPECT_FALSE(plain.run);
  // At one of the regression's start SOCs: that run, recorded.
  const auto at = optimal::rule_based(spec(), ece15(), std::nullopt, std::nullopt, s, 0.6);
  ASSERT_TRUE(at.run);
  EXPECT_EQ(at.corrected_l_per_100km, plain.corrected_l_per_100km);
  EXPECT_EQ(at.runs, s.soc_list.size());
  EXPECT_EQ(at.run->summary.soc_start, 0.6);
  EXPECT_FALSE(at.run->series.empty());
  EXPECT_EQ(at.run->series.column("soc").back(), at.run->summary.soc_end);
  // Between them: one run more, beside the regression (which it does not enter).
  const auto between = optimal::rule_based(spec(), ece15(), std::nullopt, std::nullopt, s, 0.62);
  ASSERT_TRUE(between.run);
  EXPECT_EQ(between.run->summary.soc_start, 0.62);
  EXPECT_EQ(between.corrected_l_per_100km, plain.corrected_l_per_100km);
  EXPECT_EQ(between.runs, s.soc_list.size());
}

}  // namespace
}  // namespace hevsim::report
