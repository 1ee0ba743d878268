#include "scenarios/dimensioning.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "components/machine.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/toml_reader.h"
#include "numerics/units.h"
#include "scenarios/scenario.h"
#include "hybrid/vehicle.h"

namespace hevsim::scenarios {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

std::string DimensioningOverride::text() const {
  if (scale) return fmt::format("{} x {}", path, value);
  return boolean ? fmt::format("{} = {}", path, *boolean ? "true" : "false") : fmt::format("{} = {}", path, value);
}

std::filesystem::path default_dimensioning_file() { return io::data_dir() / "tests" / "dimensioning.toml"; }

DimensioningDefinition load_dimensioning(const std::filesystem::path& file) {
  auto t = io::TomlReader::open(file);
  DimensioningDefinition d;
  d.file = file;
  auto read = [&](io::TomlReader& o, bool scale) {
    for (const auto& key : o.keys()) {
      DimensioningOverride x;
      x.path = key;
      x.line = o.line_of(key);
      x.scale = scale;
      if (key.find('.') == std::string::npos || key.front() == '.' || key.back() == '.')
        o.fail(key, std::string("expected a path ROLE.KEY with ROLE one of ") + role_list);
      if (scale) x.value = o.number(key, io::non_negative);
      else if (o.holds_boolean(key)) x.boolean = o.boolean(key);
      else x.value = o.number(key);
      d.overrides.push_back(std::move(x));
    }
    o.finish();
  };
  {
    auto o = t.table("scale");
    read(o, true);
  }
  if (auto o = t.optional_table("overrides")) read(*o, false);
  if (d.overrides.empty()) t.fail("scale", "expected at least one factor or override (else the runs are the real ones)");
  {
    auto r = t.table("runs");
    for (const auto& c : r.strings("cycles")) {
      try {
        d.cycles.push_back(io::resolve_cycle(c));
      } catch (const io::DataError& e) {
        r.fail("cycles", e.what());
      }
    }
    d.accelerations = r.strings("accelerations");
    for (const auto& a : d.accelerations)
      if (a != "standing" && a != "rolling")
        r.fail("accelerations", fmt::format("expected \"standing\" or \"rolling\", found \"{}\"", a));
    r.finish();
  }
  t.finish();
  return d;
}

vehicle::VehicleSpec load_lifted_vehicle(const DimensioningDefinition& d, const std::filesystem::path& vehicle_toml) {
  std::vector<io::TomlOverride> overrides;
  for (const auto& o : d.overrides) {
    const auto dot = o.path.find('.');
    const std::string role = o.path.substr(0, dot), key = o.path.substr(dot + 1);
    const auto target = role_file(vehicle_toml, role);
    const std::string where = (o.scale ? "scale.\"" : "overrides.\"") + o.path + "\"";
    if (target.empty())
      io::fail(d.file, o.line, where,
               fmt::format("unknown path: {} has no file for the role \"{}\" (expected one of {})", vehicle_toml.string(), role,
                           role_list));
    if (const auto why = io::override_problem(target, key, o.boolean.has_value()); !why.empty())
      io::fail(d.file, o.line, where, "unknown path: " + why);
    const double value = o.scale ? o.value * io::number_at(target, key) : o.value;
    overrides.push_back({target, key, value, o.boolean});
  }
  try {
    return vehicle::load_vehicle(vehicle_toml, overrides);
  } catch (const io::DataError& e) {
    throw io::DataError(fmt::format("{}: the vehicle's data refuse the lifted values: {}", d.file.string(), e.what()));
  }
}

std::pair<double, double> acceleration_speeds(const PerformanceDefinition& def, const std::string& which) {
  const auto& a = def.acceleration;
  if (which == "standing") return {a.standing_from_kmh, a.standing_to_kmh};
  if (which == "rolling") return {a.rolling_from_kmh, a.rolling_to_kmh};
  throw io::DataError(fmt::format("acceleration: expected \"standing\" or \"rolling\", found \"{}\"", which));
}

DutyLimits DutyLimits::of(const vehicle::VehicleSpec& real) {
  if (!real.generator || !real.traction_motor || !real.battery)
    throw io::DataError(real.file.string() + ": the duty is measured on a hybrid (generator, traction motor, battery)");
  DutyLimits l{*real.generator, *real.traction_motor, *real.battery};
  l.generator.limits_lifted = false;
  l.traction_motor.limits_lifted = false;
  return l;
}

nlohmann::json ComponentDuty::to_json() const {
  nlohmann::json j{{"component", component},
                   {"time_s", time_s},
                   {"energy_kj", energy_kj},
                   {"peak_motoring_kw", peak_motoring_kw},
                   {"peak_generating_kw", peak_generating_kw},
                   {"rms_power_kw", rms_power_kw},
                   {"time_above_limits_share", time_above_share},
                   {"energy_above_limits_share", energy_above_share}};
  if (machine) {
    j.update({{"peak_torque_nm", peak_torque_nm},
              {"rms_torque_nm", rms_torque_nm},
              {"time_above_continuous_share", time_above_continuous_share},
              {"time_at_run_limits_s", time_at_run_limit_s},
              {"limits", {{"peak_torque_nm", limit_torque_nm}, {"peak_power_kw", limit_motoring_kw},
                          {"continuous_power_kw", limit_continuous_kw}}}});
  } else {
    j.update({{"peak_discharge_current_a", peak_discharge_current_a},
              {"peak_charge_current_a", peak_charge_current_a},
              {"rms_current_a", rms_current_a},
              {"limits", {{"max_discharge_power_kw", limit_motoring_kw}, {"max_charge_power_kw", limit_generating_kw},
                          {"max_current_a", limit_current_a}}}});
  }
  return j;
}

namespace {


// Time to the next sample (the last one weighs nothing).
std::vector<double> sample_dt(const sim::TimeSeries& ts) {
  std::vector<double> dt(ts.size(), 0.0);
  const auto t = ts.column("time_s");
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) dt[i] = t[i + 1] - t[i];
  return dt;
}

struct Accumulator {
  double sq_torque = 0, sq_power = 0, sq_current = 0, time = 0, energy = 0, time_above = 0, energy_above = 0,
         time_above_cont = 0;
};

void finish(ComponentDuty& d, const Accumulator& a) {
  d.time_s = a.time;
  d.energy_kj = a.energy;
  d.rms_torque_nm = a.time > 0 ? std::sqrt(a.sq_torque / a.time) : 0.0;
  d.rms_power_kw = a.time > 0 ? std::sqrt(a.sq_power / a.time) : 0.0;
  d.rms_current_a = a.time > 0 ? std::sqrt(a.sq_current / a.time) : 0.0;
  d.time_above_share = a.time > 0 ? a.time_above / a.time : 0.0;
  d.energy_above_share = a.energy > 0 ? a.energy_above / a.energy : 0.0;
  d.time_above_continuous_share = a.time > 0 ? a.time_above_cont / a.time : 0.0;
}

// A torque counts as beyond a limit when it exceeds it by more than this share: the machine
// clamps its torque to the limit at the step's start speed, the sample holds the speed at the
// step's end, so in the constant-power region a clamped torque can sit a fraction of a per
// cent above the limit drawn at the sample's speed (a speed change per 0.01 s step).
constexpr double torque_slack = 0.01;

ComponentDuty machine_duty(const char* name, const components::MachineParams& params, const components::MachineParams* run,
                           const sim::TimeSeries& ts, const std::vector<double>& dt, std::string_view speed_rpm, std::string_view torque_nm,
                           std::string_view power_w) {
  components::Machine m(params);
  m.set_limits_lifted(false);
  components::Machine mr(run ? *run : params);
  ComponentDuty d;
  d.component = name;
  d.limit_torque_nm = params.peak_torque_nm;
  d.limit_motoring_kw = d.limit_generating_kw = params.peak_power_w * 1e-3;
  d.limit_continuous_kw = params.continuous_power_w * 1e-3;
  Accumulator a;
  const auto speeds = ts.column(speed_rpm), torques = ts.column(torque_nm), powers = ts.column(power_w);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const double w = speeds[i] * units::rpm_to_rad_s, t = torques[i], p = powers[i] * 1e-3;
    d.peak_torque_nm = std::max(d.peak_torque_nm, std::abs(t));
    d.peak_motoring_kw = std::max(d.peak_motoring_kw, p);
    d.peak_generating_kw = std::max(d.peak_generating_kw, -p);
    const bool above = std::abs(t) > m.max_torque_nm(w) * (1.0 + torque_slack);
    const bool above_cont = std::abs(t) > m.max_continuous_torque_nm(w) * (1.0 + torque_slack);
    a.sq_torque += t * t * dt[i];
    a.sq_power += p * p * dt[i];
    a.time += dt[i];
    a.energy += std::abs(p) * dt[i];
    if (above) a.time_above += dt[i], a.energy_above += std::abs(p) * dt[i];
    if (above_cont) a.time_above_cont += dt[i];
    if (run && std::abs(t) >= mr.max_torque_nm(w) * (1.0 - torque_slack)) d.time_at_run_limit_s += dt[i];
  }
  finish(d, a);
  return d;
}

