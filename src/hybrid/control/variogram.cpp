#include "hybrid/control/variogram.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hevsim::control {

double PlantFigures::road_load_force_n(double speed_m_s, double grade) const {
  const double theta = std::atan(grade);
  return rolling_coefficient * mass_kg * gravity_m_s2 * std::cos(theta) +
         0.5 * air_density_kg_m3 * cd_a_m2 * speed_m_s * speed_m_s + mass_kg * gravity_m_s2 * std::sin(theta);
}

Variogram::Variogram(numerics::Table2D lines, double itot_shift_1_2, double itot_lockup,
                     std::vector<LevelOutPoint> level_out)
    : lines_(std::move(lines)),
      itot_shift_1_2_(itot_shift_1_2),
      itot_lockup_(itot_lockup),
      level_out_(std::move(level_out)) {}

double level_out_wheel_speed(const PlantFigures& p, const ControlCalibration& cal, double pedal) {
  const auto& lock = p.hybrid[2];
  const double demand = cal.pedal_peak_torque_fraction(pedal) * p.engine_peak_torque_nm;
  // Wheel force surplus of the engine alone in lock-up at wheel speed w.
  auto surplus = [&](double w) {
    const double torque = std::min(demand, p.engine_full_load_nm(w / p.itot_lockup));
    return lock.per_wheel[engine] * torque / p.wheel_radius_m - p.road_load_force_n(w * p.wheel_radius_m);
  };
  const double lo = p.engine_idle_rad_s * p.itot_lockup;
  const double hi = std::min(p.engine_max_rad_s * p.itot_lockup, cal.variogram.grid_max_speed_m_s / p.wheel_radius_m);
  // The stable level-out point: the highest speed where the surplus turns from + to -.
  const int n = 400;
  double a = -1.0;
  for (int i = n; i > 0; --i) {
    const double w0 = lo + (hi - lo) * (i - 1) / n, w1 = lo + (hi - lo) * i / n;
    if (surplus(w0) > 0.0 && surplus(w1) <= 0.0) {
      a = w0;
      double b = w1;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (a + b);
        (surplus(mid) > 0.0 ? a : b) = mid;
      }
      return 0.5 * (a + b);
    }
  }
  return -1.0;
}

Variogram build_variogram(const PlantFigures& p, const ControlCalibration& cal) {
  const auto& rules = cal.variogram;
  const double idle = p.engine_idle_rad_s, top = p.engine_max_rad_s;
  const double w_torque = p.engine_max_torque_rad_s, w_power = p.engine_max_power_rad_s;
  const double clamp_lo = idle, clamp_hi = top;
  auto clamp_engine = [&](double w) { return std::clamp(w, clamp_lo, clamp_hi); };

  std::vector<double> wheel;
  const double w_max = rules.grid_max_speed_m_s / p.wheel_radius_m;
  const double dw = rules.grid_step_m_s / p.wheel_radius_m;
  for (double w = 0.0; w < w_max + 0.5 * dw; w += dw) wheel.push_back(w);

  // 0.99: just outside the 1-2 zone on the mode-2 side, between max-torque and max-power speed.
  const double itot_99 = p.itot_shift_1_2 * (1.0 + 2.0 * rules.shift_zone_1_2);
  auto line_99 = [&](double w) { return clamp_engine(std::clamp(w / itot_99, w_torque, w_power)); };
  // 1.0 kickdown: inside the zone, halfway to its mode-1 edge.
  const double itot_kd = p.itot_shift_1_2 / (1.0 + 0.5 * rules.shift_zone_1_2);
  auto kickdown = [&](double w) { return clamp_engine(std::clamp(w / itot_kd, w_torque, w_power)); };
  // 1.1 maximum performance.
  auto max_performance = [&](double w) {
    if (w / p.itot_shift_1_2 >= w_power) return clamp_engine(w_power);  // mode 2
    const double w_min = std::max(idle, w / p.itot_shift_1_2);
    const int n = 400;
    for (int i = 0; i <= n; ++i) {
      const double w1 = w_power - (w_power - w_min) * i / n;
      const double share = 1.0 - (w / w1) / p.itot_shift_1_2;
      if (p.engine_full_load_nm(w1) * w1 * share <= p.generator_continuous_power_w) return clamp_engine(w1);
    }
    return clamp_engine(w_min);
  };

  // Level-out points fix the 0 line: line(p) = line0 + p/0.99 (line99 - line0) meets the lock-up line at w_p.
  std::vector<LevelOutPoint> points;
  std::vector<double> zero_w, zero_e;
  for (double pedal : rules.level_out_pedals) {
    const double w = level_out_wheel_speed(p, cal, pedal);
    if (w <= 0.0) continue;
    const double e_lock = w / p.itot_lockup;
    const double f = pedal / 0.99;
    const double e0 = (e_lock - f * line_99(w)) / (1.0 - f);
    points.push_back({pedal, w, e_lock});
    zero_w.push_back(w);
    zero_e.push_back(std::max(e0, idle));
  }
  if (points.size() < 2)
    throw std::invalid_argument(
        cal.file.string() + ":" + std::to_string(cal.variogram.level_out_pedals_line) +
        ": variogram.level_out_pedals: fewer than 2 of these pedals level the car in lock-up within the grid at a "
        "mass of " + std::to_string(static_cast<long>(p.mass_kg)) +
        " kg; expected pedals whose engine torque meets the road load (or a vehicle the engine can carry)");
  const numerics::Table1D zero_line(zero_w, zero_e, numerics::Extrapolation::linear, "line 0");
  auto line_0 = [&](double w) {
    if (w <= zero_w.front()) {
      // From idle at standstill to the first level-out point.
      return clamp_engine(idle + (zero_e.front() - idle) * w / zero_w.front());
    }
    return clamp_engine(zero_line(w));
  };

  // The level-out points are grid points, so the lines pass exactly through them.
  for (const auto& pt : points) wheel.push_back(pt.wheel_rad_s);
  std::sort(wheel.begin(), wheel.end());
  wheel.erase(std::unique(wheel.begin(), wheel.end(), [](double a, double b) { return b - a < 1e-9; }), wheel.end());

  std::vector<double> pedals = rules.cruise_pedals;
  pedals.push_back(1.0);
  pedals.push_back(1.1);
  std::vector<double> values;
  values.reserve(pedals.size() * wheel.size());
  for (double pedal : pedals)
    for (double w : wheel) {
      double e;
      if (pedal == 1.1) e = max_performance(w);
      else if (pedal == 1.0) e = kickdown(w);
      else e = line_0(w) + pedal / 0.99 * (line_99(w) - line_0(w));
      values.push_back(clamp_engine(e));
    }
  numerics::Table2D table(pedals, wheel, std::move(values), numerics::Extrapolation::clamp, "variogram");
  return Variogram(std::move(table), p.itot_shift_1_2, p.itot_lockup, std::move(points));
}

}  // namespace hevsim::control
