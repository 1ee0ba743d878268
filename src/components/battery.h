#pragma once
// Battery pack: N_s modules in series per string, N_p parallel strings, internal-resistance model.
//
// Input per step: terminal power request P_req [W] (> 0 discharge, < 0 charge).
// Outputs: BatteryOutput. State (BatteryState, kept by the run): state of charge SOC (0..1).
//
// Pack quantities from module tables at the pack SOC:
//   V_oc = N_s v_oc(SOC),  R = (N_s / N_p) r(SOC), r = r_discharge for I > 0, r_charge for I < 0,
//   Q = N_p q_module [A h].
// Terminal power P = (V_oc - I R) I, solved exactly for the root nearer open circuit
//   I = 2 P / (V_oc + sqrt(V_oc^2 - 4 R P))   (the physically meaningful, high-voltage root).
// Limits on discharge: I <= I_dis_max, V >= V_min, I <= V_oc / (2R) (matched load), P <= P_dis_max,
// SOC > SOC_min; on charge: -I <= I_chg_max, V <= V_max, -P <= P_chg_max, SOC < SOC_max. A request
// outside them returns the nearest feasible power and names the binding limit.
// Energy flows (exact identity P = -P_stored - P_resistive - P_coulombic):
//   P_resistive = I^2 R;
//   discharge: P_stored = -V_oc I, P_coulombic = 0;
//   charge:    P_stored = -eta V_oc I (> 0), P_coulombic = -(1 - eta) V_oc I.
// SOC: dSOC/dt = -I_eff / Q, I_eff = I (discharge), eta I (charge); explicit Euler.
// evaluate() and advance() neither allocate nor do I/O. The SOC-dependent figures (V_oc, R and
// the bounds) are computed once per SOC change, not per call: evaluate() runs several times a step.
#include <algorithm>
#include <cmath>
#include <string>

#include "numerics/table.h"

namespace hevsim::components {

struct BatteryParams {
  std::string name;
  int modules_in_series = 0;
  int parallel_strings = 0;
  numerics::Table1D module_ocv_v;            // over SOC
  numerics::Table1D module_r_discharge_ohm;  // over SOC
  numerics::Table1D module_r_charge_ohm;     // over SOC
  double module_capacity_ah = 0;
  double module_nominal_voltage_v = 0;
  double coulombic_efficiency_charge = 1;  // eta
  double module_min_voltage_v = 0;
  double module_max_voltage_v = 0;
  double max_discharge_current_per_string_a = 0;
  double max_charge_current_per_string_a = 0;  // magnitude
  double max_discharge_power_w = 0;
  double max_charge_power_w = 0;  // magnitude
  double soc_min = 0;
  double soc_max = 1;
};

enum class BatteryLimit { none, power, current, voltage, matched_load, soc_window };
const char* to_string(BatteryLimit limit);

struct BatteryOutput {
  double terminal_power_w = 0;  // > 0 discharge
  double current_a = 0;         // > 0 discharge
  double terminal_voltage_v = 0;
  double open_circuit_voltage_v = 0;
  double resistive_loss_w = 0;
  double coulombic_loss_w = 0;
  double stored_power_w = 0;  // rate of change of stored chemical energy (< 0 discharging)
  BatteryLimit limit = BatteryLimit::none;
};

// A limit on the terminal power (a magnitude) and what sets it.
struct BatteryBound {
  double power_w;
  BatteryLimit limit;
};

// The battery's run state: the SOC and the pack's figures at it (open-circuit voltage,
// resistances and power bounds: computed once per SOC change, not per call, since the step asks
// for them several times), with the SOC tables' segment found last.
struct BatteryState {
  double soc = 0.0;
  double voc_v = 0, r_discharge_ohm = 0, r_charge_ohm = 0;
  BatteryBound discharge{0.0, BatteryLimit::none}, charge{0.0, BatteryLimit::none};  // charge: magnitude
  numerics::SegmentHint soc_hint;
};

class Battery {
 public:
  explicit Battery(BatteryParams params);

  const BatteryParams& params() const { return p_; }
  BatteryState state_at(double soc) const;
  void set_soc(BatteryState& state, double soc) const;

  BatteryOutput evaluate(const BatteryState& state, double terminal_power_request_w) const;
  // The electrical solution at a terminal power the bus already balanced (no limit applied).
  BatteryOutput solve(const BatteryState& state, double terminal_power_w) const;
  // The terminal power evaluate() would deliver for this request (the request within the
  // state's limits), without the electrical solution: the step's limit check.
  double allowed_power_w(const BatteryState& state, double terminal_power_request_w) const {
    return limited(state, terminal_power_request_w).power_w;
  }
  // Largest terminal powers at the state's SOC, both as positive magnitudes.
  double max_discharge_power_w(const BatteryState& state) const { return state.discharge.power_w; }
  double max_charge_power_w(const BatteryState& state) const { return state.charge.power_w; }
  // Integrates the SOC over a step.
  void advance(BatteryState& state, double dt_s, const BatteryOutput& out) const;

  double capacity_ah() const;
  double nominal_voltage_v() const;
  double energy_nominal_j() const;  // nominal voltage x capacity

 private:
  BatteryBound discharge_bound(const BatteryState& state) const;
  BatteryBound charge_bound(const BatteryState& state) const;
  BatteryBound limited(const BatteryState& state, double terminal_power_request_w) const;  // within the bounds
  void update_at_soc(BatteryState& state) const;
  BatteryParams p_;
  double series_per_string_;  // modules in series / parallel strings: module resistance to pack resistance
  double inv_capacity_c_;     // 1 / capacity in coulombs: a multiplication a step
  bool shared_soc_axis_;  // the three module tables on one SOC axis
  // The pack's figures from the module's (the bounds run every step).
  struct Pack {
    double modules_in_series, max_discharge_current_a, max_charge_current_a, min_voltage_v, max_voltage_v;
  };
  Pack pack_;
};

// (Inline: the step loop evaluates the battery every step.)
inline BatteryBound Battery::limited(const BatteryState& state, double p) const {
  if (p > 0) {
    const BatteryBound& b = state.discharge;
    if (p > b.power_w) return {b.power_w, b.limit};
  } else if (p < 0) {
    const BatteryBound& b = state.charge;
    if (-p > b.power_w) return {-b.power_w, b.limit};
  }
  return {p, BatteryLimit::none};
}

inline BatteryOutput Battery::evaluate(const BatteryState& state, double terminal_power_request_w) const {
  const BatteryBound allowed = limited(state, terminal_power_request_w);
  BatteryOutput out = solve(state, allowed.power_w);
  out.limit = allowed.limit;
  return out;
}

inline BatteryOutput Battery::solve(const BatteryState& state, double p) const {
  BatteryOutput out;
  const double voc = state.voc_v;
  const double r = p >= 0 ? state.r_discharge_ohm : state.r_charge_ohm;
  // At the matched load the discriminant is zero up to rounding: never negative.
  const double disc = std::max(0.0, voc * voc - 4.0 * r * p);
  const double i = 2.0 * p / (voc + std::sqrt(disc));
  out.terminal_power_w = p;
  out.current_a = i;
  out.open_circuit_voltage_v = voc;
  out.terminal_voltage_v = voc - i * r;
  out.resistive_loss_w = i * i * r;
  if (i >= 0) {
    out.stored_power_w = -voc * i;
    out.coulombic_loss_w = 0;
  } else {
    out.stored_power_w = -p_.coulombic_efficiency_charge * voc * i;
    out.coulombic_loss_w = -(1.0 - p_.coulombic_efficiency_charge) * voc * i;
  }
  return out;
}

}  // namespace hevsim::components
