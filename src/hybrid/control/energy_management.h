#pragma once
// The rule-based strategy's energy management (thesis 4.4.5, 4.4.6): the engine torque the
// pedal asks for (a torque-demand map of the peak torque, capped by the full-load curve) and
// the battery power set point, from the SOCogram of the transmission mode by pedal and SOC, or
// from the regenerative-braking line while braking, within the battery's limits. The torque
// split tracks the set point and compensates the engine torque while charging.
#include <array>

#include "hybrid/control/calibration.h"
#include "hybrid/control/plant.h"

namespace hevsim::control {

struct EnergyManagementState {
  std::array<numerics::Hint2D, 3> socogram_hints;
  numerics::SegmentHint regen_line_hint, pedal_torque_hint, full_load_hint;
};

struct HybridEnergyRequest {
  double engine_full_load_nm = 0.0;
  double engine_pedal_torque_nm = 0.0;  // 0 while braking
  double battery_power_set_w = 0.0;     // > 0 discharge
};

class EnergyManagement {
 public:
  EnergyManagement(const PlantFigures& plant, const ControlCalibration& cal) : plant_(plant), cal_(cal) {}

  // The regenerative-braking line's battery power (<= 0) at this SOC, within the battery's
  // charge limit (<= 0).
  double regen_line_w(EnergyManagementState& state, double soc, double battery_max_charge_w) const {
    return std::max(cal_.socogram.regen_power_w(soc, state.regen_line_hint), battery_max_charge_w);
  }

  // With the engine running in transmission mode `transmission_mode`.
  HybridEnergyRequest hybrid_request(EnergyManagementState& state, double pedal, double engine_rad_s,
                                     int transmission_mode, double soc, bool braking, bool regen_possible,
                                     double regen_line_w, double battery_max_charge_w,
                                     double battery_max_discharge_w) const;

 private:
  const PlantFigures& plant_;
  const ControlCalibration& cal_;
};

}  // namespace hevsim::control
