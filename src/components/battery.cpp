#include "components/battery.h"

#include <algorithm>
#include <cmath>

#include "numerics/units.h"

namespace hevsim::components {

const char* to_string(BatteryLimit limit) {
  switch (limit) {
    case BatteryLimit::none: return "none";
    case BatteryLimit::power: return "power";
    case BatteryLimit::current: return "current";
    case BatteryLimit::voltage: return "voltage";
    case BatteryLimit::matched_load: return "matched_load";
    case BatteryLimit::soc_window: return "soc_window";
  }
  return "?";
}

Battery::Battery(BatteryParams params)
    : p_(std::move(params)),
      series_per_string_(static_cast<double>(p_.modules_in_series) / p_.parallel_strings),
      inv_capacity_c_(1.0 / (p_.module_capacity_ah * p_.parallel_strings * units::ah_to_c)),
      shared_soc_axis_(p_.module_ocv_v.same_axis(p_.module_r_discharge_ohm) &&
                       p_.module_ocv_v.same_axis(p_.module_r_charge_ohm)),
      pack_{static_cast<double>(p_.modules_in_series), p_.max_discharge_current_per_string_a * p_.parallel_strings,
            p_.max_charge_current_per_string_a * p_.parallel_strings, p_.module_min_voltage_v * p_.modules_in_series,
            p_.module_max_voltage_v * p_.modules_in_series} {}

BatteryState Battery::state_at(double soc) const {
  BatteryState s;
  set_soc(s, soc);
  return s;
}

void Battery::set_soc(BatteryState& s, double soc) const {
  s.soc = soc;
  update_at_soc(s);
}

void Battery::update_at_soc(BatteryState& s) const {
  const double soc = s.soc;
  double voc, r_discharge, r_charge;
  if (shared_soc_axis_) {
    // One search on the common SOC axis (this runs every step the current flows).
    const auto at = p_.module_ocv_v.position(soc, s.soc_hint);
    voc = p_.module_ocv_v.at(at);
    r_discharge = p_.module_r_discharge_ohm.at(at);
    r_charge = p_.module_r_charge_ohm.at(at);
  } else {
    voc = p_.module_ocv_v(soc);
    r_discharge = p_.module_r_discharge_ohm(soc);
    r_charge = p_.module_r_charge_ohm(soc);
  }
  s.voc_v = pack_.modules_in_series * voc;
  s.r_discharge_ohm = r_discharge * series_per_string_;
  s.r_charge_ohm = r_charge * series_per_string_;
  s.discharge = discharge_bound(s);
  s.charge = charge_bound(s);
}
double Battery::capacity_ah() const { return p_.module_capacity_ah * p_.parallel_strings; }
double Battery::nominal_voltage_v() const { return p_.module_nominal_voltage_v * p_.modules_in_series; }
double Battery::energy_nominal_j() const { return nominal_voltage_v() * capacity_ah() * units::ah_to_c; }

// The largest current allowed by the current, voltage and (discharge) matched-load limits, turned
// into power, then capped by the power limit. P(I) rises with I up to the matched load, so the
// smallest current bound is the binding one.
BatteryBound Battery::discharge_bound(const BatteryState& s) const {
  if (s.soc <= p_.soc_min) return {0.0, BatteryLimit::soc_window};
  const double voc = s.voc_v;
  const double r = s.r_discharge_ohm;
  // One division: this runs every step the current flows, and a chain of divisions is slow.
  const double conductance = 1.0 / r;
  double i_cap = 0.5 * voc * conductance;
  BatteryLimit limit = BatteryLimit::matched_load;
  if (const double i = pack_.max_discharge_current_a; i < i_cap) {
    i_cap = i;
    limit = BatteryLimit::current;
  }
  if (const double i = (voc - pack_.min_voltage_v) * conductance; i < i_cap) {
    i_cap = std::max(0.0, i);
    limit = BatteryLimit::voltage;
  }
  const double p = (voc - i_cap * r) * i_cap;
  if (p_.max_discharge_power_w <= p) return {p_.max_discharge_power_w, BatteryLimit::power};
  return {p, limit};
}

BatteryBound Battery::charge_bound(const BatteryState& s) const {
  if (s.soc >= p_.soc_max) return {0.0, BatteryLimit::soc_window};
  const double voc = s.voc_v;
  const double r = s.r_charge_ohm;
  double i_cap = pack_.max_charge_current_a;  // magnitude
  BatteryLimit limit = BatteryLimit::current;
  if (const double i = (pack_.max_voltage_v - voc) * (1.0 / r); i < i_cap) {
    i_cap = std::max(0.0, i);
    limit = BatteryLimit::voltage;
  }
  const double p = (voc + i_cap * r) * i_cap;
  if (p_.max_charge_power_w <= p) return {p_.max_charge_power_w, BatteryLimit::power};
  return {p, limit};
}

void Battery::advance(BatteryState& s, double dt_s, const BatteryOutput& out) const {
  const double i_eff = out.current_a >= 0 ? out.current_a : p_.coulombic_efficiency_charge * out.current_a;
  const double next = std::clamp(s.soc - i_eff * dt_s * inv_capacity_c_, 0.0, 1.0);
  if (next == s.soc) return;  // no current (engine off at rest, ...): nothing to recompute
  s.soc = next;
  update_at_soc(s);
}

}  // namespace hevsim::components
