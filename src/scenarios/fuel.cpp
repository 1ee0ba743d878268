#include "scenarios/fuel.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/data_paths.h"
#include "io/error.h"
#include "io/toml_reader.h"
#include "scenarios/scenario.h"

namespace hevsim::scenarios {

// ---------------------------------------------------------------- pure arithmetic

LinearFit fit_line(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_line: x and y differ in length");
  if (x.size() < 2) throw std::invalid_argument("fit_line: expected at least 2 points, found " + std::to_string(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) throw std::invalid_argument("fit_line: non-finite point");
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  // Centred sums: no cancellation when x is small around a large mean.
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0)) throw std::invalid_argument("fit_line: all x are equal, no slope can be fitted");
  LinearFit f;
  f.n = x.size();
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ss_res = 0;
  for (std::size_t i = 0; i < x.size(); ++i) ss_res += (y[i] - f.at(x[i])) * (y[i] - f.at(x[i]));
  f.r2 = syy > 0 ? 1.0 - ss_res / syy : 1.0;
  return f;
}

double co2_g_per_km(double fuel_l_per_100km, double co2_kg_per_l) {
  // l/100 km x kg/l = kg/100 km = 10 g/km.
  return fuel_l_per_100km * co2_kg_per_l * 10.0;
}

double FuelPoint::battery_to_fuel_energy() const {
  return fuel_energy_kj > 0 ? std::abs(battery_energy_change_kj) / fuel_energy_kj
                            : std::numeric_limits<double>::infinity();
}

nlohmann::json FuelPoint::to_json() const {
  return {{"soc_start", soc_start},
          {"soc_end", soc_end},
          {"delta_soc", delta_soc},
          {"engine_temp_start_c", engine_temp_start_c},
          {"engine_temp_end_c", engine_temp_end_c},
          {"fuel_g", fuel_g},
          {"fuel_l_per_100km", fuel_l_per_100km},
          {"co2_g_per_km", co2_g_per_km},
          {"fuel_energy_kj", fuel_energy_kj},
          {"battery_energy_change_kj", battery_energy_change_kj},
          {"battery_to_fuel_energy", fuel_energy_kj > 0 ? nlohmann::json(battery_to_fuel_energy()) : nlohmann::json()},
          {"distance_km", distance_km},
          {"cycle_distance_km", cycle_distance_km},
          {"trace_error_max_kmh", trace_error_max_kmh},
          {"energy_balance_residual", audit.residual_relative()},
          {"energy_audit", audit.to_json()}};
}

FuelPoint fuel_point(const sim::RunSummary& s, double co2_kg_per_l) {
  FuelPoint p;
  p.soc_start = s.soc_start;
  p.soc_end = s.soc_end;
  p.delta_soc = s.soc_end - s.soc_start;
  p.engine_temp_start_c = s.engine_temp_start_c;
  p.engine_temp_end_c = s.engine_temp_end_c;
  p.fuel_g = s.fuel_g;
  p.fuel_l_per_100km = s.fuel_l_per_100km;
  p.co2_g_per_km = co2_g_per_km(s.fuel_l_per_100km, co2_kg_per_l);
  p.fuel_energy_kj = s.audit.fuel_j / 1000.0;
  p.battery_energy_change_kj = s.battery_energy_change_kj;
  p.distance_km = s.distance_m / 1000.0;
  p.cycle_distance_km = s.cycle_distance_m / 1000.0;
  p.trace_error_max_kmh = s.trace_error_max_kmh;
  p.audit = s.audit;
  return p;
}

nlohmann::json R101Check::to_json() const {
  return {{"valid", valid},
          {"brackets_zero", brackets_zero},
          {"balanced_run", balanced_run >= 0 ? nlohmann::json(balanced_run) : nlohmann::json()},
          {"best_battery_to_fuel_energy", best_energy_ratio},
          {"energy_tolerance", energy_tolerance}};
}