ComponentDuty battery_duty(const components::BatteryParams& b, const sim::TimeSeries& ts, const std::vector<double>& dt) {
  ComponentDuty d;
  d.component = "battery";
  d.machine = false;
  d.limit_motoring_kw = b.max_discharge_power_w * 1e-3;
  d.limit_generating_kw = b.max_charge_power_w * 1e-3;
  const double strings = b.parallel_strings;
  const double i_dis = b.max_discharge_current_per_string_a * strings, i_chg = b.max_charge_current_per_string_a * strings;
  d.limit_current_a = i_dis;
  const double v_min = b.module_min_voltage_v * b.modules_in_series, v_max = b.module_max_voltage_v * b.modules_in_series;
  constexpr double slack_w = 1e-3, slack_a = 1e-6, slack_v = 1e-6;
  Accumulator a;
  const auto powers = ts.column("battery_power_w"), currents = ts.column("battery_current_a"),
             voltages = ts.column("battery_voltage_v");
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const double p_w = powers[i], p = p_w * 1e-3, c = currents[i], v = voltages[i];
    d.peak_motoring_kw = std::max(d.peak_motoring_kw, p);
    d.peak_generating_kw = std::max(d.peak_generating_kw, -p);
    d.peak_discharge_current_a = std::max(d.peak_discharge_current_a, c);
    d.peak_charge_current_a = std::max(d.peak_charge_current_a, -c);
    const bool above = p_w > b.max_discharge_power_w + slack_w || -p_w > b.max_charge_power_w + slack_w ||
                       c > i_dis + slack_a || -c > i_chg + slack_a || (c > 0 && v < v_min - slack_v) ||
                       (c < 0 && v > v_max + slack_v);
    a.sq_power += p * p * dt[i];
    a.sq_current += c * c * dt[i];
    a.time += dt[i];
    a.energy += std::abs(p) * dt[i];
    if (above) a.time_above += dt[i], a.energy_above += std::abs(p) * dt[i];
  }
  finish(d, a);
  return d;
}

}  // namespace

