#include "hybrid/sample.h"

namespace hevsim::hybrid {

const std::vector<sim::Field<Sample>>& Sample::fields() {
  using S = Sample;
  static const std::vector<sim::Field<Sample>> f = [] {
    auto columns = sim::trace_fields<S>();
    columns.insert(columns.end(), {
        {"effective_pedal", &S::effective_pedal},
        {"operating_mode", &S::operating_mode},
        {"engine_state", &S::engine_state},
        {"transmission_mode", &S::transmission_mode},
        {"shift_overlap", &S::shift_overlap},
        {"holding_line", &S::holding_line},
        {"engine_speed_rpm", &S::engine_speed_rpm},
        {"engine_set_point_rpm", &S::engine_set_point_rpm},
        {"engine_raw_set_point_rpm", &S::engine_raw_set_point_rpm},
        {"engine_torque_nm", &S::engine_torque_nm},
        {"engine_operating_speed_rpm", &S::engine_operating_speed_rpm},
        {"fuel_rate_g_s", &S::fuel_rate_g_s},
        {"coolant_temp_c", &S::coolant_temp_c},
        {"cold_factor", &S::cold_factor},
        {"generator_speed_rpm", &S::generator_speed_rpm},
        {"generator_torque_nm", &S::generator_torque_nm},
        {"generator_electric_power_w", &S::generator_electric_power_w},
        {"traction_motor_speed_rpm", &S::traction_motor_speed_rpm},
        {"traction_motor_torque_nm", &S::traction_motor_torque_nm},
        {"traction_motor_electric_power_w", &S::traction_motor_electric_power_w},
        {"battery_power_w", &S::battery_power_w},
        {"battery_power_set_w", &S::battery_power_set_w},
        {"battery_current_a", &S::battery_current_a},
        {"battery_voltage_v", &S::battery_voltage_v},
        {"soc", &S::soc},
        {"compensation_torque_nm", &S::compensation_torque_nm},
        {"friction_brake_torque_nm", &S::friction_brake_torque_nm},
        {"regen_wheel_torque_nm", &S::regen_wheel_torque_nm},
        {"wheel_torque_nm", &S::wheel_torque_nm},
        {"traction_force_n", &S::traction_force_n},
        {"transmission_drag_w", &S::transmission_drag_w},
    });
    return columns;
  }();
  return f;
}

}  // namespace hevsim::hybrid
