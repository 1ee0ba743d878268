#pragma once
// What a hybrid run records each sample: the driveline columns and the power-split car's own
// (control unit modes, both machines, the battery, the torque compensation).
#include <vector>

#include "sim/time_series.h"

namespace hevsim::hybrid {

struct Sample : sim::DrivelineSample {
  double effective_pedal = 0;
  int operating_mode = 0, engine_state = 0;  // control::OperatingMode, control::EngineState
  int transmission_mode = 0;                 // 1, 2, 3
  int shift_overlap = 0;                     // 1: the step ran in a 1-2 shift's overlap (both clutches closed)
  int holding_line = 0;                      // 0 none, 1 the 1-2 shift line, 2 the lock-up line
  double engine_set_point_rpm = 0, engine_raw_set_point_rpm = 0;
  // The engine's operating point: engine_torque_nm and fuel_rate_g_s are evaluated (full-load
  // limit, fuel map) at the speed of the step's start, engine_speed_rpm is the step's end.
  double engine_operating_speed_rpm = 0;
  double generator_speed_rpm = 0, generator_torque_nm = 0, generator_electric_power_w = 0;
  double traction_motor_speed_rpm = 0, traction_motor_torque_nm = 0, traction_motor_electric_power_w = 0;
  double battery_power_w = 0, battery_power_set_w = 0, battery_current_a = 0, battery_voltage_v = 0, soc = 0;
  double compensation_torque_nm = 0, regen_wheel_torque_nm = 0;

  static const std::vector<sim::Field<Sample>>& fields();
};

}  // namespace hevsim::hybrid
