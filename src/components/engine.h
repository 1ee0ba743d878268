#pragma once
// Diesel engine (fuel converter): quasi-static torque and fuel rate, lumped coolant warm-up.
//
// Inputs per step: crankshaft speed w [rad/s] (>= 0), torque request T_req [N m], fuel_on.
// Outputs: EngineOutput (brake torque, fuel rate with the cold factor, fuel power, flags).
// State: coolant temperature T_c [C].
//
// Torque: T_mot(w) <= T <= T_max(w). The engine is fuelled when fuel_on, w >= firing speed and
// T_req > T_mot(w); then T = min(T_req, T_max(w)) and the fuel rate is
//   m_dot = m_dot_hot(w, clip(T, 0, T_max(w))) * factor(T_c, w, T).
// Otherwise the fuel is cut: m_dot = 0 and T = T_mot(w) (closed-throttle drag, negative).
// Fuel power P_fuel = m_dot * LHV. Brake power P_b = T * w.
//
// Cold factor: "equation" (ADVISOR): factor = 1 + c * lambda^e,
//   lambda = clip((T_tstat - T_c) / (T_tstat - T_ref), 0, 1);
// "map" (ADVISOR map mode): factor = 1 + (r(w, s T) - 1) * clip((T_tstat - T_c) / (T_tstat - T_map), 0, 1)
//   with r the measured cold/hot fuel ratio, s a torque scale from the measured engine to this one;
// "off": factor = 1.
//
// Thermal: C dT_c/dt = f_cool * (P_fuel - P_b) - G_amb * (T_c - T_amb), explicit Euler, and the
// thermostat holds T_c at T_tstat once reached (the radiator takes the excess). P_fuel - P_b
// includes the friction work when the engine is dragged (P_b < 0).
//
// Sign convention: positive torque drives the shaft; the motoring torque is negative.
// evaluate() and advance() neither allocate nor do I/O.
#include <algorithm>
#include <cmath>
#include <string>

#include "numerics/table.h"

namespace hevsim::components {

enum class ColdStartModel { off, equation, map };

struct ColdStartParams {
  ColdStartModel model = ColdStartModel::equation;
  double coefficient = 0.10;     // c
  double exponent = 0.65;        // e
  double reference_temp_c = 20;  // T_ref: lambda = 1 at and below it
  numerics::Table2D cold_to_hot_ratio;  // r over (speed rad/s, torque N m of the measured engine); map mode
  double map_cold_temp_c = 21.1;        // T_map: coolant temperature of the measured cold map
  double map_torque_scale = 1.0;        // s: torque of the measured engine per N m of this engine
};

struct EngineThermalParams {
  double thermal_mass_j_per_k = 0;            // C
  double waste_heat_to_coolant_fraction = 0;  // f_cool
  double ambient_conductance_w_per_k = 0;     // G_amb
  double thermostat_temp_c = 0;               // T_tstat
  double ambient_temp_c = 0;                  // T_amb
};

struct EngineParams {
  std::string name;
  numerics::Table2D fuel_rate_hot_g_s;  // over (speed rad/s, torque N m), extended to idle by the loader
  numerics::Table1D max_torque_nm;      // full-load torque over speed rad/s (extended to idle and max speed)
  numerics::Table1D motoring_torque_nm; // closed-throttle torque (< 0) over speed rad/s
  double inertia_kg_m2 = 0;
  double idle_speed_rad_s = 0;
  double max_speed_rad_s = 0;
  double firing_speed_rad_s = 0;
  double fuel_density_g_per_l = 0;
  double fuel_lhv_j_per_g = 0;
  double co2_kg_per_l = 0;
  EngineThermalParams thermal;
  ColdStartParams cold_start;
  // Derived from the full-load curve by derive_engine_figures().
  double max_power_w = 0;
  double max_power_speed_rad_s = 0;
  double peak_torque_nm = 0;
  double peak_torque_speed_rad_s = 0;
};

// Fills the derived figures (max power and its speed, peak torque and its speed) by scanning
// the full-load curve between idle and maximum speed (table nodes and 1 rpm steps).
void derive_engine_figures(EngineParams& p);

struct EngineOutput {
  double torque_nm = 0;
  double fuel_rate_g_s = 0;  // cold factor applied
  double fuel_power_w = 0;   // fuel_rate * LHV
  double cold_factor = 1;
  bool fuel_cut = false;        // no fuel: dragged, fuel_on false or below firing speed
  bool torque_limited = false;  // the request exceeded the full-load torque
};

// The engine's run state: the coolant temperature, and the run's memory of its lookups (the
// curves at the last speed, and the curves' and the fuel map's segments found last: at rest or
// stopped the engine is evaluated at 0 rad/s step after step, and running, both curves share one
// speed search when they share the axis). The memory changes no number.
struct EngineState {
  double coolant_temp_c = 0.0;
  struct Lookup {
    double speed_rad_s = std::nan(""), max_torque_nm = 0.0, motoring_torque_nm = 0.0;
    numerics::SegmentHint curves_hint, motoring_hint;
    numerics::Hint2D fuel_map_hint;
  } lookup;
};

class Engine {
 public:
  explicit Engine(EngineParams params);