R101Check r101_check(std::span<const FuelPoint> points, double energy_tolerance) {
  R101Check c;
  c.energy_tolerance = energy_tolerance;
  bool charging = false, discharging = false;
  c.best_energy_ratio = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    charging = charging || points[i].delta_soc > 0;
    discharging = discharging || points[i].delta_soc < 0;
    const double ratio = points[i].battery_to_fuel_energy();
    if (ratio < c.best_energy_ratio) {
      c.best_energy_ratio = ratio;
      if (ratio <= energy_tolerance) c.balanced_run = static_cast<int>(i);
    }
  }
  c.brackets_zero = charging && discharging;
  c.valid = c.brackets_zero || c.balanced_run >= 0;
  return c;
}

nlohmann::json RegressionResult::to_json() const {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : points) pts.push_back(p.to_json());
  return {{"method", "regression"},
          {"corrected_l_per_100km", corrected_l_per_100km},
          {"corrected_co2_g_per_km", corrected_co2_g_per_km},
          {"slope", vs_delta_soc.slope},
          {"intercept", vs_delta_soc.intercept},
          {"r2", vs_delta_soc.r2},
          {"slope_unit", "l/100km per unit delta SOC (soc_end - soc_start)"},
          {"energy_fit",
           {{"corrected_l_per_100km", corrected_by_energy_l_per_100km},
            {"slope_l_per_100km_per_kj", vs_battery_energy.slope},
            {"intercept", vs_battery_energy.intercept},
            {"r2", vs_battery_energy.r2}}},
          {"extrapolated", extrapolated},
          {"r101_valid", r101.valid},
          {"r101", r101.to_json()},
          {"points", pts}};
}

RegressionResult regress(std::vector<FuelPoint> points, double co2_kg_per_l, double r101_energy_tolerance) {
  RegressionResult r;
  std::sort(points.begin(), points.end(), [](const FuelPoint& a, const FuelPoint& b) { return a.soc_start < b.soc_start; });
  r.points = std::move(points);
  std::vector<double> dsoc, de, fc;
  for (const auto& p : r.points) {
    dsoc.push_back(p.delta_soc);
    de.push_back(p.battery_energy_change_kj);
    fc.push_back(p.fuel_l_per_100km);
  }
  r.vs_delta_soc = fit_line(dsoc, fc);
  r.vs_battery_energy = fit_line(de, fc);
  r.corrected_l_per_100km = r.vs_delta_soc.intercept;
  r.corrected_by_energy_l_per_100km = r.vs_battery_energy.intercept;
  r.corrected_co2_g_per_km = co2_g_per_km(r.corrected_l_per_100km, co2_kg_per_l);
  const auto [lo, hi] = std::minmax_element(dsoc.begin(), dsoc.end());
  r.extrapolated = *lo > 0 || *hi < 0;
  r.r101 = r101_check(r.points, r101_energy_tolerance);
  return r;
}

nlohmann::json MulticycleResult::to_json() const {
  nlohmann::json reps = nlohmann::json::array();
  for (const auto& x : repetitions)
    reps.push_back({{"fuel_g", x.fuel_g},
                    {"distance_km", x.distance_m / 1000.0},
                    {"fuel_l_per_100km", x.fuel_l_per_100km},
                    {"soc_start", x.soc_start},
                    {"soc_end", x.soc_end},
                    {"delta_soc", x.soc_end - x.soc_start},
                    {"engine_temp_end_c", x.engine_temp_end_c}});
  nlohmann::json j = {{"method", "multicycle"},
                      {"settled", settled},
                      {"settled_from", settled_from >= 0 ? nlohmann::json(settled_from + 1) : nlohmann::json()},
                      {"soc_tolerance", soc_tolerance},
                      {"settled_l_per_100km", settled_l_per_100km},
                      {"settled_co2_g_per_km", settled_co2_g_per_km},
                      {"settled_delta_soc", settled_delta_soc},
                      {"first_l_per_100km", first_l_per_100km},
                      {"first_co2_g_per_km", first_co2_g_per_km},
                      {"first_delta_soc", first_delta_soc},
                      {"all_l_per_100km", all_l_per_100km},
                      {"repetitions", reps}};
  if (run) j["run"] = run->to_json();
  return j;
}

