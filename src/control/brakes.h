#pragma once
// The rule-based strategy's brakes: the brake pedal asks for a fraction of the friction
// brakes' maximum torque at the wheels; above a low speed the machines brake regeneratively
// first (within the regenerative line and their and the battery's limits: the torque split),
// and the friction brakes take the rest.
#include <algorithm>

namespace hevsim::control {

struct BrakeDemand {
  bool braking = false;
  double wheel_torque_nm = 0.0;  // magnitude the driver asks for
  bool regen_possible = false;   // fast enough to brake regeneratively
};

inline BrakeDemand brake_demand(double brake_pedal, double brake_max_torque_nm, double speed_m_s,
                                double regen_speed_min_m_s) {
  BrakeDemand b;
  b.braking = brake_pedal > 0.0;
  b.wheel_torque_nm = std::clamp(brake_pedal, 0.0, 1.0) * brake_max_torque_nm;
  b.regen_possible = b.braking && speed_m_s > regen_speed_min_m_s;
  return b;
}

// The friction brakes' torque: what the regenerative braking leaves of the demand.
inline double friction_brake_torque_nm(const BrakeDemand& b, double regen_wheel_torque_nm) {
  return b.braking ? std::max(0.0, b.wheel_torque_nm - regen_wheel_torque_nm) : 0.0;
}

}  // namespace hevsim::control
