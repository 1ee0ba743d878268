#include "scenarios/performance.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "components/body.h"
#include "driver/driver.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/toml_reader.h"
#include "numerics/units.h"
#include "conventional/simulation.h"
#include "hybrid/vehicle.h"
#include "sim/run_loop.h"
#include "hybrid/simulation.h"

namespace hevsim::scenarios {

using units::kmh_to_m_s;
using units::m_s_to_kmh;
using units::rpm_to_rad_s;

// ---------------------------------------------------------------------------------------------
// Definition file

std::filesystem::path default_performance_file() { return io::data_dir() / "tests" / "performance.toml"; }

namespace {

void require_ascending(io::TomlReader& t, std::string_view lo_key, double lo, std::string_view hi_key, double hi) {
  if (!(hi > lo)) t.fail(hi_key, fmt::format("must be greater than {} ({})", lo_key, lo));
}

// The gradient search of the grade and take-off tests: its bracket and resolution.
template <class GradeSearch>
void read_grade_search(io::TomlReader& s, GradeSearch& g) {
  g.grade_min_percent = s.number("grade_min_percent", io::between(-50.0, 100.0));
  g.grade_max_percent = s.number("grade_max_percent", io::between(-50.0, 100.0));
  require_ascending(s, "grade_min_percent", g.grade_min_percent, "grade_max_percent", g.grade_max_percent);
  g.resolution_percent = s.number("resolution_percent", io::positive);
}

}  // namespace

PerformanceDefinition load_performance_definition(const std::filesystem::path& file) {
  auto t = io::TomlReader::open(file);
  PerformanceDefinition d;
  d.file = file;
  d.dt_s = t.number("dt_s", io::between(sim::min_step_s, sim::max_step_s));  // the model's valid steps
  d.engine_temp_c = t.number("engine_temp_c", io::between(-40.0, 130.0));
  d.soc_start = t.number("soc_start", io::fraction);
  d.record_interval_s = t.number("record_interval_s", io::Range{1e-3, 10.0});
  if (d.record_interval_s < d.dt_s) t.fail("record_interval_s", "must not be shorter than dt_s");

  {
    auto s = t.table("summary");
    d.summary_masses = s.strings("masses");
    if (d.summary_masses.empty()) s.fail("masses", "expected at least one mass selector");
    for (const auto& m : d.summary_masses)
      if (m != "test_mass" && m != "gvw")
        s.fail("masses", fmt::format("expected \"test_mass\" or \"gvw\", found \"{}\"", m));
    d.summary_soc_starts = s.numbers("soc_starts", io::fraction);
    if (d.summary_soc_starts.empty()) s.fail("soc_starts", "expected at least one start SOC");
    s.finish();
  }
  {
    auto a = t.table("acceleration");
    auto& x = d.acceleration;
    x.full_pedal = a.number("full_pedal", io::Range{0.999, 1.0});
    x.time_limit_s = a.number("time_limit_s", io::positive);
    x.level_time_limit_s = a.number("level_time_limit_s", io::positive);
    x.level_lockup_hold_s = a.number("level_lockup_hold_s", io::non_negative);
    auto st = a.table("standing");
    x.standing_from_kmh = st.number("from_kmh", io::between(0.0, 0.0));
    x.standing_to_kmh = st.number("to_kmh", io::Range{0.0, 400.0, true, false});
    st.finish();
    auto ro = a.table("rolling");
    x.rolling_from_kmh = ro.number("from_kmh", io::Range{0.0, 400.0, true, false});
    x.rolling_to_kmh = ro.number("to_kmh", io::positive);
    require_ascending(ro, "from_kmh", x.rolling_from_kmh, "to_kmh", x.rolling_to_kmh);
    ro.finish();
    a.finish();
  }
  {
    auto s = t.table("sustained");
    d.sustained.window_s = s.number("window_s", io::positive);
    d.sustained.speed_band_kmh = s.number("speed_band_kmh", io::positive);
    d.sustained.battery_neutral_w = s.number("battery_neutral_w", io::non_negative);
    s.finish();
  }
  {
    auto s = t.table("top_speed");
    d.top_speed.start_kmh = s.number("start_kmh", io::Range{0.0, 400.0, true, false});
    d.top_speed.time_limit_s = s.number("time_limit_s", io::positive);
    if (d.top_speed.time_limit_s <= d.sustained.window_s)
      s.fail("time_limit_s", "must be longer than sustained.window_s");
    s.finish();
  }
  {
    auto s = t.table("grade");
    auto& g = d.grade;
    g.speed_kmh = s.number("speed_kmh", io::Range{0.0, 400.0, true, false});
    g.settle_s = s.number("settle_s", io::positive);
    if (g.settle_s <= d.sustained.window_s) s.fail("settle_s", "must be longer than sustained.window_s");
    g.speed_tolerance_kmh = s.number("speed_tolerance_kmh", io::positive);
    read_grade_search(s, g);
    s.finish();
  }
  {
    auto s = t.table("takeoff");
    auto& g = d.takeoff;
    g.target_kmh = s.number("target_kmh", io::positive);
    g.within_s = s.number("within_s", io::positive);
    read_grade_search(s, g);
    s.finish();
  }
  {
    auto s = t.table("traction");
    auto& x = d.traction;
    x.pedals = s.numbers("pedals", io::Range{0.0, 1.1, true, false});
    if (x.pedals.empty()) s.fail("pedals", "expected at least one pedal position");
    x.kickdown_hold_pedal = s.number("kickdown_hold_pedal", io::Range{0.5, 0.999});
    x.to_kmh = s.number("to_kmh", io::positive);
    x.time_limit_s = s.number("time_limit_s", io::positive);
    x.level_accel_m_s2 = s.number("level_accel_m_s2", io::positive);
    x.level_time_s = s.number("level_time_s", io::positive);
    x.speed_step_kmh = s.number("speed_step_kmh", io::positive);
    x.road_grades_percent = s.numbers("road_grades_percent", io::between(-50.0, 100.0));
    x.road_speed_max_kmh = s.number("road_speed_max_kmh", io::positive);
    x.soc_starts = s.numbers("soc_starts", io::fraction);
    s.finish();
  }
  t.finish();
  return d;
}

double mass_for_selector(const vehicle::VehicleSpec& spec, const std::string& selector) {
  if (selector == "test_mass") return spec.body.test_mass_kg;
  if (selector == "gvw") return spec.body.gross_vehicle_mass_kg;
  throw io::DataError(fmt::format("mass selector: expected \"test_mass\" or \"gvw\", found \"{}\"", selector));
}

PerformanceConditions default_conditions(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def) {
  PerformanceConditions c;
  c.mass_kg = spec.body.test_mass_kg;
  c.soc_start = def.soc_start;
  c.engine_temp_c = def.engine_temp_c;
  c.dt_s = def.dt_s;
  c.record_interval_s = def.record_interval_s;
  return c;
}

// ---------------------------------------------------------------------------------------------
// A fresh car of either architecture: vehicle, simulation and driver.

namespace {

// The vehicle and simulation types of an architecture.
template <class V, class S>
struct Architecture {
  using Vehicle = V;
  using Sim = S;
};
using HybridCar = Architecture<hybrid::HybridVehicle, hybrid::Simulation>;
using ConventionalCar = Architecture<conventional::ConventionalVehicle, conventional::ConventionalSimulation>;

// The one place where the tests tell the architectures apart: what they call the transmission
// mode (the hybrid's mode 1-3, the conventional car's gear), how many there are, when the
// driveline runs at a fixed ratio (the hybrid's lock-up, the conventional car's clutch locked),
// and what a recorded sample of a car without a traction battery lacks (no SOC: NaN; no
// battery power).
int transmission_mode(const hybrid::Simulation& s) { return s.transmission_mode(); }
int transmission_mode(const conventional::ConventionalSimulation& s) { return s.gear(); }
int transmission_mode(const hybrid::Sample& x) { return x.transmission_mode; }
int transmission_mode(const conventional::Sample& x) { return x.gear; }
double battery_power_w(const hybrid::Sample& x) { return x.battery_power_w; }
double battery_power_w(const conventional::Sample&) { return 0.0; }
double soc(const hybrid::Sample& x) { return x.soc; }
double soc(const conventional::Sample&) { return std::numeric_limits<double>::quiet_NaN(); }
std::size_t transmission_mode_count(const hybrid::HybridVehicle&) { return 3; }
std::size_t transmission_mode_count(const conventional::ConventionalVehicle& v) { return static_cast<std::size_t>(v.gear_count); }
bool fixed_ratio(const hybrid::Simulation& s) { return s.transmission_mode() == 3; }
bool fixed_ratio(const conventional::ConventionalSimulation& s) { return s.clutch_engaged(); }

vehicle::Architecture architecture_of(HybridCar) { return vehicle::Architecture::power_split; }
vehicle::Architecture architecture_of(ConventionalCar) { return vehicle::Architecture::conventional; }

// Calls f(HybridCar{}) or f(ConventionalCar{}) by the vehicle's architecture.
template <class F>
decltype(auto) on_architecture(const vehicle::VehicleSpec& spec, F&& f) {
  if (spec.architecture == vehicle::Architecture::conventional) return f(ConventionalCar{});
  return f(HybridCar{});
}

template <class A>
struct Car {
  std::unique_ptr<typename A::Vehicle> vehicle;
  std::unique_ptr<typename A::Sim> sim;
  std::unique_ptr<driver::Driver> driver;
  double mass_kg = 0;
};

template <class A>
Car<A> make_car(const vehicle::VehicleSpec& spec, const PerformanceConditions& c, double start_speed_m_s) {
  if (spec.architecture != architecture_of(A{}))
    throw io::DataError(fmt::format("{}: this test runs {} cars (this vehicle is {})", spec.file.string(),
                                    vehicle::to_string(architecture_of(A{})), vehicle::to_string(spec.architecture)));
  Car<A> car;
  vehicle::BuildOptions b;
  if (c.mass_kg > 0) b.mass_kg = c.mass_kg;
  car.vehicle = A::Vehicle::build(spec, b);
  car.mass_kg = car.vehicle->mass_kg();
  car.sim = std::make_unique<typename A::Sim>(*car.vehicle, sim::InitialState{c.soc_start, c.engine_temp_c, start_speed_m_s});
  car.driver = std::make_unique<driver::Driver>(car.vehicle->driver_params, car.vehicle->driver_feel(c.soc_start));
  return car;
}

long record_every(const PerformanceConditions& c) { return std::max(1L, std::lround(c.record_interval_s / c.dt_s)); }

template <class A>
void reserve(sim::TimeSeries& s, double duration_s, const PerformanceConditions& c) {
  s.reserve<typename A::Sim::Sample>(static_cast<std::size_t>(sim::StepPlan::covering(duration_s, c.dt_s).steps) /
                                         static_cast<std::size_t>(record_every(c)) +
                                     4);
}

// Targets: the driver holding a constant speed on a grade (or, with its pedal overridden,
// pressing that pedal).
template <class A>
auto holding(Car<A>& car, double target_m_s, double grade) {
  return [&driver = *car.driver, target_m_s, grade](const typename A::Sim& s, const sim::StepTime& st) {
    sim::let_driver_hear(driver, s);
    return sim::RoadInput{driver.step(target_m_s, target_m_s, 0.0, s.speed_m_s(), grade, st.h_s), grade};
  };
}

// A standing start's pedal programme (a hill start): the foot presses the accelerator at
// the driver's pedal rate while the other holds the car with the driver's standstill
// brake; once the accelerator is at its target the brake is released at the same rate.
// The control unit so sees the take-off pedal while the car is at rest (its take-off mode
// choice), and the car does not roll back on a grade. Later target changes ramp too.
class StandingStart {
 public:
  StandingStart(const driver::DriverParams& p, double target_pedal)
      : rate_(p.pedal_rate_per_s), brake_(p.standstill_brake), target_(target_pedal) {}
  void press(double target_pedal) { target_ = target_pedal; }
  driver::DriverCommand step(double h) {
    const double d = rate_ * h;
    if (brake_ > 0.0 && pedal_ < target_) pedal_ = std::min(target_, pedal_ + d);
    else if (brake_ > 0.0) brake_ = brake_ - d > 1e-9 ? brake_ - d : 0.0;
    else pedal_ = std::clamp(target_, pedal_ - d, pedal_ + d);
    return {pedal_, brake_, 0.0};
  }
  bool released() const { return brake_ <= 0.0; }
  // As a target: the programme's pedals on a road of this grade.
  auto on_grade(double grade) {
    return [this, grade](const auto&, const sim::StepTime& st) { return sim::RoadInput{step(st.h_s), grade}; };
  }

