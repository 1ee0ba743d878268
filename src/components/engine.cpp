#include "components/engine.h"

#include <algorithm>
#include <cmath>

#include "numerics/units.h"

namespace hevsim::components {

void derive_engine_figures(EngineParams& p) {
  p.max_power_w = 0;
  p.peak_torque_nm = 0;
  auto visit = [&p](double w) {
    const double t = p.max_torque_nm(w);
    if (t * w > p.max_power_w) {
      p.max_power_w = t * w;
      p.max_power_speed_rad_s = w;
    }
    if (t > p.peak_torque_nm) {
      p.peak_torque_nm = t;
      p.peak_torque_speed_rad_s = w;
    }
  };
  for (double w : p.max_torque_nm.x())
    if (w >= p.idle_speed_rad_s && w <= p.max_speed_rad_s) visit(w);
  for (double w = p.idle_speed_rad_s; w <= p.max_speed_rad_s; w += units::rpm(1.0)) visit(w);
}

Engine::Engine(EngineParams params)
    : p_(std::move(params)),
      curves_share_axis_(p_.max_torque_nm.same_axis(p_.motoring_torque_nm)),
      inv_thermal_mass_(1.0 / p_.thermal.thermal_mass_j_per_k) {}

const Engine::Curves& Engine::curves_at(EngineState::Lookup& c, double speed_rad_s) const {
  if (speed_rad_s == c.speed_rad_s) return c;
  c.speed_rad_s = speed_rad_s;
  if (curves_share_axis_ && speed_rad_s >= 0.0) {
    const auto at = p_.max_torque_nm.position(speed_rad_s, c.curves_hint);
    c.max_torque_nm = std::max(0.0, p_.max_torque_nm.at(at));
    c.motoring_torque_nm = std::min(0.0, p_.motoring_torque_nm.at(at));
  } else {
    // (The same as max_torque_nm() and motoring_torque_nm(), each through its hint.)
    c.max_torque_nm = std::max(0.0, p_.max_torque_nm(speed_rad_s, c.curves_hint));
    c.motoring_torque_nm = std::min(0.0, p_.motoring_torque_nm(std::max(0.0, speed_rad_s), c.motoring_hint));
  }
  return c;
}

double Engine::max_torque_nm(double speed_rad_s) const { return std::max(0.0, p_.max_torque_nm(speed_rad_s)); }

double Engine::motoring_torque_nm(double speed_rad_s) const {
  return std::min(0.0, p_.motoring_torque_nm(std::max(0.0, speed_rad_s)));
}

double Engine::fuel_rate_hot_g_s(double speed_rad_s, double torque_nm) const {
  numerics::Hint2D hint;
  return fuel_rate_hot_g_s(speed_rad_s, torque_nm, max_torque_nm(speed_rad_s), hint);
}

double Engine::cold_factor(double coolant_temp_c, double speed_rad_s, double torque_nm) const {
  const ColdStartParams& c = p_.cold_start;
  const double t_stat = p_.thermal.thermostat_temp_c;
  switch (c.model) {
    case ColdStartModel::off:
      return 1.0;
    case ColdStartModel::equation: {
      const double lambda = std::clamp((t_stat - coolant_temp_c) / (t_stat - c.reference_temp_c), 0.0, 1.0);
      if (lambda == 0.0) return 1.0;  // warm: pow(0, exponent > 0) is 0
      return 1.0 + c.coefficient * std::pow(lambda, c.exponent);
    }
    case ColdStartModel::map: {
      const double lambda = std::clamp((t_stat - coolant_temp_c) / (t_stat - c.map_cold_temp_c), 0.0, 1.0);
      const double ratio = c.cold_to_hot_ratio(speed_rad_s, std::max(0.0, torque_nm) * c.map_torque_scale);
      return 1.0 + (ratio - 1.0) * lambda;
    }
  }
  return 1.0;
}

}  // namespace hevsim::components
