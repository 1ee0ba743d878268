#include "hybrid/control/strategy_parts.h"

#include <algorithm>
#include <cmath>

#include "hybrid/control/control_unit.h"

namespace hevsim::control {

StrategyParts::StrategyParts(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
                             const MachineMaps* maps)
    : plant_(plant), cal_(cal), supervisor_(plant, cal), energy_(plant, cal), split_(plant, cal, variogram, maps) {}

void StrategyParts::initial_state(StrategyState& s, bool engine_running, int transmission_mode) const {
  s.supervisor.engine_state = engine_running ? EngineState::running : EngineState::off;
  s.supervisor.electric_mode = std::min(transmission_mode, 1);
  s.supervisor.electric_allowed = !engine_running;
}

StepFrame StrategyParts::begin(StrategyState& s, const MachineMaps& maps, const ControlInputs& in) const {
  StepFrame f;
  f.wheel_rad_s = in.wheel_rad_s;
  f.speed_m_s = in.wheel_rad_s * plant_.wheel_radius_m;
  f.standstill = std::abs(f.speed_m_s) < 0.1;
  f.transmission_mode = in.transmission_mode;
  f.electric_mode = std::min(in.transmission_mode, 1);
  f.mode_changed = in.transmission_mode != s.last_transmission_mode;
  if (f.mode_changed) {
    s.split.engine_speed = {};
    s.last_transmission_mode = in.transmission_mode;
  }
  // The regenerative line only where used (a lookup a step saved otherwise).
  f.brake = brake_demand(in.brake, in.brake_max_torque_nm, f.speed_m_s, cal_.regen_speed_min_m_s);
  f.regen_line_w = f.brake.regen_possible ? energy_.regen_line_w(s.energy, in.soc, in.battery_max_charge_w) : 0.0;
  f.split = {f.wheel_rad_s,
             f.speed_m_s,
             in.engine_rad_s,
             in.generator_rad_s,
             in.traction_motor_rad_s,
             in.pedal,
             maps.torque_limits(in.generator_rad_s, in.traction_motor_rad_s),
             f.brake,
             in.auxiliary_power_w,
             in.acceleration_m_s2,
             in.soc};
  return f;
}

SupervisorDecision StrategyParts::supervise(StrategyState& s, const StepFrame& f, const ControlInputs& in,
                                            double dt_s) const {
  return supervisor_.step(s.supervisor, {in.pedal, f.speed_m_s, f.standstill, in.soc, in.engine_rad_s, in.engine_held,
                                         f.transmission_mode, dt_s});
}

void StrategyParts::take(StrategyState& s, const SupervisorDecision& sup, ControlOutputs& out) const {
  if (sup.engine_fired) s.split.engine_speed = {};
  out.effective_pedal = sup.effective_pedal;
  out.max_performance = sup.max_performance;
  out.engine_state = sup.engine_state;
}

SplitTorques StrategyParts::electric(StrategyState& s, const MachineMaps& maps, const StepFrame& f,
                                     const ControlInputs& in, EngineState engine_state, double drive_nm, double dt_s,
                                     ControlOutputs& out) const {
  // The engine is not fuelled. At rest with the engine held, the take-off mode is engaged first
  // (all clutches are synchronous at rest); only then does the generator crank the engine.
  const int take_off_mode = s.supervisor.electric_mode;
  const bool engaging = f.standstill && in.engine_held && f.transmission_mode != take_off_mode;
  // The take-off mode is engaged only so (a car creeping off, its engine not held, keeps its
  // mode: the drive torque for one mode would act in the other's gearing against the take-off).
  out.wanted_transmission_mode = engaging ? take_off_mode : f.electric_mode;
  const SplitTorques torques = split_.electric(s.split, maps, f.split, f.electric_mode, engine_state, engaging,
                                               drive_nm, f.regen_line_w, in.battery_max_discharge_w, dt_s);
  out.set_point_rad_s = torques.set_point_rad_s;          // the cranking target (0: none)
  out.battery_power_set_w = torques.battery_power_set_w;  // the regen line (0: none)
  return torques;
}

void StrategyParts::finish(StrategyState& s, const StepFrame& f, const ControlInputs& in, EngineState engine_state,
                           const SplitTorques& torques, bool dragged, ControlOutputs& out) const {
  const int tmode = f.transmission_mode;
  const double hold_brake_nm =
      hill_hold_torque_nm(s.hill_hold, plant_, in.grade, f.standstill, f.brake.braking, in.engine_held, engine_state,
                          tmode, torques.engine_nm, torques.generator_nm, torques.traction_motor_nm);
  out.hill_hold = s.hill_hold.armed;
  out.engine_torque_nm = torques.engine_nm;
  out.fuel_on = engine_state == EngineState::running && !dragged;
  out.generator_torque_nm = torques.generator_nm;
  out.traction_motor_torque_nm = torques.traction_motor_nm;
  out.regen_wheel_torque_nm = torques.regen_wheel_nm;
  out.friction_brake_torque_nm = std::max(friction_brake_torque_nm(f.brake, torques.regen_wheel_nm),
                                          std::min(hold_brake_nm, in.brake_max_torque_nm));
  if (engine_state != EngineState::running)
    out.mode = f.electric_mode == 0 ? OperatingMode::electric_1 : OperatingMode::electric_2;
  else out.mode = tmode == 0 ? OperatingMode::hybrid_1 : tmode == 1 ? OperatingMode::hybrid_2 : OperatingMode::lockup;
}

}  // namespace hevsim::control
