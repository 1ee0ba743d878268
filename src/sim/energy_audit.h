#pragma once
// The energy audit of a run: where the fuel's and the battery's energy went.
//
// Sources: fuel energy (lower heating value), stored battery energy drawn, decrease of
// kinetic (vehicle and rotating parts) and potential energy. Sinks: engine losses (fuel
// energy not turned into crankshaft work), generator and traction-motor losses (machine
// plus inverter), battery resistive and coulombic losses, auxiliaries, transmission drag,
// friction brakes, aerodynamic drag, rolling resistance, clutch and one-way-clutch
// engagement losses. residual = sources - sinks, reported relative to the sources.
#include <nlohmann/json.hpp>

namespace hevsim::sim {

struct EnergyAudit {
  double fuel_j = 0;
  double engine_work_j = 0;          // crankshaft work (net)
  double generator_loss_j = 0;
  double traction_motor_loss_j = 0;
  double battery_terminal_j = 0;     // energy delivered at the terminals (net, > 0 discharge)
  double battery_stored_change_j = 0;  // change of stored chemical energy
  double battery_resistive_loss_j = 0;
  double battery_coulombic_loss_j = 0;
  double auxiliary_j = 0;
  double transmission_drag_j = 0;
  double friction_brake_j = 0;
  double aerodynamic_j = 0;
  double rolling_j = 0;
  double potential_change_j = 0;     // m g dh
  double kinetic_change_j = 0;       // vehicle and all rotating members
  double engagement_loss_j = 0;      // clutch shifts and one-way-clutch catches

  double engine_loss_j() const { return fuel_j - engine_work_j; }
  double sources_j() const;
  double sinks_j() const;
  double residual_j() const { return sources_j() - sinks_j(); }
  double residual_relative() const;
  nlohmann::json to_json() const;
};

}  // namespace hevsim::sim