std::vector<ComponentDuty> duty_of(const sim::TimeSeries& ts, const DutyLimits& l, const DutyLimits* run) {
  const auto dt = sample_dt(ts);
  return {machine_duty("generator", l.generator, run ? &run->generator : nullptr, ts, dt, "generator_speed_rpm",
                       "generator_torque_nm", "generator_electric_power_w"),
          machine_duty("traction_motor", l.traction_motor, run ? &run->traction_motor : nullptr, ts, dt,
                       "traction_motor_speed_rpm", "traction_motor_torque_nm", "traction_motor_electric_power_w"),
          battery_duty(l.battery, ts, dt)};
}

nlohmann::json DimensioningRun::to_json() const {
  nlohmann::json out = nlohmann::json::array(), rd = nlohmann::json::array(), ld = nlohmann::json::array();
  for (const auto& o : outcome) out.push_back({{"figure", o.figure}, {"real", number_or_null(o.real)}, {"lifted", number_or_null(o.lifted)}});
  for (const auto& d : real_duty) rd.push_back(d.to_json());
  for (const auto& d : lifted_duty) ld.push_back(d.to_json());
  return {{"id", id}, {"title", title}, {"outcome", out}, {"duty_real_limits", rd}, {"duty_limits_lifted", ld}};
}