MulticycleResult analyse_multicycle(std::vector<sim::RepetitionSummary> reps, double soc_tolerance,
                                    double fuel_density_g_per_l, double co2_kg_per_l) {
  if (reps.empty()) throw std::invalid_argument("analyse_multicycle: no repetitions");
  if (!(fuel_density_g_per_l > 0)) throw std::invalid_argument("analyse_multicycle: fuel density must be positive");
  MulticycleResult m;
  m.soc_tolerance = soc_tolerance;
  m.repetitions = std::move(reps);
  const auto& r = m.repetitions;
  const auto l_per_100km = [&](std::size_t from, std::size_t to) {
    double fuel_g = 0, dist_m = 0;
    for (std::size_t i = from; i < to; ++i) fuel_g += r[i].fuel_g, dist_m += r[i].distance_m;
    return dist_m > 0 ? fuel_g / fuel_density_g_per_l / (dist_m / 1e5) : 0.0;
  };
  for (std::size_t k = 1; k < r.size() && m.settled_from < 0; ++k)
    if (std::abs(r[k].soc_end - r[k - 1].soc_end) < soc_tolerance) m.settled_from = static_cast<int>(k);
  m.settled = m.settled_from >= 0;
  const std::size_t from = m.settled ? static_cast<std::size_t>(m.settled_from) : r.size() - 1;
  m.first_l_per_100km = l_per_100km(0, 1);
  m.first_delta_soc = r[0].soc_end - r[0].soc_start;
  m.settled_l_per_100km = l_per_100km(from, r.size());
  m.settled_delta_soc = r.back().soc_end - r[from].soc_start;
  m.all_l_per_100km = l_per_100km(0, r.size());
  m.first_co2_g_per_km = co2_g_per_km(m.first_l_per_100km, co2_kg_per_l);
  m.settled_co2_g_per_km = co2_g_per_km(m.settled_l_per_100km, co2_kg_per_l);
  return m;
}

nlohmann::json BalancedResult::to_json() const {
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& p : evaluations) ev.push_back({{"soc_start", p.soc_start}, {"delta_soc", p.delta_soc},
                                                  {"fuel_l_per_100km", p.fuel_l_per_100km}});
  return {{"method", "balanced"},
          {"found", found},
          {"bracketed", bracketed},
          {"soc_start", point.soc_start},
          {"delta_soc", point.delta_soc},
          {"fuel_l_per_100km", point.fuel_l_per_100km},
          {"co2_g_per_km", point.co2_g_per_km},
          {"bracket_soc", {bracket_lo, bracket_hi}},
          {"interpolated_l_per_100km", interpolated_l_per_100km ? nlohmann::json(*interpolated_l_per_100km) : nlohmann::json()},
          {"consistent", consistent},
          {"new_runs", ev},
          {"run", point.to_json()}};
}