 private:
  double rate_, brake_, target_, pedal_ = 0.0;
};

// Observer part: records every `every`-th step of a run (the step count runs on over several
// loops on the same car).
struct Recorder {
  sim::TimeSeries& series;
  long every;
  long k = 0;
  bool just_recorded = false;
  template <class Sim>
  void operator()(const Sim& s, double target_m_s) {
    just_recorded = k % every == 0;
    if (just_recorded) series.append(s.sample(target_m_s));
    ++k;
  }
};

// The last `window_s` of recorded samples of a run on a grade.
template <class A>
SustainedState evaluate_window(const typename A::Vehicle& v, const sim::TimeSeries& series, double window_s, double grade,
                               const PerformanceDefinition& def) {
  SustainedState st;
  if (series.empty()) return st;
  // Only the window's rows are read back (this runs at every check of a long test).
  const auto time_s = series.column("time_s");
  const double t_end = time_s.back();
  std::size_t first = time_s.size() - 1;
  while (first > 0 && time_s[first - 1] >= t_end - window_s - 1e-9) --first;
  const auto s = series.rows<typename A::Sim::Sample>(first, time_s.size());
  const auto n = static_cast<double>(s.size());
  st.speed_min_kmh = std::numeric_limits<double>::infinity();
  st.speed_max_kmh = -std::numeric_limits<double>::infinity();
  for (const auto& x : s) {
    const double w = x.engine_speed_rpm * rpm_to_rad_s;
    const double t_full = v.engine.max_torque_nm(w);
    st.mean_speed_kmh += x.speed_kmh / n;
    st.speed_min_kmh = std::min(st.speed_min_kmh, x.speed_kmh);
    st.speed_max_kmh = std::max(st.speed_max_kmh, x.speed_kmh);
    st.battery_mean_w += battery_power_w(x) / n;
    st.engine_mean_power_w += x.engine_torque_nm * w / n;
    st.engine_reserve_w += std::max(0.0, (t_full - x.engine_torque_nm) * w) / n;
    st.engine_load_fraction += (t_full > 0 ? x.engine_torque_nm / t_full : 0.0) / n;
    st.engine_speed_rpm += x.engine_speed_rpm / n;
    st.traction_force_n += x.traction_force_n / n;
  }
  st.speed_change_kmh = s.back().speed_kmh - s.front().speed_kmh;
  st.soc_start = soc(s.front());
  st.soc_end = soc(s.back());
  st.transmission_mode = transmission_mode(s.back());
  st.road_load_n = components::road_load_force_n(v.body(), st.mean_speed_kmh * kmh_to_m_s, grade, v.mass_kg());
  st.speed_steady = st.speed_max_kmh - st.speed_min_kmh <= def.sustained.speed_band_kmh;
  st.battery_not_source =
      st.battery_mean_w <= def.sustained.battery_neutral_w || st.engine_reserve_w >= st.battery_mean_w;
  return st;
}

// Bisection on a monotone pass/fail over [lo, hi]: the largest passing value.
template <class Trial>
std::pair<std::optional<double>, bool> bisect(double lo, double hi, double resolution, Trial&& trial) {
  if (!trial(lo)) return {std::nullopt, false};
  if (trial(hi)) return {hi, true};
  while (hi - lo > resolution) {
    const double mid = 0.5 * (lo + hi);
    if (trial(mid)) lo = mid;
    else hi = mid;
  }
  return {lo, false};
}

// The lowest grade of the trials that failed (for the failing trial's time series).
template <class T, class Pass>
std::optional<double> lowest_failing(const std::vector<T>& trials, Pass&& pass) {
  std::optional<double> f;
  for (const auto& t : trials)
    if (!pass(t) && (!f || t.grade_percent < *f)) f = t.grade_percent;
  return f;
}

nlohmann::json optional_json(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Acceleration

namespace {

template <class A>
AccelerationResult acceleration_on(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                                   const PerformanceConditions& c, double from_kmh, double to_kmh) {
  const auto& a = def.acceleration;
  const double v0 = from_kmh * kmh_to_m_s, v1 = to_kmh * kmh_to_m_s;
  const bool rolling = v0 > 0.0;
  Car<A> car = make_car<A>(spec, c, v0);
  auto& sim = *car.sim;
  AccelerationResult r;
  r.mass_kg = car.mass_kg;
  r.soc_start = c.soc_start;
  r.from_kmh = from_kmh;
  r.to_kmh = to_kmh;
  r.transmission_mode_time_s.assign(transmission_mode_count(*car.vehicle), 0.0);
  const double h = c.dt_s;
  reserve<A>(r.series, (rolling ? a.level_time_limit_s : 0.0) + a.time_limit_s, c);
  Recorder record{r.series, record_every(c)};

  // Levelling (rolling start): the driver holds the start speed until the fixed ratio has been held.
  if (rolling) {
    double fixed_time = 0.0;
    const auto plan = a.level_lockup_hold_s > 0.0 ? sim::StepPlan::covering(a.level_time_limit_s, h) : sim::StepPlan{};
    sim::run_loop(sim, holding(car, v0, 0.0), [&](const auto& s, const sim::StepTime& st) {
      fixed_time = fixed_ratio(s) ? fixed_time + st.h_s : 0.0;
      record(s, s.speed_m_s());
      return fixed_time < a.level_lockup_hold_s ? sim::LoopControl::proceed : sim::LoopControl::stop;
    }, plan);
    r.level_time_s = sim.time_s();
    r.lockup_at_kickdown = fixed_ratio(sim);
  }

  // The test: full pedal (from rest it latches maximum performance; rolling, kickdown).
  const double t0 = sim.time_s(), d0 = sim.totals().distance_m;
  car.driver->override_pedal(a.full_pedal);
  StandingStart feet(car.vehicle->driver_params, a.full_pedal);
  auto kickdown = holding(car, v0, 0.0);
  auto full_pedal = feet.on_grade(0.0);
  auto pedals = [&](const typename A::Sim& s, const sim::StepTime& st) {
    return rolling ? kickdown(s, st) : full_pedal(s, st);
  };
  r.min_transmission_mode = static_cast<int>(r.transmission_mode_time_s.size());
  r.max_transmission_mode = 1;
  double v_before = sim.speed_m_s(), d_before = sim.totals().distance_m;
  sim::run_loop(sim, pedals, [&](const auto& s, const sim::StepTime& st) {
    const int mode = transmission_mode(s);
    r.min_transmission_mode = std::min(r.min_transmission_mode, mode);
    r.max_transmission_mode = std::max(r.max_transmission_mode, mode);
    r.transmission_mode_time_s[static_cast<std::size_t>(mode - 1)] += st.h_s;
    record(s, s.speed_m_s());
    const double v = s.speed_m_s();
    if (v >= v1) {
      // The end speed, interpolated within the step.
      const double f = v > v_before ? (v1 - v_before) / (v - v_before) : 1.0;
      r.reached = true;
      r.time_s = s.time_s() - h + f * h - t0;
      r.distance_m = d_before + f * (s.totals().distance_m - d_before) - d0;
      if (!record.just_recorded) r.series.append(s.sample(v));
      return sim::LoopControl::stop;
    }
    v_before = v;
    d_before = s.totals().distance_m;
    return sim::LoopControl::proceed;
  }, sim::StepPlan::covering(a.time_limit_s, h));
  if (!r.reached) {
    r.time_s = sim.time_s() - t0;
    r.distance_m = sim.totals().distance_m - d0;
  }
  r.soc_end = sim.soc();
  if (!r.series.empty()) {
    for (double& t : r.series.column("time_s")) t -= t0;
    for (double& d : r.series.column("distance_m")) d -= d0;
  }
  return r;
}

}  // namespace

AccelerationResult run_acceleration(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                                    const PerformanceConditions& c, double from_kmh, double to_kmh) {
  if (!(from_kmh >= 0.0) || !(to_kmh > from_kmh))
    throw io::DataError(fmt::format("acceleration: expected 0 <= from < to, found from {} km/h to {} km/h", from_kmh, to_kmh));
  return on_architecture(spec, [&](auto arch) { return acceleration_on<decltype(arch)>(spec, def, c, from_kmh, to_kmh); });
}

nlohmann::json AccelerationResult::to_json() const {
  nlohmann::json modes = nlohmann::json::object();
  for (std::size_t m = 0; m < transmission_mode_time_s.size(); ++m)
    modes[fmt::format("mode_{}", m + 1)] = transmission_mode_time_s[m];
  return {{"test", "acceleration"},
          {"mass_kg", mass_kg},
          {"soc_start", soc_start},
          {"from_kmh", from_kmh},
          {"to_kmh", to_kmh},
          {"reached", reached},
          {"time_s", reached ? nlohmann::json(time_s) : nlohmann::json(nullptr)},
          {"distance_m", reached ? nlohmann::json(distance_m) : nlohmann::json(nullptr)},
          {"level_time_s", level_time_s},
          {"lockup_at_kickdown", lockup_at_kickdown},
          {"min_transmission_mode", min_transmission_mode},
          {"max_transmission_mode", max_transmission_mode},
          {"transmission_mode_time_s", modes},
          {"soc_end", soc_end}};
}

// ---------------------------------------------------------------------------------------------
// Sustained states: top speed and grade at speed

nlohmann::json SustainedState::to_json() const {
  return {{"mean_speed_kmh", mean_speed_kmh},     {"speed_min_kmh", speed_min_kmh},
          {"speed_max_kmh", speed_max_kmh},       {"speed_change_kmh", speed_change_kmh},
          {"battery_mean_w", battery_mean_w},     {"engine_mean_power_w", engine_mean_power_w},
          {"engine_reserve_w", engine_reserve_w}, {"engine_load_fraction", engine_load_fraction},
          {"engine_speed_rpm", engine_speed_rpm}, {"traction_force_n", traction_force_n},
          {"road_load_n", road_load_n},           {"soc_window_start", soc_start},
          {"soc_window_end", soc_end},            {"transmission_mode", transmission_mode},
          {"speed_steady", speed_steady},         {"battery_not_source", battery_not_source}};
}

namespace {

template <class A>
TopSpeedResult top_speed_on(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                            const PerformanceConditions& c) {
  const auto& ts = def.top_speed;
  Car<A> car = make_car<A>(spec, c, ts.start_kmh * kmh_to_m_s);
  auto& sim = *car.sim;
  TopSpeedResult r;
  r.mass_kg = car.mass_kg;
  r.soc_start = c.soc_start;
  r.criterion = fmt::format(
      "kickdown (pedal 1.0) on a level road until, over the last {:.0f} s, the speed stays within {:.2f} km/h and the "
      "battery is neither source nor sink (|mean terminal power| <= {:.0f} W: the SOCogram's charge-sustaining state); "
      "the top speed is the window's mean speed",
      def.sustained.window_s, def.sustained.speed_band_kmh, def.sustained.battery_neutral_w);
  const long every = record_every(c);
  const long check_every = std::max(1L, std::lround(1.0 / c.dt_s));  // once a second
  reserve<A>(r.series, ts.time_limit_s, c);
  car.driver->override_pedal(def.acceleration.full_pedal);
  sim::run_loop(sim, holding(car, 0.0, 0.0), [&](const auto& s, const sim::StepTime& st) {
    if (st.k % every == 0) r.series.append(s.sample(s.speed_m_s()));
    r.peak_speed_kmh = std::max(r.peak_speed_kmh, s.speed_m_s() * m_s_to_kmh);
    if (st.k % check_every == 0 && s.time_s() >= def.sustained.window_s) {
      r.state = evaluate_window<A>(*car.vehicle, r.series, def.sustained.window_s, 0.0, def);
      // Top speed: the battery neither the source nor the sink (charging would lower the speed).
      if (r.state.speed_steady && std::abs(r.state.battery_mean_w) <= def.sustained.battery_neutral_w) {
        r.sustained = true;
        return sim::LoopControl::stop;
      }
    }
    return sim::LoopControl::proceed;
  }, sim::StepPlan::covering(ts.time_limit_s, c.dt_s));
  if (!r.sustained) r.state = evaluate_window<A>(*car.vehicle, r.series, def.sustained.window_s, 0.0, def);
  r.state.battery_not_source = std::abs(r.state.battery_mean_w) <= def.sustained.battery_neutral_w;
  r.top_speed_kmh = r.state.mean_speed_kmh;
  r.time_to_steady_s = sim.time_s();
  return r;
}

}  // namespace

TopSpeedResult run_top_speed(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                             const PerformanceConditions& c) {
  return on_architecture(spec, [&](auto arch) { return top_speed_on<decltype(arch)>(spec, def, c); });
}

nlohmann::json TopSpeedResult::to_json() const {
  return {{"test", "top_speed"},
          {"mass_kg", mass_kg},
          {"soc_start", soc_start},
          {"sustained", sustained},
          {"speed_kmh", sustained ? nlohmann::json(top_speed_kmh) : nlohmann::json(nullptr)},
          {"time_s", time_to_steady_s},
          {"peak_speed_kmh", peak_speed_kmh},
          {"state", state.to_json()},
          {"criterion", criterion}};
}

namespace {

template <class A>
GradeTrial grade_trial_on(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                          const PerformanceConditions& c, double speed_kmh, double grade_percent,
                          sim::TimeSeries* series) {
  const auto& g = def.grade;
  const double v0 = speed_kmh * kmh_to_m_s, grade = grade_percent / 100.0;
  Car<A> car = make_car<A>(spec, c, v0);
  sim::TimeSeries local;
  sim::TimeSeries& rec = series ? *series : local;
  rec.clear();
  reserve<A>(rec, g.settle_s, c);
  const long every = record_every(c);
  const auto plan = sim::StepPlan::covering(g.settle_s, c.dt_s);
  sim::run_loop(*car.sim, holding(car, v0, grade), [&](const auto& s, const sim::StepTime& st) {
    if (st.k % every == 0 || st.k + 1 == plan.steps) rec.append(s.sample(v0));
    return sim::LoopControl::proceed;
  }, plan);
  GradeTrial t;
  t.grade_percent = grade_percent;
  t.state = evaluate_window<A>(*car.vehicle, rec, def.sustained.window_s, grade, def);
  t.held = t.state.speed_min_kmh >= speed_kmh - g.speed_tolerance_kmh &&
           t.state.speed_change_kmh >= -def.sustained.speed_band_kmh && t.state.battery_not_source;
  return t;
}

}  // namespace

GradeTrial run_grade_trial(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                           const PerformanceConditions& c, double speed_kmh, double grade_percent,
                           sim::TimeSeries* series) {
  return on_architecture(spec, [&](auto arch) {
    return grade_trial_on<decltype(arch)>(spec, def, c, speed_kmh, grade_percent, series);
  });
}

GradeResult run_grade_at_speed(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                               const PerformanceConditions& c, double speed_kmh) {
  const auto& g = def.grade;
  GradeResult r;
  r.mass_kg = c.mass_kg > 0 ? c.mass_kg : spec.body.test_mass_kg;
  r.soc_start = c.soc_start;
  r.speed_kmh = speed_kmh;
  r.criterion = fmt::format(
      "largest grade (bisection to {:.2f} %) on which the driver model, starting rolling at {:.0f} km/h, holds the speed "
      "for {:.0f} s: in the last {:.0f} s the speed stays above {:.1f} km/h, is not falling by more than {:.2f} km/h, "
      "and the battery is not the source (mean terminal power <= {:.0f} W, or the engine's reserve covers it)",
      g.resolution_percent, speed_kmh, g.settle_s, def.sustained.window_s, speed_kmh - g.speed_tolerance_kmh,
      def.sustained.speed_band_kmh, def.sustained.battery_neutral_w);
  auto [grade, at_limit] = bisect(g.grade_min_percent, g.grade_max_percent, g.resolution_percent, [&](double x) {
    r.trials.push_back(run_grade_trial(spec, def, c, speed_kmh, x));
    return r.trials.back().held;
  });
  r.grade_percent = grade;
  r.at_search_limit = at_limit;
  if (grade) run_grade_trial(spec, def, c, speed_kmh, *grade, &r.series);
  if (const auto f = lowest_failing(r.trials, [](const GradeTrial& t) { return t.held; }))
    run_grade_trial(spec, def, c, speed_kmh, *f, &r.failing_series);
  return r;
}

nlohmann::json GradeResult::to_json() const {
  nlohmann::json trials_j = nlohmann::json::array();
  for (const auto& t : trials)
    trials_j.push_back({{"grade_percent", t.grade_percent}, {"held", t.held}, {"state", t.state.to_json()}});
  return {{"test", "grade_at_speed"}, {"mass_kg", mass_kg},
          {"soc_start", soc_start},   {"speed_kmh", speed_kmh},
          {"grade_percent", optional_json(grade_percent)},
          {"at_search_limit", at_search_limit},
          {"criterion", criterion},   {"trials", trials_j}};
}

// ---------------------------------------------------------------------------------------------
// Take-off

namespace {

template <class A>
TakeoffTrial takeoff_trial_on(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                              const PerformanceConditions& c, double grade_percent, sim::TimeSeries* series) {
  const auto& to = def.takeoff;
  const double grade = grade_percent / 100.0, target = to.target_kmh * kmh_to_m_s;
  Car<A> car = make_car<A>(spec, c, 0.0);
  auto& sim = *car.sim;
  StandingStart feet(car.vehicle->driver_params, def.acceleration.full_pedal);
  TakeoffTrial t;
  t.grade_percent = grade_percent;
  const long every = record_every(c);
  if (series) {
    series->clear();
    reserve<A>(*series, to.within_s, c);
  }
  sim::run_loop(sim, feet.on_grade(grade), [&](const auto& s, const sim::StepTime& st) {
    if (series && st.k % every == 0) series->append(s.sample(target));
    if (s.speed_m_s() >= target) {
      t.reached = true;
      return sim::LoopControl::stop;
    }
    // Rolling back against full pedal is a failed take-off, whatever speed it reaches later.
    return s.speed_m_s() < -sim::max_rollback_m_s ? sim::LoopControl::stop : sim::LoopControl::proceed;
  }, sim::StepPlan::covering(to.within_s, c.dt_s));
  t.time_s = sim.time_s();
  return t;
}

}  // namespace

TakeoffTrial run_takeoff_trial(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                               const PerformanceConditions& c, double grade_percent, sim::TimeSeries* series) {
  return on_architecture(spec, [&](auto arch) { return takeoff_trial_on<decltype(arch)>(spec, def, c, grade_percent, series); });
}

TakeoffResult run_takeoff(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                          const PerformanceConditions& c) {
  const auto& to = def.takeoff;
  TakeoffResult r;
  r.mass_kg = c.mass_kg > 0 ? c.mass_kg : spec.body.test_mass_kg;
  r.soc_start = c.soc_start;
  r.target_kmh = to.target_kmh;
  r.within_s = to.within_s;
  r.criterion = fmt::format(
      "largest grade (bisection to {:.2f} %) on which a standing start (accelerator pressed with the brake held, then the "
      "brake released; time from the first pedal step) with full pedal reaches {:.0f} km/h within {:.0f} s",
      to.resolution_percent, to.target_kmh, to.within_s);
  auto [grade, at_limit] = bisect(to.grade_min_percent, to.grade_max_percent, to.resolution_percent, [&](double x) {
    r.trials.push_back(run_takeoff_trial(spec, def, c, x));
    return r.trials.back().reached;
  });
  r.grade_percent = grade;
  r.at_search_limit = at_limit;
  if (grade) run_takeoff_trial(spec, def, c, *grade, &r.series);
  if (const auto f = lowest_failing(r.trials, [](const TakeoffTrial& t) { return t.reached; }))
    run_takeoff_trial(spec, def, c, *f, &r.failing_series);
  return r;
}

nlohmann::json TakeoffResult::to_json() const {
  nlohmann::json trials_j = nlohmann::json::array();
  for (const auto& t : trials)
    trials_j.push_back({{"grade_percent", t.grade_percent}, {"reached", t.reached}, {"time_s", t.time_s}});
  return {{"test", "takeoff"},
          {"mass_kg", mass_kg},
          {"soc_start", soc_start},
          {"speed_kmh", target_kmh},
          {"time_s", within_s},
          {"grade_percent", optional_json(grade_percent)},
          {"at_search_limit", at_search_limit},
          {"criterion", criterion},
          {"trials", trials_j}};
}

// ---------------------------------------------------------------------------------------------
// Traction-force diagrams

TractionCurve run_traction_curve(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                                 const PerformanceConditions& c, double pedal) {
  // The curves end at the hybrid's lock-up and kick down above its maximum-performance latch:
  // a power-split test.
  const auto& tr = def.traction;
  Car<HybridCar> car = make_car<HybridCar>(spec, c, 0.0);
  auto& sim = *car.sim;
  TractionCurve curve;
  curve.pedal = pedal;
  curve.soc_start = c.soc_start;
  curve.end = "time_limit";
  curve.points.reserve(static_cast<std::size_t>(tr.to_kmh / tr.speed_step_kmh) + 2);
  const bool full_from_rest = pedal > 1.0 + 1e-9;
  const bool kickdown = !full_from_rest && pedal >= 1.0 - 1e-9;
  const double latch_m_s = car.vehicle->calibration.variogram.max_performance_below_m_s;
  StandingStart feet(car.vehicle->driver_params,
                     full_from_rest ? def.acceleration.full_pedal : (kickdown ? tr.kickdown_hold_pedal : pedal));
  bool pressed = !kickdown;
  double next_kmh = tr.speed_step_kmh, level_time = 0.0;
  sim::run_loop(sim, feet.on_grade(0.0), [&](const hybrid::Simulation& s, const sim::StepTime& st) {
    const double v_kmh = s.speed_m_s() * m_s_to_kmh;
    if (!pressed && s.speed_m_s() > latch_m_s) {
      feet.press(1.0);  // kickdown above the maximum-performance latch speed
      pressed = true;
    }
    if (v_kmh >= next_kmh) {
      const auto x = s.sample(0.0);
      curve.points.push_back({x.speed_kmh, x.traction_force_n, static_cast<int>(x.transmission_mode)});
      while (next_kmh <= v_kmh) next_kmh += tr.speed_step_kmh;
    }
    if (v_kmh >= tr.to_kmh) {
      curve.end = "to_kmh";
      return sim::LoopControl::stop;
    }
    if (s.transmission_mode() == 3) {
      curve.end = "lock-up";
      return sim::LoopControl::stop;
    }
    level_time = (v_kmh > 1.0 && s.acceleration_m_s2() < tr.level_accel_m_s2) ? level_time + st.h_s : 0.0;
    if (level_time >= tr.level_time_s) {
      curve.end = "levelled";
      return sim::LoopControl::stop;
    }
    return sim::LoopControl::proceed;
  }, sim::StepPlan::covering(tr.time_limit_s, c.dt_s));
  return curve;
}

TractionResult run_traction(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                            const PerformanceConditions& c) {
  const auto& tr = def.traction;
  TractionResult r;
  r.mass_kg = c.mass_kg > 0 ? c.mass_kg : spec.body.test_mass_kg;
  r.soc_start = c.soc_start;
  for (double p : tr.pedals) r.pedal_curves.push_back(run_traction_curve(spec, def, c, p));
  for (double soc : tr.soc_starts) {
    PerformanceConditions cs = c;
    cs.soc_start = soc;
    r.soc_curves.push_back(run_traction_curve(spec, def, cs, 1.1));
  }
  for (double g : tr.road_grades_percent) {
    RoadLoadCurve rl;
    rl.grade_percent = g;
    for (double v = 0.0; v <= tr.road_speed_max_kmh + 1e-9; v += tr.speed_step_kmh)
      rl.points.emplace_back(v, components::road_load_force_n(spec.body, v * kmh_to_m_s, g / 100.0, r.mass_kg));
    r.road_load.push_back(std::move(rl));
  }
  return r;
}

namespace {
nlohmann::json curve_json(const TractionCurve& c) {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : c.points)
    pts.push_back({{"speed_kmh", p.speed_kmh}, {"traction_force_n", p.traction_force_n},
                   {"transmission_mode", p.transmission_mode}});
  return {{"pedal", c.pedal}, {"soc_start", c.soc_start}, {"end", c.end}, {"points", pts}};
}
}  // namespace

nlohmann::json TractionResult::to_json() const {
  nlohmann::json pedals = nlohmann::json::array(), socs = nlohmann::json::array(), roads = nlohmann::json::array();
  for (const auto& c : pedal_curves) pedals.push_back(curve_json(c));
  for (const auto& c : soc_curves) socs.push_back(curve_json(c));
  for (const auto& rl : road_load) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& [v, f] : rl.points) pts.push_back({{"speed_kmh", v}, {"road_load_n", f}});
    roads.push_back({{"grade_percent", rl.grade_percent}, {"points", pts}});
  }
  return {{"test", "traction"},
          {"mass_kg", mass_kg},
          {"soc_start", soc_start},
          {"note", "pedal 1.1: full pedal from rest (maximum performance); pedal 1.0: kickdown after the latch speed"},
          {"pedal_curves", pedals},
          {"soc_curves", socs},
          {"road_load", roads}};
}

