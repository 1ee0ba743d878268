#include "sim/time_series.h"

#include <fmt/format.h>

#include "io/csv.h"

namespace hevsim::sim {

const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"time_s", &Sample::time_s},
      {"target_speed_kmh", &Sample::target_speed_kmh},
      {"speed_kmh", &Sample::speed_kmh},
      {"acceleration_m_s2", &Sample::acceleration_m_s2},
      {"distance_m", &Sample::distance_m},
      {"grade_percent", &Sample::grade_percent},
      {"pedal", &Sample::pedal},
      {"brake", &Sample::brake},
      {"effective_pedal", &Sample::effective_pedal},
      {"operating_mode", &Sample::operating_mode},
      {"engine_state", &Sample::engine_state},
      {"transmission_mode", &Sample::transmission_mode},
      {"holding_line", &Sample::holding_line},
      {"engine_speed_rpm", &Sample::engine_speed_rpm},
      {"engine_set_point_rpm", &Sample::engine_set_point_rpm},
      {"engine_raw_set_point_rpm", &Sample::engine_raw_set_point_rpm},
      {"engine_torque_nm", &Sample::engine_torque_nm},
      {"fuel_rate_g_s", &Sample::fuel_rate_g_s},
      {"coolant_temp_c", &Sample::coolant_temp_c},
      {"cold_factor", &Sample::cold_factor},
      {"generator_speed_rpm", &Sample::generator_speed_rpm},
      {"generator_torque_nm", &Sample::generator_torque_nm},
      {"generator_electric_power_w", &Sample::generator_electric_power_w},
      {"traction_motor_speed_rpm", &Sample::traction_motor_speed_rpm},
      {"traction_motor_torque_nm", &Sample::traction_motor_torque_nm},
      {"traction_motor_electric_power_w", &Sample::traction_motor_electric_power_w},
      {"battery_power_w", &Sample::battery_power_w},
      {"battery_power_set_w", &Sample::battery_power_set_w},
      {"battery_current_a", &Sample::battery_current_a},
      {"battery_voltage_v", &Sample::battery_voltage_v},
      {"soc", &Sample::soc},
      {"compensation_torque_nm", &Sample::compensation_torque_nm},
      {"friction_brake_torque_nm", &Sample::friction_brake_torque_nm},
      {"regen_wheel_torque_nm", &Sample::regen_wheel_torque_nm},
      {"wheel_torque_nm", &Sample::wheel_torque_nm},
      {"traction_force_n", &Sample::traction_force_n},
      {"transmission_drag_w", &Sample::transmission_drag_w},
  };
  return c;
}

std::string TimeSeries::to_csv() const {
  const auto& cols = columns();
  std::string out;
  for (std::size_t j = 0; j < cols.size(); ++j) out += (j ? "," : "") + std::string(cols[j].name);
  out += "\n";
  for (const auto& s : samples) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      if (j) out += ',';
      out += fmt::format("{:.9g}", s.*(cols[j].field));
    }
    out += '\n';
  }
  return out;
}

void TimeSeries::write_csv(const std::filesystem::path& file) const { io::write_file_atomic(file, to_csv()); }

}  // namespace hevsim::sim
