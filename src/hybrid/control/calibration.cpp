#include "hybrid/control/calibration.h"

#include <cmath>
#include <stdexcept>

#include "io/csv.h"
#include "io/error.h"
#include "io/toml_reader.h"
#include "numerics/units.h"

namespace hevsim::control {

namespace {

using io::TomlReader;

numerics::Table1D curve(TomlReader& t, const char* x_key, const char* y_key, io::Range xr, io::Range yr,
                        double x_scale = 1.0, double y_scale = 1.0) {
  auto x = t.numbers(x_key, xr);
  auto y = t.numbers(y_key, yr);
  if (x.size() != y.size())
    t.fail(y_key, "expected as many values as " + std::string(x_key) + " (" + std::to_string(x.size()) + "), found " +
                      std::to_string(y.size()));
  for (auto& v : x) v *= x_scale;
  for (auto& v : y) v *= y_scale;
  try {
    return numerics::Table1D(std::move(x), std::move(y), numerics::Extrapolation::clamp, t.key_path(x_key));
  } catch (const std::invalid_argument& e) {
    t.fail(x_key, e.what());
  }
}

numerics::Table2D socogram_table(TomlReader& t, const char* key) {
  const auto path = t.file_path(key);
  const auto grid = io::read_grid_csv(path, "soc/pedal");
  for (double s : grid.row_axis)
    if (s < 0.0 || s > 1.0) io::fail(path, grid.header_line, "soc", "expected SOC values in [0, 1], found " + std::to_string(s));
  // A battery power set point within +-1 MW (any road vehicle's battery).
  for (std::size_t k = 0; k < grid.values.size(); ++k)
    if (std::abs(grid.values[k]) > 1e6)
      io::fail(path, grid.lines[k / grid.column_axis.size()], "column " + std::to_string(k % grid.column_axis.size() + 2),
               "expected a battery power set point within +-1e6 W, found " + std::to_string(grid.values[k]));
  // Stored as (pedal, soc) for evaluation as power(pedal, soc).
  std::vector<double> v(grid.values.size());
  const std::size_t ns = grid.row_axis.size(), np = grid.column_axis.size();
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t j = 0; j < np; ++j) v[j * ns + i] = grid.values[i * np + j];
  return numerics::Table2D(grid.column_axis, grid.row_axis, std::move(v), numerics::Extrapolation::clamp,
                           path.filename().string());
}

}  // namespace

const char* to_string(StrategyKind kind) {
  switch (kind) {
    case StrategyKind::rule_based: return "rule-based";
    case StrategyKind::ecms: return "ecms";
    case StrategyKind::replay: return "replay";
  }
  return "?";
}

const char* to_string(Equivalence e) {
  switch (e) {
    case Equivalence::constant: return "constant";
    case Equivalence::adaptive: return "adaptive";
  }
  return "?";
}

namespace {
EcmsCalibration read_ecms(TomlReader& t) {
  EcmsCalibration e;
  const std::string kind = t.choice("equivalence", {to_string(Equivalence::constant), to_string(Equivalence::adaptive)});
  e.equivalence = kind == to_string(Equivalence::adaptive) ? Equivalence::adaptive : Equivalence::constant;
  // Beyond 0.01 ... 20 no car's fuel and electric paths compare (a factor near 1 / (engine x
  // electric path efficiency), 2 ... 4).
  e.s = t.number("s", io::between(0.01, 20));
  e.kp_per_soc = t.number("kp_per_soc", io::between(0, 1000));
  e.soc_target = t.number("soc_target", io::fraction);
  e.s_min = t.number("s_min", io::between(0.01, 20));
  e.s_max = t.number("s_max", io::between(0.01, 20));
  if (!(e.s_max >= e.s_min)) t.fail("s_max", "expected s_max >= s_min = " + std::to_string(e.s_min));
  e.decision_period_s = t.number("decision_period_s", io::between(0.001, 10));
  e.engine_speed_points = static_cast<int>(t.integer("engine_speed_points", 2, 500));
  e.engine_torque_points = static_cast<int>(t.integer("engine_torque_points", 2, 500));
  e.switch_margin_w = t.number("switch_margin_kw", io::between(0, 100)) * 1000.0;
  t.finish();
  return e;
}
}  // namespace