std::string TractionResult::curves_csv() const {
  std::ostringstream o;
  o << "curve,pedal,soc_start,speed_kmh,traction_force_n,transmission_mode\n";
  auto put = [&](const char* name, const TractionCurve& c) {
    for (const auto& p : c.points)
      o << fmt::format("{},{},{},{:.4f},{:.2f},{}\n", name, c.pedal, c.soc_start, p.speed_kmh, p.traction_force_n,
                       p.transmission_mode);
  };
  for (const auto& c : pedal_curves) put("pedal", c);
  for (const auto& c : soc_curves) put("soc", c);
  return o.str();
}

std::string TractionResult::road_load_csv() const {
  std::ostringstream o;
  o << "grade_percent,speed_kmh,road_load_n\n";
  for (const auto& rl : road_load)
    for (const auto& [v, f] : rl.points) o << fmt::format("{},{:.4f},{:.2f}\n", rl.grade_percent, v, f);
  return o.str();
}

// ---------------------------------------------------------------------------------------------
// Summary

nlohmann::json SummaryRow::to_json() const {
  return {{"mass", mass_selector},
          {"mass_kg", mass_kg},
          {"soc_start", soc_start},
          {"accel_0_100_s", optional_json(accel_0_100_s)},
          {"accel_80_120_s", optional_json(accel_80_120_s)},
          {"top_speed_kmh", optional_json(top_speed_kmh)},
          {"grade_at_90_percent", optional_json(grade_at_90_percent)},
          {"takeoff_grade_percent", optional_json(takeoff_grade_percent)}};
}