BalancedResult find_balanced(const std::function<FuelPoint(double)>& run, std::vector<FuelPoint> seeds,
                             const BalancedSettings& st) {
  BalancedResult b;
  std::vector<FuelPoint> all = std::move(seeds);
  const auto evaluate = [&](double soc) {
    b.evaluations.push_back(run(soc));
    all.push_back(b.evaluations.back());
    return b.evaluations.back();
  };
  const auto best = [&] {
    return *std::min_element(all.begin(), all.end(), [](const FuelPoint& x, const FuelPoint& y) {
      return std::abs(x.delta_soc) < std::abs(y.delta_soc);
    });
  };
  const auto done = [&](const FuelPoint& p) { return std::abs(p.delta_soc) <= st.delta_soc_tolerance; };
  if (all.empty()) {
    evaluate(st.soc_min);
    evaluate(st.soc_max);
  }
  b.point = best();
  if (done(b.point)) {
    b.found = true;
    b.bracket_lo = b.bracket_hi = b.point.soc_start;
    return b;
  }
  // A bracket: adjacent start SOCs (sorted) where delta SOC changes sign.
  std::sort(all.begin(), all.end(), [](const FuelPoint& x, const FuelPoint& y) { return x.soc_start < y.soc_start; });
  std::optional<std::pair<FuelPoint, FuelPoint>> br;
  for (std::size_t i = 1; i < all.size() && !br; ++i)
    if ((all[i - 1].delta_soc > 0) != (all[i].delta_soc > 0)) br = {all[i - 1], all[i]};
  if (!br && b.evaluations.empty() && all.front().soc_start > st.soc_min && all.front().delta_soc < 0) {
    const auto p = evaluate(st.soc_min);  // the seeds all discharge: try the bottom of the interval
    if (p.delta_soc >= 0) br = {p, all.front()};
  }
  if (!br && b.evaluations.empty() && all.back().soc_start < st.soc_max && all.back().delta_soc > 0) {
    const auto p = evaluate(st.soc_max);
    if (p.delta_soc <= 0) br = {all.back(), p};
  }
  if (!br) {
    b.point = best();
    b.found = done(b.point);
    return b;
  }
  b.bracketed = true;
  auto [lo, hi] = *br;
  double f_lo = lo.delta_soc, f_hi = hi.delta_soc;
  int side = 0;  // Illinois: halve the stale end's value when the same end is kept twice
  double width_ref = hi.soc_start - lo.soc_start;
  int since_halved = 0;
  for (int it = 0; it < st.max_runs; ++it) {
    const double w = hi.soc_start - lo.soc_start;
    double s = lo.soc_start - f_lo * w / (f_hi - f_lo);
    // Bisect when the secant leaves the bracket, or when two secant steps have not halved
    // it (a jump in delta SOC: secant steps would crawl along one end).
    if (w <= 0.5 * width_ref) width_ref = w, since_halved = 0;
    if (!(s > lo.soc_start && s < hi.soc_start) || ++since_halved > 2) {
      s = 0.5 * (lo.soc_start + hi.soc_start);
      width_ref = w;
      since_halved = 0;
    }
    const auto p = evaluate(s);
    if (done(p)) break;
    if ((p.delta_soc > 0) == (lo.delta_soc > 0)) {
      lo = p;
      f_lo = p.delta_soc;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = p;
      f_hi = p.delta_soc;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
    if (hi.soc_start - lo.soc_start < 1e-5) break;  // delta SOC jumps across zero here
  }
  b.bracket_lo = lo.soc_start;
  b.bracket_hi = hi.soc_start;
  b.point = best();
  b.found = done(b.point);
  if (hi.delta_soc != lo.delta_soc) {
    const double fc = lo.fuel_l_per_100km + (0.0 - lo.delta_soc) * (hi.fuel_l_per_100km - lo.fuel_l_per_100km) /
                                                (hi.delta_soc - lo.delta_soc);
    b.interpolated_l_per_100km = fc;
    b.consistent = std::abs(b.point.fuel_l_per_100km - fc) <= st.interpolation_tolerance * std::abs(fc);
  }
  return b;
}

// ---------------------------------------------------------------- the fuel test matrix

std::string_view name(FuelMethod m) {
  switch (m) {
    case FuelMethod::regression: return "regression";
    case FuelMethod::multicycle: return "multicycle";
    case FuelMethod::balanced: return "balanced";
  }
  return "?";
}

FuelMethod parse_fuel_method(std::string_view s) {
  for (auto m : {FuelMethod::regression, FuelMethod::multicycle, FuelMethod::balanced})
    if (name(m) == s) return m;
  throw std::invalid_argument("unknown fuel method '" + std::string(s) + "' (expected regression, multicycle or balanced)");
}

namespace {

const std::vector<std::string> method_names{"regression", "multicycle", "balanced"};

std::vector<double> read_soc_list(io::TomlReader& t, std::string_view key) {
  auto v = t.numbers(key, io::Range{0.0, 1.0, true, true});
  if (v.size() < 2) t.fail(key, "expected at least 2 start SOCs for a regression, found " + std::to_string(v.size()));
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1])) t.fail(key, "expected strictly increasing start SOCs");
  return v;
}

