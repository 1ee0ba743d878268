#include "hybrid/control/energy_management.h"

#include <algorithm>

namespace hevsim::control {

HybridEnergyRequest EnergyManagement::hybrid_request(EnergyManagementState& s, double pedal, double engine_rad_s,
                                                     int tmode, double soc, bool braking, bool regen_possible,
                                                     double regen_line_w, double battery_max_charge_w,
                                                     double battery_max_discharge_w) const {
  HybridEnergyRequest r;
  r.engine_full_load_nm = plant_.engine_full_load_nm(engine_rad_s, s.full_load_hint);
  r.engine_pedal_torque_nm =
      braking ? 0.0
              : std::min(cal_.pedal_peak_torque_fraction(std::min(pedal, 1.0), s.pedal_torque_hint) *
                             plant_.engine_peak_torque_nm,
                         r.engine_full_load_nm);
  const double p_set = regen_possible ? regen_line_w
                                      : cal_.socogram.power_w[tmode](braking ? 0.0 : pedal, soc, s.socogram_hints[tmode]);
  r.battery_power_set_w = std::clamp(p_set, battery_max_charge_w, battery_max_discharge_w);
  return r;
}

}  // namespace hevsim::control