std::vector<SummaryRow> run_summary(const vehicle::VehicleSpec& spec, const PerformanceDefinition& def,
                                    const PerformanceConditions& base) {
  std::vector<SummaryRow> rows;
  const auto& a = def.acceleration;
  for (const auto& sel : def.summary_masses)
    for (double soc : def.summary_soc_starts) {
      PerformanceConditions c = base;
      c.mass_kg = mass_for_selector(spec, sel);
      c.soc_start = soc;
      SummaryRow row;
      row.mass_selector = sel;
      row.mass_kg = c.mass_kg;
      row.soc_start = soc;
      const auto standing = run_acceleration(spec, def, c, a.standing_from_kmh, a.standing_to_kmh);
      if (standing.reached) row.accel_0_100_s = standing.time_s;
      const auto rolling = run_acceleration(spec, def, c, a.rolling_from_kmh, a.rolling_to_kmh);
      if (rolling.reached) row.accel_80_120_s = rolling.time_s;
      const auto top = run_top_speed(spec, def, c);
      if (top.sustained) row.top_speed_kmh = top.top_speed_kmh;
      row.grade_at_90_percent = run_grade_at_speed(spec, def, c, def.grade.speed_kmh).grade_percent;
      row.takeoff_grade_percent = run_takeoff(spec, def, c).grade_percent;
      rows.push_back(row);
    }
  return rows;
}

}  // namespace hevsim::scenarios