std::vector<FuelMethod> read_methods(io::TomlReader& t, std::string_view key) {
  std::vector<FuelMethod> out;
  for (const auto& s : t.strings(key)) {
    if (std::find(method_names.begin(), method_names.end(), s) == method_names.end())
      t.fail(key, "expected methods among regression, multicycle, balanced, found \"" + s + "\"");
    out.push_back(parse_fuel_method(s));
  }
  if (out.empty()) t.fail(key, "expected at least one method");
  return out;
}

// The keys an entry may override, read into `s` when present.
void read_settings(io::TomlReader& t, FuelSettings& s, bool root) {
  if (t.has("soc_start")) s.soc_list = read_soc_list(t, "soc_start");
  if (t.has("methods")) s.methods = read_methods(t, "methods");
  if (root) s.r101_energy_tolerance = t.number_or("r101_energy_tolerance", s.r101_energy_tolerance, io::positive);
  if (auto mc = t.optional_table("multicycle")) {
    s.multicycle.soc_start = mc->number_or("soc_start", s.multicycle.soc_start, io::Range{0.0, 1.0, true, true});
    s.multicycle.soc_tolerance = mc->number_or("soc_tolerance", s.multicycle.soc_tolerance, io::positive);
    if (mc->has("max_repeats")) s.multicycle.max_repeats = static_cast<int>(mc->integer("max_repeats", 2, 100));
    mc->finish();
  }
  if (auto bal = t.optional_table("balanced")) {
    s.balanced.soc_min = bal->number_or("soc_min", s.balanced.soc_min, io::Range{0.0, 1.0, true, true});
    s.balanced.soc_max = bal->number_or("soc_max", s.balanced.soc_max, io::Range{0.0, 1.0, true, true});
    s.balanced.delta_soc_tolerance = bal->number_or("delta_soc_tolerance", s.balanced.delta_soc_tolerance, io::positive);
    s.balanced.interpolation_tolerance =
        bal->number_or("interpolation_tolerance", s.balanced.interpolation_tolerance, io::positive);
    if (bal->has("max_runs")) s.balanced.max_runs = static_cast<int>(bal->integer("max_runs", 1, 100));
    if (!(s.balanced.soc_max > s.balanced.soc_min)) bal->fail("soc_max", "expected soc_max > soc_min");
    bal->finish();
  }
}

std::string resolve_matrix_cycle(io::TomlReader& t, const std::filesystem::path& file) {
  const std::string c = t.string("cycle");
  const bool is_path = c.find('/') != std::string::npos || c.ends_with(".csv");
  try {
    if (is_path) {
      std::filesystem::path p = c;
      if (p.is_relative()) p = file.parent_path() / p;
      return io::resolve_cycle(p.string()).string();
    }
    io::resolve_cycle(c);
    return c;
  } catch (const io::DataError& e) {
    t.fail("cycle", e.what());
  }
}

}  // namespace

FuelMatrix parse_fuel_matrix(std::string_view text, const std::filesystem::path& file) {
  auto root = io::TomlReader::parse(text, file);
  FuelMatrix m;
  m.file = file;
  read_settings(root, m.defaults, true);
  std::set<std::string> names;
  for (auto& t : root.tables("cycle")) {
    MatrixEntry e;
    e.line = t.line();
    e.name = t.string("name");
    if (!names.insert(e.name).second) t.fail("name", "duplicate name \"" + e.name + "\"");
    e.cycle = resolve_matrix_cycle(t, file);
    e.label = t.string_or("label", e.name);
    e.engine_temp_c = t.number("engine_temp_c", io::between(-40.0, 130.0));
    e.settings = m.defaults;
    read_settings(t, e.settings, false);
    t.finish();
    m.entries.push_back(std::move(e));
  }
  if (m.entries.empty()) root.fail("cycle", "expected at least one [[cycle]] entry");
  if (root.has("combined"))
    for (auto& t : root.tables("combined")) {
      MatrixCombination c;
      c.line = t.line();
      c.name = t.string("name");
      if (!names.insert(c.name).second) t.fail("name", "duplicate name \"" + c.name + "\"");
      c.label = t.string_or("label", c.name);
      c.parts = t.strings("parts");
      for (const auto& p : c.parts)
        if (!m.find_entry(p)) t.fail("parts", "no [[cycle]] entry named \"" + p + "\"");
      c.weights = t.numbers("weights", io::positive);
      if (c.weights.size() != c.parts.size() || c.parts.empty())
        t.fail("weights", "expected one weight per part (" + std::to_string(c.parts.size()) + "), found " +
                              std::to_string(c.weights.size()));
      const double sum = std::accumulate(c.weights.begin(), c.weights.end(), 0.0);
      if (std::abs(sum - 1.0) > 1e-9) t.fail("weights", "expected weights summing to 1, found " + std::to_string(sum));
      t.finish();
      m.combinations.push_back(std::move(c));
    }
  root.finish();
  return m;
}