nlohmann::json DimensioningResult::to_json() const {
  nlohmann::json runs_j = nlohmann::json::array();
  for (const auto& r : runs) runs_j.push_back(r.to_json());
  return {{"definition", file.string()},
          {"overrides", overrides},
          {"note", "duty measured against the real limits; shares of the run's time and of its |P| dt"},
          {"runs", runs_j}};
}

DimensioningResult run_dimensioning(const DimensioningDefinition& d, const vehicle::VehicleSpec& real,
                                    const vehicle::VehicleSpec& lifted, const PerformanceDefinition& perf,
                                    const PerformanceConditions& c, const sim::RunOptions& cycle_options,
                                    const sim::RunResult* real_cycle_run) {
  DimensioningResult res;
  res.file = d.file;
  for (const auto& o : d.overrides) res.overrides.push_back(o.text());
  const auto limits = DutyLimits::of(real);
  const auto lifted_limits = DutyLimits::of(lifted);
  sim::RunOptions o = cycle_options;
  o.record = true;

  for (const auto& file : d.cycles) {
    const auto trace = cycle::load_cycle(file);
    DimensioningRun run;
    run.id = "cycle-" + trace.name;
    run.title = trace.name;
    run.trace = true;
    sim::RunResult r_real;
    const sim::RunResult* real_run = real_cycle_run && real_cycle_run->summary.cycle == trace.name ? real_cycle_run : nullptr;
    if (!real_run) {
      auto car = build_hybrid(real);
      r_real = run_cycle(*car, trace, o);
      real_run = &r_real;
    }
    auto car = build_hybrid(lifted);
    auto r_lift = run_cycle(*car, trace, o);
    const auto& a = real_run->summary;
    const auto& b = r_lift.summary;
    run.outcome = {{"trace error max, km/h", a.trace_error_max_kmh, b.trace_error_max_kmh},
                   {"trace error rms, km/h", a.trace_error_rms_kmh, b.trace_error_rms_kmh},
                   {"time outside +-2 km/h, s", a.missed_s, b.missed_s},
                   {"fuel, l/100 km (uncorrected)", a.fuel_l_per_100km, b.fuel_l_per_100km},
                   {"SOC end", a.soc_end, b.soc_end},
                   {"battery energy change, kJ", a.battery_energy_change_kj, b.battery_energy_change_kj}};
    run.real = real_run->series;
    run.lifted = std::move(r_lift.series);
    res.runs.push_back(std::move(run));
  }
  for (const auto& which : d.accelerations) {
    const auto [from, to] = acceleration_speeds(perf, which);
    auto a = run_acceleration(real, perf, c, from, to);
    auto b = run_acceleration(lifted, perf, c, from, to);
    DimensioningRun run;
    run.id = fmt::format("accel-{:.0f}-{:.0f}", from, to);
    run.title = fmt::format("acceleration {:.0f}-{:.0f} km/h", from, to);
    run.outcome = {{fmt::format("time {:.0f}-{:.0f} km/h, s", from, to), a.reached ? a.time_s : nan, b.reached ? b.time_s : nan},
                   {"distance, m", a.reached ? a.distance_m : nan, b.reached ? b.distance_m : nan},
                   {"SOC end", a.soc_end, b.soc_end}};
    run.real = std::move(a.series);
    run.lifted = std::move(b.series);
    res.runs.push_back(std::move(run));
  }
  for (auto& r : res.runs) {
    r.real_duty = duty_of(r.real, limits, &limits);
    r.lifted_duty = duty_of(r.lifted, limits, &lifted_limits);
  }
  return res;
}

}  // namespace hevsim::scenarios
