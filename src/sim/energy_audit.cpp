#include "sim/energy_audit.h"

#include <algorithm>
#include <cmath>

namespace hevsim::sim {

double EnergyAudit::sources_j() const {
  return fuel_j - battery_stored_change_j - kinetic_change_j - potential_change_j;
}

double EnergyAudit::sinks_j() const {
  return engine_loss_j() + generator_loss_j + traction_motor_loss_j + battery_resistive_loss_j +
         battery_coulombic_loss_j + auxiliary_j + transmission_drag_j + friction_brake_j + aerodynamic_j + rolling_j +
         engagement_loss_j;
}

double EnergyAudit::residual_relative() const {
  // Relative to the energy that flowed in: fuel plus what the battery and the motion gave back.
  const double scale = fuel_j + std::abs(battery_stored_change_j) + std::abs(kinetic_change_j) +
                       std::abs(potential_change_j) + friction_brake_j + aerodynamic_j + rolling_j;
  return scale > 0.0 ? residual_j() / scale : 0.0;
}

nlohmann::json EnergyAudit::to_json() const {
  auto kj = [](double j) { return j / 1000.0; };
  return {
      {"fuel_kj", kj(fuel_j)},
      {"engine_work_kj", kj(engine_work_j)},
      {"engine_loss_kj", kj(engine_loss_j())},
      {"generator_loss_kj", kj(generator_loss_j)},
      {"traction_motor_loss_kj", kj(traction_motor_loss_j)},
      {"battery_terminal_kj", kj(battery_terminal_j)},
      {"battery_stored_change_kj", kj(battery_stored_change_j)},
      {"battery_resistive_loss_kj", kj(battery_resistive_loss_j)},
      {"battery_coulombic_loss_kj", kj(battery_coulombic_loss_j)},
      {"auxiliary_kj", kj(auxiliary_j)},
      {"transmission_drag_kj", kj(transmission_drag_j)},
      {"friction_brake_kj", kj(friction_brake_j)},
      {"aerodynamic_kj", kj(aerodynamic_j)},
      {"rolling_kj", kj(rolling_j)},
      {"potential_change_kj", kj(potential_change_j)},
      {"kinetic_change_kj", kj(kinetic_change_j)},
      {"engagement_loss_kj", kj(engagement_loss_j)},
      {"sources_kj", kj(sources_j())},
      {"sinks_kj", kj(sinks_j())},
      {"residual_kj", kj(residual_j())},
      {"residual_relative", residual_relative()},
  };
}

}  // namespace hevsim::sim