FuelMatrix load_fuel_matrix(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw io::DataError(file.string() + ": cannot open the fuel test matrix");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_fuel_matrix(ss.str(), file);
}

std::filesystem::path default_fuel_matrix_file() { return io::data_dir() / "tests" / "fuel_matrix.toml"; }

const MatrixEntry* FuelMatrix::find_entry(std::string_view n) const {
  for (const auto& e : entries)
    if (e.name == n) return &e;
  const MatrixEntry* by_cycle = nullptr;  // a cycle name only when exactly one entry runs it
  for (const auto& e : entries)
    if (e.cycle == n) {
      if (by_cycle) return nullptr;
      by_cycle = &e;
    }
  return by_cycle;
}

const MatrixCombination* FuelMatrix::find_combination(std::string_view n) const {
  for (const auto& c : combinations)
    if (c.name == n) return &c;
  return nullptr;
}

// ---------------------------------------------------------------- running

namespace {
sim::RunResult run_on_fresh_car(const FuelRunner& r, const cycle::DriveCycle& c, double soc_start, double engine_temp_c,
                                int repeat, bool record) {
  auto car = build_hybrid(*r.spec, r.mass_kg);
  sim::RunOptions o;
  o.dt_s = r.dt_s;
  o.soc_start = soc_start;
  o.engine_temp_c = engine_temp_c;
  o.repeat = repeat;
  o.record = record;
  return run_cycle(*car, c, o);
}
}  // namespace

sim::RunSummary FuelRunner::run(const cycle::DriveCycle& c, double soc_start, double engine_temp_c, int repeat) const {
  return run_on_fresh_car(*this, c, soc_start, engine_temp_c, repeat, false).summary;  // the corrections need the totals only
}

sim::RunResult FuelRunner::run_recorded(const cycle::DriveCycle& c, double soc_start, double engine_temp_c) const {
  return run_on_fresh_car(*this, c, soc_start, engine_temp_c, 1, true);
}

FuelPoint FuelRunner::point(const cycle::DriveCycle& c, double soc_start, double engine_temp_c) const {
  return fuel_point(run(c, soc_start, engine_temp_c), co2_kg_per_l());
}

namespace {
const components::EngineParams& engine_of(const vehicle::VehicleSpec& v) {
  if (!v.engine) throw io::DataError(v.file.string() + ": the fuel scenarios need a vehicle with an engine");
  return *v.engine;
}
}  // namespace

double FuelRunner::co2_kg_per_l() const { return engine_of(*spec).co2_kg_per_l; }
double FuelRunner::fuel_density_g_per_l() const { return engine_of(*spec).fuel_density_g_per_l; }

RegressionResult run_regression(const FuelRunner& r, const cycle::DriveCycle& c, double engine_temp_c,
                                const FuelSettings& s) {
  std::vector<FuelPoint> pts;
  for (double soc : s.soc_list) pts.push_back(r.point(c, soc, engine_temp_c));
  return regress(std::move(pts), r.co2_kg_per_l(), s.r101_energy_tolerance);
}

