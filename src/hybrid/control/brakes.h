#pragma once
// The rule-based strategy's brakes: the brake pedal asks for a fraction of the friction
// brakes' maximum torque at the wheels; above a low speed the machines brake regeneratively
// first (within the regenerative line and their and the battery's limits: the torque split),
// and the friction brakes take the rest; standing uphill, the hill hold keeps them on.
#include <algorithm>
#include <cmath>

#include "hybrid/control/modes.h"
#include "hybrid/control/plant.h"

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

// The hill hold: armed whenever the car stands uphill; released once the drive torque at the
// wheels holds the car against gravity and rolling resistance and the driver is off the brake,
// or when the car moves. Meanwhile the friction brakes hold the car at rest, where the take-off
// mode engages and the generator cranks the engine: a car whose drive cannot hold it stays
// held rather than rolling back.
struct HillHoldState {
  bool armed = false;
};

// The friction-brake torque the hill hold asks for (0: released). `drive_wheel_torque_nm`: the
// wheel torque of the torques the control unit commands; `hold_wheel_torque_nm`: what holds the
// car on the grade.
inline double hill_hold_torque_nm(HillHoldState& s, double grade, bool standstill, bool braking,
                                  double drive_wheel_torque_nm, double hold_wheel_torque_nm) {
  if (!(grade > 0.0)) {
    s.armed = false;
    return 0.0;
  }
  if (standstill) s.armed = true;
  if (!s.armed) return 0.0;
  if (!standstill || (!braking && drive_wheel_torque_nm >= hold_wheel_torque_nm)) {
    s.armed = false;
    return 0.0;
  }
  return hold_wheel_torque_nm + std::abs(drive_wheel_torque_nm);
}

// The hill hold for the torques a strategy commands: the drive's wheel torque by virtual power
// (the electric modes' kinematics while the engine is held and not running), against what holds
// the car on the grade.
inline double hill_hold_torque_nm(HillHoldState& s, const PlantFigures& plant, double grade, bool standstill,
                                  bool braking, bool engine_held, EngineState engine_state, int transmission_mode,
                                  double engine_nm, double generator_nm, double traction_motor_nm) {
  if (!(grade > 0.0)) {
    s.armed = false;
    return 0.0;
  }
  const double theta = std::atan(grade);
  const double hold_nm = plant.mass_kg * plant.gravity_m_s2 *
                         (std::sin(theta) + plant.rolling_coefficient * std::cos(theta)) * plant.wheel_radius_m;
  const bool held_engine = engine_held && engine_state != EngineState::running;
  const auto& per_wheel = held_engine ? plant.electric[std::min(transmission_mode, 1)].per_wheel
                                      : plant.hybrid[transmission_mode].per_wheel;
  const double q_drive =
      per_wheel[engine] * engine_nm + per_wheel[generator] * generator_nm + per_wheel[traction_motor] * traction_motor_nm;
  return hill_hold_torque_nm(s, grade, standstill, braking, q_drive, hold_nm);
}

// The friction brakes' torque: what the regenerative braking leaves of the demand.
inline double friction_brake_torque_nm(const BrakeDemand& b, double regen_wheel_torque_nm) {
  return b.braking ? std::max(0.0, b.wheel_torque_nm - regen_wheel_torque_nm) : 0.0;
}

}  // namespace hevsim::control
