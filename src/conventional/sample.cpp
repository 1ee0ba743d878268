#include "conventional/sample.h"

namespace hevsim::conventional {

const std::vector<sim::Field<Sample>>& Sample::fields() {
  using S = Sample;
  static const std::vector<sim::Field<Sample>> f = [] {
    auto columns = sim::trace_fields<S>();
    columns.insert(columns.end(), {
        {"gear", &S::gear},
        {"clutch_phase", &S::clutch_phase},
        {"clutch_locked", &S::clutch_locked},
        {"engine_speed_rpm", &S::engine_speed_rpm},
        {"engine_set_point_rpm", &S::engine_set_point_rpm},
        {"engine_torque_nm", &S::engine_torque_nm},
        {"fuel_rate_g_s", &S::fuel_rate_g_s},
        {"coolant_temp_c", &S::coolant_temp_c},
        {"cold_factor", &S::cold_factor},
        {"clutch_input_speed_rpm", &S::clutch_input_speed_rpm},
        {"clutch_torque_nm", &S::clutch_torque_nm},
        {"friction_brake_torque_nm", &S::friction_brake_torque_nm},
        {"wheel_torque_nm", &S::wheel_torque_nm},
        {"traction_force_n", &S::traction_force_n},
        {"transmission_drag_w", &S::transmission_drag_w},
    });
    return columns;
  }();
  return f;
}

}  // namespace hevsim::conventional