ControlCalibration load_control_calibration(const std::filesystem::path& file) {
  using units::kmh_to_m_s;
  using units::rpm_to_rad_s;
  auto root = TomlReader::open(file);
  ControlCalibration c;
  c.file = file;
  // The strategy; the calibration below is the rule-based strategy's (the default).
  if (root.has("strategy")) {
    const std::string kind = root.choice("strategy", {to_string(StrategyKind::rule_based), to_string(StrategyKind::ecms)});
    c.strategy = kind == to_string(StrategyKind::ecms) ? StrategyKind::ecms : StrategyKind::rule_based;
  }

  {
    auto t = root.table("pedal_map");
    c.pedal_peak_torque_fraction = curve(t, "pedal", "peak_torque_fraction", io::between(0.0, 1.1), io::fraction);
    // The mode control reads a pedal back from a torque (the lock-up's pedal less the grade's share).
    const auto& f = c.pedal_peak_torque_fraction.y();
    for (std::size_t k = 1; k < f.size(); ++k)
      if (!(f[k] > f[k - 1]))
        t.fail("peak_torque_fraction", "expected the torque fraction to rise strictly with the pedal, found " +
                                           std::to_string(f[k - 1]) + " then " + std::to_string(f[k]));
    c.pedal_of_peak_torque_fraction = numerics::Table1D(f, c.pedal_peak_torque_fraction.x(),
                                                        numerics::Extrapolation::clamp, t.key_path("peak_torque_fraction"));
    t.finish();
  }
  {
    auto t = root.table("variogram");
    auto& v = c.variogram;
    v.cruise_pedals = t.numbers("cruise_pedals", io::between(0.0, 0.99));
    v.level_out_pedals = t.numbers("level_out_pedals", io::Range{0.0, 0.99, true, true});
    v.level_out_pedals_line = t.line_of("level_out_pedals");
    v.shift_zone_1_2 = t.number("shift_zone_1_2", io::Range{0.0, 0.5, true, false});
    v.shift_zone_2_3 = t.number("shift_zone_2_3", io::Range{0.0, 0.5, true, false});
    // The variogram's speed grid: up to 400 km/h in steps of 0.1 to 20 km/h (at most 4 000
    // points: a finer grid adds nothing and a step of 1e-7 would not fit in memory).
    v.max_performance_below_m_s = t.number("max_performance_below_kmh", io::Range{0, 100, true, false}) * kmh_to_m_s;
    v.grid_max_speed_m_s = t.number("grid_max_speed_kmh", io::between(20, 400)) * kmh_to_m_s;
    v.grid_step_m_s = t.number("grid_step_kmh", io::between(0.1, 20)) * kmh_to_m_s;
    try {
      numerics::require_strictly_increasing(v.cruise_pedals, t.key_path("cruise_pedals"));
      numerics::require_strictly_increasing(v.level_out_pedals, t.key_path("level_out_pedals"));
    } catch (const std::invalid_argument& e) {
      t.fail("cruise_pedals", e.what());
    }
    if (v.cruise_pedals.front() != 0.0 || v.cruise_pedals.back() != 0.99)
      t.fail("cruise_pedals", "expected the cruising lines to run from 0 to 0.99");
    t.finish();
  }
  {
    auto t = root.table("mode_control");
    c.mode.lockup_steady_time_s = t.number("lockup_steady_time_s", io::between(0, 600));
    c.mode.lockup_steady_accel_m_s2 = t.number("lockup_steady_accel_m_s2", io::Range{0, 10, true, false});
    c.mode.downshift_delay_s = t.number("downshift_delay_s", io::between(0, 600));
    // Gradients of any road (within +-30 %), in per cent.
    c.mode.lockup_release_uphill = curve(t, "lockup_release_speed_kmh", "lockup_release_uphill_pct", io::between(0, 400),
                                         io::Range{0, 30, true, true}, kmh_to_m_s, 0.01);
    c.mode.lockup_release_downhill = curve(t, "lockup_release_speed_kmh", "lockup_release_downhill_pct",
                                           io::between(0, 400), io::Range{0, 30, true, true}, kmh_to_m_s, 0.01);
    c.mode.lockup_engage_fraction = t.number("lockup_engage_fraction", io::Range{0, 1, true, true});
    t.finish();
  }
  {
    auto t = root.table("electric_propulsion");
    auto& e = c.electric;
    e.soc_min = t.number("soc_min", io::fraction);
    e.soc_stop_margin = t.number("soc_stop_margin", io::between(0.0, 0.5));
    e.mode_1_pedal_min = t.number("mode_1_pedal_min", io::fraction);
    e.choice_pedal_rate_per_s = t.number("choice_pedal_rate_per_s", io::Range{0, 1000, true, false});
    e.max_speed_m_s = curve(t, "pedal", "max_speed_kmh", io::between(0.0, 1.1), io::between(0, 400), 1.0, kmh_to_m_s);
    e.reentry_speed_m_s = t.number("reentry_speed_kmh", io::between(0, 400)) * kmh_to_m_s;
    e.stop_speed_margin_m_s = t.number("stop_speed_margin_kmh", io::between(0, 100)) * kmh_to_m_s;
    e.traction_motor_max_torque_nm = t.number("traction_motor_max_torque_nm", io::Range{0, 1e4, true, false});
    e.match_speed_m_s = t.number("match_speed_kmh", io::Range{0, 400, true, false}) * kmh_to_m_s;
    e.ceiling_speed_m_s = t.number("ceiling_speed_kmh", io::Range{0, 400, true, false}) * kmh_to_m_s;
    t.finish();
  }
  {
    auto t = root.table("engine_start");
    // The generator cranks towards 100 ... 5000 rpm (below 100 rpm no engine fires).
    c.start.crank_target_rad_s = t.number("crank_target_rpm", io::between(100, 5000)) * rpm_to_rad_s;
    c.start.stop_below_rad_s = t.number("stop_below_rpm", io::between(10, 5000)) * rpm_to_rad_s;
    c.start.min_run_s = t.number("min_run_s", io::between(0, 600));
    c.start.min_off_s = t.number("min_off_s", io::between(0, 600));
    t.finish();
  }
  {
    auto t = root.table("engine_speed_control");
    // PI gains of the engine-speed control (2 and 6 here): beyond these bounds it is unstable.
    c.engine_speed.kp_nm_per_rad_s = t.number("kp_nm_per_rad_s", io::Range{0, 1000, true, false});
    c.engine_speed.ki_nm_per_rad = t.number("ki_nm_per_rad", io::between(0, 10000));
    t.finish();
  }
  {
    auto t = root.table("socogram");
    c.socogram.power_w[0] = socogram_table(t, "mode_1");
    c.socogram.power_w[1] = socogram_table(t, "mode_2");
    c.socogram.power_w[2] = socogram_table(t, "lockup");
    c.socogram.regen_power_w = curve(t, "regen_soc", "regen_power_kw", io::fraction, io::Range{-1000.0, 0.0}, 1.0, 1000.0);
    t.finish();
  }
  {
    auto t = root.table("brakes");
    c.regen_speed_min_m_s = t.number("regen_speed_min_kmh", io::between(0, 100)) * kmh_to_m_s;
    t.finish();
  }
  // ECMS (ecms.h): it shares the supervisor, the brakes and the electric drive above.
  if (auto t = root.optional_table("ecms")) c.ecms = read_ecms(*t);
  else if (c.strategy == StrategyKind::ecms) root.fail("strategy", "expected an [ecms] table for strategy = \"ecms\"");
  root.finish();
  return c;
}

}  // namespace hevsim::control