MulticycleResult run_multicycle(const FuelRunner& r, const cycle::DriveCycle& c, double engine_temp_c,
                                const FuelSettings& s) {
  // One run of max_repeats cycles; the settling point is found in its repetitions (the
  // cycles after it are kept: they average the settled state rather than one cycle of it).
  const auto sum = r.run(c, s.multicycle.soc_start, engine_temp_c, s.multicycle.max_repeats);
  auto m = analyse_multicycle(sum.repetitions, s.multicycle.soc_tolerance, r.fuel_density_g_per_l(), r.co2_kg_per_l());
  m.run = fuel_point(sum, r.co2_kg_per_l());
  return m;
}

BalancedResult run_balanced(const FuelRunner& r, const cycle::DriveCycle& c, double engine_temp_c,
                            const FuelSettings& s, std::vector<FuelPoint> seeds) {
  return find_balanced([&](double soc) { return r.point(c, soc, engine_temp_c); }, std::move(seeds), s.balanced);
}

nlohmann::json CycleFuelResult::to_json() const {
  nlohmann::json j = {{"name", name}, {"cycle", cycle}, {"label", label}, {"engine_temp_c", engine_temp_c}};
  if (regression) j["regression"] = regression->to_json();
  if (multicycle) j["multicycle"] = multicycle->to_json();
  if (balanced) j["balanced"] = balanced->to_json();
  return j;
}

CycleFuelResult run_fuel(const FuelRunner& r, const cycle::DriveCycle& c, const std::string& name_,
                         double engine_temp_c, const FuelSettings& s) {
  CycleFuelResult out;
  out.name = name_;
  out.cycle = c.name;
  out.engine_temp_c = engine_temp_c;
  const auto wants = [&](FuelMethod m) { return std::find(s.methods.begin(), s.methods.end(), m) != s.methods.end(); };
  if (wants(FuelMethod::regression)) out.regression = run_regression(r, c, engine_temp_c, s);
  if (wants(FuelMethod::multicycle)) out.multicycle = run_multicycle(r, c, engine_temp_c, s);
  if (wants(FuelMethod::balanced))
    out.balanced = run_balanced(r, c, engine_temp_c, s, out.regression ? out.regression->points : std::vector<FuelPoint>{});
  return out;
}

nlohmann::json CombinedFuelResult::to_json() const {
  const auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  const auto co2 = [&](const std::optional<double>& v) {
    return v ? nlohmann::json(co2_g_per_km(*v, co2_kg_per_l)) : nlohmann::json();
  };
  nlohmann::json parts_j = nlohmann::json::array();
  for (const auto& p : parts) parts_j.push_back(p.to_json());
  return {{"name", name},
          {"label", label},
          {"weights", weights},
          {"corrected_l_per_100km", opt(regression_l_per_100km)},
          {"corrected_co2_g_per_km", co2(regression_l_per_100km)},
          {"r101_valid", r101_valid},
          {"multicycle_settled_l_per_100km", opt(multicycle_settled_l_per_100km)},
          {"multicycle_first_l_per_100km", opt(multicycle_first_l_per_100km)},
          {"balanced_l_per_100km", opt(balanced_l_per_100km)},
          {"balanced_co2_g_per_km", co2(balanced_l_per_100km)},
          {"parts", parts_j}};
}

CombinedFuelResult combine(const MatrixCombination& c, std::vector<CycleFuelResult> parts, double co2_kg_per_l) {
  if (parts.size() != c.weights.size()) throw std::invalid_argument("combine: one result per part expected");
  CombinedFuelResult out;
  out.name = c.name;
  out.label = c.label;
  out.weights = c.weights;
  out.co2_kg_per_l = co2_kg_per_l;
  const auto weighted = [&](auto get) -> std::optional<double> {
    double sum = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const std::optional<double> v = get(parts[i]);
      if (!v) return std::nullopt;
      sum += c.weights[i] * *v;
    }
    return sum;
  };
  using R = const CycleFuelResult&;
  out.regression_l_per_100km = weighted([](R p) {
    return p.regression ? std::optional<double>(p.regression->corrected_l_per_100km) : std::nullopt;
  });
  out.multicycle_settled_l_per_100km = weighted([](R p) {
    return p.multicycle ? std::optional<double>(p.multicycle->settled_l_per_100km) : std::nullopt;
  });
  out.multicycle_first_l_per_100km = weighted([](R p) {
    return p.multicycle ? std::optional<double>(p.multicycle->first_l_per_100km) : std::nullopt;
  });
  out.balanced_l_per_100km = weighted([](R p) {
    return p.balanced && p.balanced->found ? std::optional<double>(p.balanced->point.fuel_l_per_100km) : std::nullopt;
  });
  out.r101_valid = std::all_of(parts.begin(), parts.end(), [](R p) { return p.regression && p.regression->r101.valid; });
  out.parts = std::move(parts);
  return out;
}

