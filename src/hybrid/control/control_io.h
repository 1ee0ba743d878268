#pragma once
// The control unit's inputs and outputs, every step (control_unit.h).
#include "hybrid/control/modes.h"

namespace hevsim::control {

struct ControlInputs {
  double pedal = 0.0;  // accelerator, 0 ... 1
  double brake = 0.0;  // brake pedal, 0 ... 1 (fraction of the friction brakes' maximum torque)
  double wheel_rad_s = 0.0, engine_rad_s = 0.0, generator_rad_s = 0.0, traction_motor_rad_s = 0.0;
  double acceleration_m_s2 = 0.0;  // measured vehicle acceleration
  double soc = 0.0;
  double battery_max_discharge_w = 0.0;  // >= 0
  double battery_max_charge_w = 0.0;     // <= 0
  double auxiliary_power_w = 0.0;
  double brake_max_torque_nm = 0.0;  // friction brakes' maximum torque at the wheels
  int transmission_mode = 0;         // 0 mode 1, 1 mode 2, 2 mode 3 (actual; in a shift's overlap the mode it left)
  // In a 1-2 shift's overlap (both modes' clutches closed, the one ratio they share): the
  // oncoming mode (0 mode 1, 1 mode 2); -1 not shifting. `overlap_ends`: the clutch of the mode
  // not wanted opens at this step's end.
  int overlap_oncoming_mode = -1;
  bool overlap_ends = false;
  // The part of the overlap's time one step takes (step / shift time): the rate of the torque
  // phase's ramp (TorqueSplit::overlap).
  double overlap_step_fraction = 0.0;
  bool engine_held = true;           // the one-way clutch holds the engine at rest
  double grade = 0.0;                // road grade from the inclination sensor (rise over run)
};

struct ControlOutputs {
  double engine_torque_nm = 0.0;
  bool fuel_on = false;
  double generator_torque_nm = 0.0;
  double traction_motor_torque_nm = 0.0;
  double friction_brake_torque_nm = 0.0;  // magnitude, at the wheels
  int wanted_transmission_mode = 0;

  // Recorded state of the modules
  OperatingMode mode = OperatingMode::electric_2;
  EngineState engine_state = EngineState::off;
  double effective_pedal = 0.0;
  double raw_set_point_rad_s = 0.0;  // the pedal's own variogram line
  double set_point_rad_s = 0.0;      // after the mode hysteresis
  int holding_line = 0;              // 0 none, 1 the 1-2 shift line, 2 the lock-up line
  double battery_power_set_w = 0.0;  // SOCogram (or regen line)
  double compensation_torque_nm = 0.0;
  double regen_wheel_torque_nm = 0.0;
  bool max_performance = false;
  bool hill_hold = false;  // the hill hold keeps the friction brakes on
};

}  // namespace hevsim::control
