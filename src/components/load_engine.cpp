// Engine data: the hot fuel map and torque curves, extended to idle and maximum speed.
//
// Extension rules (documented in data/components/README.md, "Extensions made by hevsim"):
//  1. Full-load torque: from full_load_curve (the engine's own curve, as written), or else the
//     torque_curves column, whose points below full_load_valid_from_rpm are map artefacts and
//     dropped and whose first valid segment is extended linearly down to idle. Above the last
//     point the torque falls linearly to zero at max_speed_rpm (governor).
//  2. Fuel map below its first speed: constant fuel per revolution at the same torque,
//     m_dot(w, T) = m_dot(w_1, T) w / w_1, written as one added row at idle and one at the
//     firing speed (below idle, down to where the engine is fuelled at all); above its last
//     speed likewise, one added row at max_speed_rpm.
//  3. Motoring torque below its first speed: proportional to speed (zero at standstill, the
//     dominant linear term of ADVISOR's correlation); above the last speed: linear extrapolation.
//  4. Torque below the map's first column: the Willans line of each speed (least squares through
//     the lowest fuel_map_willans_rows columns), written as one added column at 0 N m; above the
//     last column up to the full-load peak: the line through the last two columns.
//
// Scaling (optional keys, ADVISOR's fc_trq_scale practice; absent = the measured engine):
//  torque_scale = s multiplies the full-load and motoring torques and the fuel map's torque
//  axis, and the fuel rates by s, so BSFC at (w, s T) equals the map's at (w, T).
//  speed_scale = k multiplies the speed axes of the curves and of the fuel map (and
//  full_load_valid_from_rpm, a property of the measured map), and the fuel rates by k, so
//  fuel per revolution, and BSFC at (k w, T), equal the map's at (w, T).
//  max_power_kw caps the full-load curve at P / w (on nodes every 25 rpm: within 0.01 % between).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "components/load.h"
#include "io/csv.h"
#include "io/error.h"
#include "numerics/units.h"