FuelSettings FuelOverrides::applied_to(FuelSettings s) const {
  if (!soc_list.empty()) {
    if (soc_list.size() < 2) throw io::DataError("soc: expected at least 2 start SOCs for a regression");
    s.soc_list = soc_list;
    std::sort(s.soc_list.begin(), s.soc_list.end());
  }
  if (!methods.empty()) s.methods = methods;
  if (soc_tolerance) s.multicycle.soc_tolerance = *soc_tolerance;
  if (multicycle_soc) s.multicycle.soc_start = *multicycle_soc;
  if (max_repeats) s.multicycle.max_repeats = *max_repeats;
  if (balanced_tolerance) s.balanced.delta_soc_tolerance = *balanced_tolerance;
  return s;
}

std::vector<FuelMethod> parse_fuel_methods(const std::vector<std::string>& names) {
  std::vector<FuelMethod> out;
  for (const auto& n : names) {
    if (n == "all") out = {FuelMethod::regression, FuelMethod::multicycle, FuelMethod::balanced};
    else out.push_back(parse_fuel_method(n));
  }
  return out;
}

FuelRequestResult run_fuel_request(const FuelRunner& r, const FuelMatrix& m, const std::string& cycle,
                                   const FuelOverrides& o) {
  auto run_entry = [&](const MatrixEntry& e) {
    const auto trace = cycle::load_cycle(io::resolve_cycle(e.cycle));
    auto res = run_fuel(r, trace, e.name, o.engine_temp_c.value_or(e.engine_temp_c), o.applied_to(e.settings));
    res.label = e.label;
    return res;
  };
  const double co2 = r.co2_kg_per_l();
  FuelRequestResult out;
  auto& j = out.json;
  if (cycle.empty()) {
    for (const auto& e : m.entries) out.entries.push_back(run_entry(e));
    for (const auto& c : m.combinations) {
      std::vector<CycleFuelResult> parts;
      for (const auto& p : c.parts)
        for (const auto& e : out.entries)
          if (e.name == p) parts.push_back(e);
      out.combined.push_back(combine(c, std::move(parts), co2));
    }
    nlohmann::json entries = nlohmann::json::array(), combined = nlohmann::json::array();
    for (const auto& e : out.entries) entries.push_back(e.to_json());
    for (const auto& c : out.combined) combined.push_back(c.to_json());
    j["matrix_file"] = m.file.string();
    j["entries"] = entries;
    j["combined"] = combined;
  } else if (const auto* c = m.find_combination(cycle)) {
    std::vector<CycleFuelResult> parts;
    for (const auto& p : c->parts) parts.push_back(run_entry(*m.find_entry(p)));
    out.combined.push_back(combine(*c, std::move(parts), co2));
    out.entries = out.combined.back().parts;
    j = out.combined.back().to_json();
  } else if (const auto* e = m.find_entry(cycle)) {
    out.entries.push_back(run_entry(*e));
    j = out.entries.back().to_json();
  } else {
    auto s = m.defaults;
    s.methods = {FuelMethod::regression};
    const auto trace = cycle::load_cycle(io::resolve_cycle(cycle));
    out.entries.push_back(run_fuel(r, trace, trace.name, o.engine_temp_c.value_or(20.0), o.applied_to(s)));
    j = out.entries.back().to_json();
  }
  j["vehicle"] = r.spec->name;
  j["dt_s"] = r.dt_s;
  return out;
}

}  // namespace hevsim::scenarios
