#pragma once
// The recorded time series of a run (an observer's record: the physics never writes it).
// One Sample per recorded step; columns carry their units in their names.
#include <filesystem>
#include <string>
#include <vector>

namespace hevsim::sim {

struct Sample {
  double time_s, target_speed_kmh, speed_kmh, acceleration_m_s2, distance_m, grade_percent;
  double pedal, brake, effective_pedal;
  double operating_mode, engine_state, transmission_mode, holding_line;
  double engine_speed_rpm, engine_set_point_rpm, engine_raw_set_point_rpm, engine_torque_nm, fuel_rate_g_s,
      coolant_temp_c, cold_factor;
  double generator_speed_rpm, generator_torque_nm, generator_electric_power_w;
  double traction_motor_speed_rpm, traction_motor_torque_nm, traction_motor_electric_power_w;
  double battery_power_w, battery_power_set_w, battery_current_a, battery_voltage_v, soc;
  double compensation_torque_nm, friction_brake_torque_nm, regen_wheel_torque_nm, wheel_torque_nm,
      traction_force_n, transmission_drag_w;
};

struct Column {
  const char* name;
  double Sample::*field;
};
const std::vector<Column>& columns();

struct TimeSeries {
  std::vector<Sample> samples;
  std::string to_csv() const;
  void write_csv(const std::filesystem::path& file) const;  // atomically
};

}  // namespace hevsim::sim
