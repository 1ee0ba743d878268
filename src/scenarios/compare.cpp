#include "scenarios/compare.h"

#include <cmath>

#include <fmt/format.h>

#include "cycle/drive_cycle.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "numerics/units.h"
#include "scenarios/fuel.h"
#include "scenarios/performance.h"
#include "conventional/simulation.h"

namespace hevsim::scenarios {

namespace {

nlohmann::json opt(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); }

std::unique_ptr<conventional::ConventionalVehicle> build_conventional(const vehicle::VehicleSpec& spec) {
  return conventional::ConventionalVehicle::build(spec);
}

CycleFigures conventional_cycle(const vehicle::VehicleSpec& spec, const MatrixEntry& e, const cycle::DriveCycle& c,
                                const CompareSettings& s) {
  auto car = build_conventional(spec);
  sim::RunOptions o;
  o.dt_s = s.dt_s;
  o.engine_temp_c = e.engine_temp_c;
  o.record = false;
  const auto r = run_cycle(*car, c, o).summary;
  CycleFigures f;
  f.fuel_l_per_100km = r.fuel_l_per_100km;
  f.co2_g_per_km = r.co2_g_per_km;
  f.distance_error_percent = 100.0 * (r.distance_m / r.cycle_distance_m - 1.0);
  f.trace_error_max_kmh = r.trace_error_max_kmh;
  f.energy_residual = r.audit.residual_relative();
  f.max_engine_speed_rpm = r.details.value("max_engine_speed_rpm", 0.0);
  f.audit = r.audit;
  return f;
}

CycleFigures hybrid_cycle(const vehicle::VehicleSpec& spec, const MatrixEntry& e, const cycle::DriveCycle& c,
                          const CompareSettings& s) {
  FuelRunner runner;
  runner.spec = &spec;
  runner.dt_s = s.dt_s;
  const auto p = runner.point(c, e.settings.multicycle.soc_start, e.engine_temp_c);
  CycleFigures f;
  f.fuel_l_per_100km = p.fuel_l_per_100km;
  f.co2_g_per_km = p.co2_g_per_km;
  f.distance_error_percent = 100.0 * (p.distance_km / p.cycle_distance_km - 1.0);
  f.trace_error_max_kmh = p.trace_error_max_kmh;
  f.energy_residual = p.audit.residual_relative();
  f.audit = p.audit;
  if (s.hybrid_correction) {
    const auto reg = run_regression(runner, c, e.engine_temp_c, e.settings);
    f.corrected_l_per_100km = reg.corrected_l_per_100km;
    f.corrected_co2_g_per_km = reg.corrected_co2_g_per_km;
  }
  return f;
}

}  // namespace

PerformanceFigures vehicle_performance(const vehicle::VehicleSpec& spec, const CompareSettings& s) {
  // The tests of scenarios/performance.h (hevsim perf), the same for every architecture, with
  // the data file's definitions and default conditions (test mass, its start SOC and engine
  // temperature).
  const auto def = load_performance_definition(default_performance_file());
  auto c = default_conditions(spec, def);
  c.dt_s = s.dt_s;
  PerformanceFigures p;
  p.mass_kg = c.mass_kg > 0 ? c.mass_kg : spec.body.test_mass_kg;
  p.source = "scenarios/performance.h (hevsim perf, " + def.file.filename().string() + ")";
  auto accel = [&](double from, double to) -> std::optional<double> {
    const auto r = run_acceleration(spec, def, c, from, to);
    return r.reached ? std::optional<double>(r.time_s) : std::nullopt;
  };
  p.accel_0_100_s = accel(def.acceleration.standing_from_kmh, def.acceleration.standing_to_kmh);
  p.accel_80_120_s = accel(def.acceleration.rolling_from_kmh, def.acceleration.rolling_to_kmh);
  const auto top = run_top_speed(spec, def, c);
  if (top.sustained) p.top_speed_kmh = top.top_speed_kmh;
  p.grade_at_90_percent = run_grade_at_speed(spec, def, c, def.grade.speed_kmh).grade_percent;
  p.takeoff_grade_percent = run_takeoff(spec, def, c).grade_percent;
  return p;
}

VehicleComparison compare_vehicle(const vehicle::VehicleSpec& spec, const CompareSettings& s) {
  const bool conventional = spec.architecture == vehicle::Architecture::conventional;
  const FuelMatrix matrix = load_fuel_matrix(default_fuel_matrix_file());
  VehicleComparison out;
  out.name = spec.name;
  out.architecture = vehicle::to_string(spec.architecture);
  for (const auto& name : s.cycles) {
    if (const auto* e = matrix.find_entry(name)) {
      const auto c = cycle::load_cycle(io::resolve_cycle(e->cycle));
      CycleFigures f = conventional ? conventional_cycle(spec, *e, c, s) : hybrid_cycle(spec, *e, c, s);
      f.name = e->name;
      f.label = e->label;
      f.cycle = e->cycle;
      f.engine_temp_c = e->engine_temp_c;
      out.cycles.push_back(f);
    } else if (const auto* comb = matrix.find_combination(name)) {
      // Weighted by fuel per distance over parts already run.
      CycleFigures f;
      f.name = comb->name;
      f.label = comb->label;
      f.cycle = "combination";
      bool all = true, all_corrected = true;
      double corr = 0.0, corr_co2 = 0.0;
      for (std::size_t i = 0; i < comb->parts.size(); ++i) {
        const CycleFigures* part = nullptr;
        for (const auto& c : out.cycles)
          if (c.name == comb->parts[i]) part = &c;
        if (!part) {
          all = false;
          break;
        }
        const double w = comb->weights[i];
        f.fuel_l_per_100km += w * part->fuel_l_per_100km;
        f.co2_g_per_km += w * part->co2_g_per_km;
        f.trace_error_max_kmh = std::max(f.trace_error_max_kmh, part->trace_error_max_kmh);
        f.max_engine_speed_rpm = std::max(f.max_engine_speed_rpm, part->max_engine_speed_rpm);
        if (part->corrected_l_per_100km) {
          corr += w * *part->corrected_l_per_100km;
          corr_co2 += w * part->corrected_co2_g_per_km.value_or(0.0);
        } else {
          all_corrected = false;
        }
      }
      if (!all) throw io::DataError("compare: " + name + ": list its parts before it (" + comb->parts.front() + ", ...)");
      if (all_corrected && !conventional) {
        f.corrected_l_per_100km = corr;
        f.corrected_co2_g_per_km = corr_co2;
      }
      out.cycles.push_back(f);
    } else {
      throw io::DataError(matrix.file.string() + ": no cycle entry or combination named \"" + name + "\"");
    }
  }
  out.performance = vehicle_performance(spec, s);
  return out;
}