namespace hevsim::components {

namespace {

std::vector<double> to_rad_s(const std::vector<double>& rpm) {
  std::vector<double> out;
  for (double v : rpm) out.push_back(units::rpm(v));
  return out;
}

ColdStartParams read_cold_start(io::TomlReader& c, double thermostat_c) {
  ColdStartParams p;
  const std::string model = c.choice("model", {"off", "equation", "map"});
  p.model = model == "off" ? ColdStartModel::off : model == "map" ? ColdStartModel::map : ColdStartModel::equation;
  // Bounded: a cold engine burns at most a few times its hot fuel (ADVISOR's c is about 0.1).
  p.coefficient = c.number("fuel_coefficient", io::between(0, 5));
  p.exponent = c.number("fuel_exponent", io::Range{0, 5, true, false});
  p.reference_temp_c = c.number("reference_temp_c", io::between(-40, thermostat_c - 1));
  if (auto m = c.optional_table("measured_map")) {
    const auto file = m->file_path("cold_to_hot_ratio_map");
    const io::CsvGrid g = io::read_grid_csv(file, "speed_rpm/torque_Nm");
    for (std::size_t k = 0; k < g.values.size(); ++k)
      if (!(g.values[k] >= 0.1 && g.values[k] <= 10))
        io::fail(file, g.lines[k / g.column_axis.size()], "column " + std::to_string(k % g.column_axis.size() + 2),
                 "expected a cold-to-hot fuel ratio in [0.1, 10], found " + std::to_string(g.values[k]));
    p.cold_to_hot_ratio = numerics::Table2D(to_rad_s(g.row_axis), g.column_axis, g.values,
                                            numerics::Extrapolation::clamp, file.filename().string());
    p.map_cold_temp_c = m->number("map_cold_temp_c", io::between(-40, thermostat_c - 1));
    p.map_torque_scale = m->number("map_torque_scale", io::between(0.1, 10));
    m->finish();
  } else if (p.model == ColdStartModel::map) {
    c.fail("measured_map", "missing table (expected [cold_start.measured_map] when model = \"map\")");
  }
  c.finish();
  return p;
}

}  // namespace

double willans_line_at_zero_g_s(const std::vector<double>& torque_nm, const double* fuel_g_s, std::size_t n) {
  double mt = 0, mf = 0;
  for (std::size_t j = 0; j < n; ++j) {
    mt += torque_nm[j];
    mf += fuel_g_s[j];
  }
  mt /= static_cast<double>(n);
  mf /= static_cast<double>(n);
  double stf = 0, stt = 0;
  for (std::size_t j = 0; j < n; ++j) {
    stf += (torque_nm[j] - mt) * (fuel_g_s[j] - mf);
    stt += (torque_nm[j] - mt) * (torque_nm[j] - mt);
  }
  return mf - stf / stt * mt;
}

EngineParams load_engine(const std::filesystem::path& file) {
  auto toml = io::TomlReader::open(file);
  return load_engine(toml);
}

EngineParams load_engine(io::TomlReader& t) {
  EngineParams p;
  p.name = t.string("name");
  // Plausibility ranges: any combustion engine of a road vehicle (README "Validated ranges").
  const double idle_rpm = t.number("idle_speed_rpm", io::between(100, 3000));
  const double max_rpm = t.number("max_speed_rpm", io::Range{idle_rpm, 20000, true, false});
  const double firing_rpm = t.number("firing_speed_rpm", io::between(0, idle_rpm));
  p.idle_speed_rad_s = units::rpm(idle_rpm);
  p.max_speed_rad_s = units::rpm(max_rpm);
  p.firing_speed_rad_s = units::rpm(firing_rpm);
  p.inertia_kg_m2 = t.number("inertia_kg_m2", io::Range{0, 20, true, false});

  // Torque curves.
  const auto curves_file = t.file_path("torque_curves");
  const double speed_scale = t.number_or("speed_scale", 1.0, io::between(0.1, 10));
  const double scale = t.number_or("torque_scale", 1.0, io::between(0.1, 10));
  const io::CsvTable curves = io::read_csv(curves_file);
  auto speed = curves.column("speed_rpm");
  for (double& w : speed) w *= speed_scale;
  const auto motoring = curves.column("closed_throttle_torque_Nm");
  for (std::size_t i = 1; i < speed.size(); ++i)
    if (!(speed[i] > speed[i - 1]))
      io::fail(curves_file, curves.lines[i], "speed_rpm", "expected strictly increasing values, found " +
                                                             std::to_string(speed[i]) + " after " +
                                                             std::to_string(speed[i - 1]));
  std::vector<double> fx, fy;
  if (t.has("full_load_curve")) {
    // The engine's own full-load curve, taken as written (no scaling, no extension to idle).
    const auto file = t.file_path("full_load_curve");
    const io::CsvTable c = io::read_csv(file);
    const auto cs = c.column("speed_rpm"), ct = c.column("max_torque_Nm");
    for (std::size_t i = 0; i < cs.size(); ++i) {
      if (i > 0 && !(cs[i] > cs[i - 1]))
        io::fail(file, c.lines[i], "speed_rpm", "expected strictly increasing values, found " + std::to_string(cs[i]) +
                                                    " after " + std::to_string(cs[i - 1]));
      if (!(ct[i] >= 0.0 && ct[i] <= 1e4))
        io::fail(file, c.lines[i], "max_torque_Nm", "expected a full-load torque in [0, 10000] N m, found " + std::to_string(ct[i]));
      if (cs[i] > max_rpm) break;
      fx.push_back(cs[i]);
      fy.push_back(ct[i]);
    }
    if (cs.empty() || cs.front() > idle_rpm)
      io::fail(file, c.lines.empty() ? 0 : c.lines.front(), "speed_rpm",
               "expected the curve to start at or below idle_speed_rpm (" + std::to_string(idle_rpm) + ")");
    if (fx.size() < 2) t.fail("full_load_curve", "expected at least 2 points up to max_speed_rpm in " + file.string());
  } else {
    const double valid_from_rpm = t.number("full_load_valid_from_rpm", io::between(0, 20000)) * speed_scale;
    const auto full = curves.column("max_torque_Nm");
    for (std::size_t i = 0; i < full.size(); ++i)
      if (full[i] < 0 || full[i] > 1e4)
        io::fail(curves_file, curves.lines[i], "max_torque_Nm",
                 "expected a full-load torque in [0, 10000] N m, found " + std::to_string(full[i]));
    for (std::size_t i = 0; i < speed.size(); ++i) {
      if (speed[i] < valid_from_rpm) continue;
      if (fx.empty() && idle_rpm < speed[i]) {
        if (i + 1 >= speed.size()) break;
        const double slope = (full[i + 1] - full[i]) / (speed[i + 1] - speed[i]);
        const double at_idle = full[i] + slope * (idle_rpm - speed[i]);
        if (!(at_idle > 0))
          t.fail("full_load_valid_from_rpm", "expected a full-load curve that extends to a positive torque at idle, found " +
                                                 std::to_string(at_idle) + " N m");
        fx.push_back(idle_rpm);
        fy.push_back(at_idle);
      }
      if (speed[i] > max_rpm) break;
      fx.push_back(speed[i]);
      fy.push_back(full[i]);
    }
    if (fx.size() < 2)
      t.fail("full_load_valid_from_rpm", "expected at least 2 full-load points at or above it in " + curves_file.string());
    for (double& y : fy) y *= scale;
  }
  if (max_rpm > fx.back()) {
    fx.push_back(max_rpm);
    fy.push_back(0.0);
  }
  if (t.has("max_power_kw")) {
    const double cap_w = t.number("max_power_kw", io::Range{0, 2000, true, false}) * 1e3;
    std::vector<double> cx, cy;
    for (std::size_t i = 0; i + 1 < fx.size(); ++i)
      for (double x = fx[i]; x < fx[i + 1]; x += 25.0) {
        cx.push_back(x);
        cy.push_back(fy[i] + (fy[i + 1] - fy[i]) * (x - fx[i]) / (fx[i + 1] - fx[i]));
      }
    cx.push_back(fx.back());
    cy.push_back(fy.back());
    for (std::size_t i = 0; i < cx.size(); ++i) cy[i] = std::min(cy[i], cap_w / units::rpm(cx[i]));
    fx = std::move(cx);
    fy = std::move(cy);
  }
  const double peak_full_load_nm = *std::max_element(fy.begin(), fy.end());
  p.max_torque_nm = numerics::Table1D(to_rad_s(fx), fy, numerics::Extrapolation::clamp, "full-load torque");
  // From rest (0 N m at 0 rad/s) when the table starts above it.
  const std::size_t first = speed.front() > 0 ? 1 : 0;
  std::vector<double> mx(first + speed.size(), 0.0), my(first + speed.size(), 0.0);
  for (std::size_t i = 0; i < speed.size(); ++i) {
    if (motoring[i] > 0 || motoring[i] < -1e4)
      io::fail(curves_file, curves.lines[i], "closed_throttle_torque_Nm",
               "expected a torque in [-10000, 0] N m (drag), found " + std::to_string(motoring[i]));
    mx[first + i] = speed[i];
    my[first + i] = motoring[i] * scale;
  }
  p.motoring_torque_nm = numerics::Table1D(to_rad_s(mx), my, numerics::Extrapolation::linear, "motoring torque");

  // Hot fuel map.
  const auto fuel_file = t.file_path("fuel_rate_map");
  io::CsvGrid g = io::read_grid_csv(fuel_file, "speed_rpm/torque_Nm");
  // A fuel rate is >= 0 and below 200 g/s (8.5 MW of diesel: beyond any road vehicle's engine).
  for (std::size_t k = 0; k < g.values.size(); ++k)
    if (g.values[k] < 0 || g.values[k] > 200)
      io::fail(fuel_file, g.lines[k / g.column_axis.size()], "column " + std::to_string(k % g.column_axis.size() + 2),
               "expected a fuel rate in [0, 200] g/s, found " + std::to_string(g.values[k]));
  for (double& w : g.row_axis) w *= speed_scale;
  for (double& v : g.values) v *= speed_scale;
  for (double& c : g.column_axis) c *= scale;
  for (double& v : g.values) v *= scale;
  const std::size_t nc = g.column_axis.size();
  // A row added at `at` (0 or the end) at speed rpm: the row `from` at constant fuel per revolution.
  auto add_row = [&g](std::size_t at, double rpm, std::size_t from) {
    const std::size_t nr = g.row_axis.size(), n_columns = g.column_axis.size();
    std::vector<double> axis(nr + 1), values((nr + 1) * n_columns);
    for (std::size_t i = 0, k = 0; i <= nr; ++i) {
      const bool added = i == at;
      const std::size_t src = added ? from : k++;
      axis[i] = added ? rpm : g.row_axis[src];
      const double ratio = added ? rpm / g.row_axis[from] : 1.0;
      for (std::size_t j = 0; j < n_columns; ++j) values[i * n_columns + j] = g.values[src * n_columns + j] * ratio;
    }
    g.row_axis = std::move(axis);
    g.values = std::move(values);
  };
  if (idle_rpm < g.row_axis.front()) add_row(0, idle_rpm, 0);
  // Above the last map speed up to max speed: constant fuel per revolution at the same torque.
  if (max_rpm > g.row_axis.back()) add_row(g.row_axis.size(), max_rpm, g.row_axis.size() - 1);
  // Above the last torque row up to the full-load peak, and below the first down to 0 N m:
  // fuel rate linear in torque at each speed (Willans line), added as a column at each end.
  const long long willans_n = t.integer("fuel_map_willans_rows", 2, static_cast<long long>(nc));
  auto add_column = [&g](std::size_t at, double torque, auto&& value_of_row) {
    const std::size_t n = g.column_axis.size(), nr = g.row_axis.size();
    std::vector<double> axis(n + 1), values(nr * (n + 1));
    for (std::size_t j = 0; j <= n; ++j) axis[j] = j < at ? g.column_axis[j] : j == at ? torque : g.column_axis[j - 1];
    for (std::size_t i = 0; i < nr; ++i) {
      const double* row = g.values.data() + i * n;
      for (std::size_t j = 0; j <= n; ++j)
        values[i * (n + 1) + j] = j < at ? row[j] : j == at ? value_of_row(i, row) : row[j - 1];
    }
    g.column_axis = std::move(axis);
    g.values = std::move(values);
  };
  if (peak_full_load_nm > g.column_axis.back()) {
    const double t1 = g.column_axis[nc - 2], t2 = g.column_axis[nc - 1];
    add_column(nc, peak_full_load_nm, [&](std::size_t, const double* row) {
      return row[nc - 1] + (row[nc - 1] - row[nc - 2]) * (peak_full_load_nm - t2) / (t2 - t1);
    });
  }
  if (g.column_axis.front() > 0.0) {
    const auto n = static_cast<std::size_t>(willans_n);
    add_column(0, 0.0, [&](std::size_t i, const double* row) {
      const double a = willans_line_at_zero_g_s(g.column_axis, row, n);
      if (!(a > 0.0))
        t.fail("fuel_map_willans_rows", "expected a Willans line with a positive fuel rate at 0 N m; the line through "
                                        "the lowest " + std::to_string(n) + " torque rows at " +
                                            std::to_string(g.row_axis[i]) + " rpm gives " + std::to_string(a) + " g/s");
      return a;
    });
  }
  // Below idle down to the firing speed (the run-up after a start, an engine pulled below idle):
  // constant fuel per revolution at the same torque as well, one row at the firing speed, added
  // last so that the Willans line is fitted on measured rows only. Below the firing speed the
  // engine is not fuelled (Engine::evaluate).
  if (firing_rpm < g.row_axis.front()) add_row(0, firing_rpm, 0);
  p.fuel_rate_hot_g_s = numerics::Table2D(to_rad_s(g.row_axis), g.column_axis, g.values,
                                          numerics::Extrapolation::clamp, fuel_file.filename().string());

  auto fuel = t.table("fuel");
  p.fuel_density_g_per_l = fuel.number("density_g_per_l", io::between(500, 1200));
  p.fuel_lhv_j_per_g = fuel.number("lower_heating_value_mj_per_kg", io::between(10, 150)) * 1e3;
  p.co2_kg_per_l = fuel.number("co2_kg_per_l", io::Range{0, 5, true, false});
  fuel.finish();

  auto th = t.table("thermal");
  p.thermal.thermal_mass_j_per_k = th.number("thermal_mass_j_per_k", io::Range{0, 1e7, true, false});
  p.thermal.waste_heat_to_coolant_fraction = th.number("waste_heat_to_coolant_fraction", io::fraction);
  p.thermal.ambient_conductance_w_per_k = th.number("ambient_conductance_w_per_k", io::between(0, 1e5));
  p.thermal.thermostat_temp_c = th.number("thermostat_temp_c", io::between(40, 130));
  p.thermal.ambient_temp_c = th.number("ambient_temp_c", io::between(-40, p.thermal.thermostat_temp_c));
  th.finish();

  auto cold = t.table("cold_start");
  p.cold_start = read_cold_start(cold, p.thermal.thermostat_temp_c);
  t.finish();
  derive_engine_figures(p);
  return p;
}

}  // namespace hevsim::components