  const EngineParams& params() const { return p_; }
  EngineState initial_state(double coolant_temp_c) const { return {coolant_temp_c, {}}; }
  double max_torque_nm(double speed_rad_s) const;
  double motoring_torque_nm(double speed_rad_s) const;  // negative
  double fuel_rate_hot_g_s(double speed_rad_s, double torque_nm) const;
  // The same with the full-load torque at this speed already known (evaluate() has it).
  double fuel_rate_hot_g_s(double speed_rad_s, double torque_nm, double max_torque_nm,
                           numerics::Hint2D& fuel_map_hint) const;
  double cold_factor(double coolant_temp_c, double speed_rad_s, double torque_nm) const;

  // The engine's output at the state's coolant temperature (the state's lookup memory is updated).
  EngineOutput evaluate(EngineState& state, double speed_rad_s, double torque_request_nm, bool fuel_on) const;
  // Integrates the coolant temperature over a step.
  void advance(EngineState& state, double dt_s, const EngineOutput& out, double speed_rad_s) const;

 private:
  using Curves = EngineState::Lookup;
  const Curves& curves_at(EngineState::Lookup& memo, double speed_rad_s) const;
  EngineParams p_;
  bool curves_share_axis_;
  double inv_thermal_mass_;  // 1 / J/K: a multiplication a step
};

// (Inline: every step.)
inline double Engine::fuel_rate_hot_g_s(double speed_rad_s, double torque_nm, double max_torque_nm,
                                        numerics::Hint2D& fuel_map_hint) const {
  const double t = std::clamp(torque_nm, 0.0, max_torque_nm);
  return std::max(0.0, p_.fuel_rate_hot_g_s(speed_rad_s, t, fuel_map_hint));
}

inline EngineOutput Engine::evaluate(EngineState& state, double speed_rad_s, double torque_request_nm,
                                     bool fuel_on) const {
  EngineOutput out;
  const Curves& c = curves_at(state.lookup, speed_rad_s);
  const double t_mot = c.motoring_torque_nm;
  if (!fuel_on || speed_rad_s < p_.firing_speed_rad_s || torque_request_nm <= t_mot) {
    out.torque_nm = t_mot;
    out.fuel_cut = true;
    return out;
  }
  const double t_max = c.max_torque_nm;
  out.torque_limited = torque_request_nm > t_max;
  out.torque_nm = std::min(torque_request_nm, t_max);
  out.cold_factor = cold_factor(state.coolant_temp_c, speed_rad_s, out.torque_nm);
  out.fuel_rate_g_s = fuel_rate_hot_g_s(speed_rad_s, out.torque_nm, t_max, state.lookup.fuel_map_hint) * out.cold_factor;
  out.fuel_power_w = out.fuel_rate_g_s * p_.fuel_lhv_j_per_g;
  return out;
}

inline void Engine::advance(EngineState& state, double dt_s, const EngineOutput& out, double speed_rad_s) const {
  double& coolant_temp_c = state.coolant_temp_c;
  const EngineThermalParams& th = p_.thermal;
  const double heat_w = th.waste_heat_to_coolant_fraction * (out.fuel_power_w - out.torque_nm * speed_rad_s);
  const double loss_w = th.ambient_conductance_w_per_k * (coolant_temp_c - th.ambient_temp_c);
  const double next = coolant_temp_c + dt_s * (heat_w - loss_w) * inv_thermal_mass_;
  // The thermostat opens at T_tstat: warming stops there (and never exceeds a higher start value).
  coolant_temp_c = std::min(next, std::max(coolant_temp_c, th.thermostat_temp_c));
}

}  // namespace hevsim::components