nlohmann::json CycleFigures::to_json() const {
  nlohmann::json j = {{"label", label},
                      {"cycle", cycle},
                      {"engine_temp_c", engine_temp_c},
                      {"fuel_l_per_100km", fuel_l_per_100km},
                      {"co2_g_per_km", co2_g_per_km},
                      {"distance_error_percent", distance_error_percent},
                      {"trace_error_max_kmh", trace_error_max_kmh},
                      {"energy_balance_residual", energy_residual}};
  if (corrected_l_per_100km) {
    j["corrected_l_per_100km"] = *corrected_l_per_100km;
    j["corrected_co2_g_per_km"] = opt(corrected_co2_g_per_km);
  }
  if (max_engine_speed_rpm > 0) j["max_engine_speed_rpm"] = max_engine_speed_rpm;
  if (audit) j["energy_audit"] = audit->to_json();
  return j;
}

nlohmann::json PerformanceFigures::to_json() const {
  return {{"mass_kg", mass_kg},
          {"accel_0_100_s", opt(accel_0_100_s)},
          {"accel_80_120_s", opt(accel_80_120_s)},
          {"top_speed_kmh", opt(top_speed_kmh)},
          {"grade_at_90_percent", opt(grade_at_90_percent)},
          {"takeoff_grade_percent", opt(takeoff_grade_percent)},
          {"source", source}};
}

nlohmann::json VehicleComparison::to_json() const {
  nlohmann::json cycles_json = nlohmann::json::object();
  for (const auto& c : cycles) cycles_json[c.name] = c.to_json();
  return {{"name", name}, {"architecture", architecture}, {"cycles", cycles_json}, {"performance", performance.to_json()}};
}

nlohmann::json comparison_json(const std::vector<VehicleComparison>& vehicles) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& v : vehicles) a.push_back(v.to_json());
  return a;
}

std::string format_comparison(const std::vector<VehicleComparison>& vs) {
  struct Row {
    std::string what;
    std::vector<std::optional<double>> values;
    int digits;
  };
  std::vector<Row> rows;
  if (vs.empty()) return "";
  for (std::size_t c = 0; c < vs.front().cycles.size(); ++c) {
    Row raw{vs.front().cycles[c].label + ", l/100 km", {}, 2}, cmp{"  compared (hybrid: battery-corrected), l/100 km", {}, 2},
        co2{"  compared, g CO2/km", {}, 1};
    for (const auto& v : vs) {
      const auto& f = v.cycles[c];
      raw.values.emplace_back(f.fuel_l_per_100km);
      cmp.values.emplace_back(f.corrected_l_per_100km.value_or(f.fuel_l_per_100km));
      co2.values.emplace_back(f.corrected_co2_g_per_km.value_or(f.co2_g_per_km));
    }
    rows.push_back(raw);
    rows.push_back(cmp);
    rows.push_back(co2);
  }
  auto perf = [&](const std::string& what, std::optional<double> PerformanceFigures::*m, int digits) {
    Row r{what, {}, digits};
    for (const auto& v : vs) r.values.push_back(v.performance.*m);
    rows.push_back(r);
  };
  perf("0-100 km/h, s", &PerformanceFigures::accel_0_100_s, 1);
  perf("80-120 km/h, s", &PerformanceFigures::accel_80_120_s, 1);
  perf("top speed, km/h", &PerformanceFigures::top_speed_kmh, 1);
  perf("gradient held at 90 km/h, %", &PerformanceFigures::grade_at_90_percent, 1);
  perf("take-off gradient, %", &PerformanceFigures::takeoff_grade_percent, 1);

  std::string out = fmt::format("{:<52}", "");
  for (const auto& v : vs) out += fmt::format(" {:>18}", v.name);
  for (std::size_t i = 1; i < vs.size(); ++i) out += fmt::format(" {:>18}", vs[i].name + " vs 1st");
  out += "\n";
  for (const auto& r : rows) {
    out += fmt::format("{:<52}", r.what);
    for (const auto& x : r.values) out += x ? fmt::format(" {:>18.{}f}", *x, r.digits) : fmt::format(" {:>18}", "n/a");
    for (std::size_t i = 1; i < r.values.size(); ++i) {
      const auto& a = r.values.front();
      const auto& b = r.values[i];
      out += a && b && *a != 0.0 ? fmt::format(" {:>+17.1f}%", 100.0 * (*b - *a) / *a) : fmt::format(" {:>18}", "n/a");
    }
    out += "\n";
  }
  out += fmt::format("masses (kg):");
  for (const auto& v : vs) out += fmt::format(" {} {:.0f};", v.name, v.performance.mass_kg);
  out += "\n";
  return out;
}

}  // namespace hevsim::scenarios
