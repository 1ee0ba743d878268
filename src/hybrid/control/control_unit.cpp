#include "hybrid/control/control_unit.h"

#include <algorithm>
#include <cmath>

namespace hevsim::control {

const char* name(OperatingMode m) {
  switch (m) {
    case OperatingMode::electric_1: return "electric_1";
    case OperatingMode::electric_2: return "electric_2";
    case OperatingMode::hybrid_1: return "hybrid_1";
    case OperatingMode::hybrid_2: return "hybrid_2";
    case OperatingMode::lockup: return "lockup";
  }
  return "?";
}

const char* name(EngineState s) {
  switch (s) {
    case EngineState::off: return "off";
    case EngineState::cranking: return "cranking";
    case EngineState::running: return "running";
    case EngineState::stopping: return "stopping";
  }
  return "?";
}

RuleBasedStrategy::RuleBasedStrategy(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
                                     const MachineMaps* maps)
    : plant_(plant),
      cal_(cal),
      supervisor_(plant, cal),
      mode_control_(plant, cal, variogram),
      energy_(plant, cal),
      split_(plant, cal, variogram, maps) {}

RuleBasedState RuleBasedStrategy::initial_state(bool engine_running, int transmission_mode) const {
  RuleBasedState s;
  s.supervisor.engine_state = engine_running ? EngineState::running : EngineState::off;
  s.supervisor.electric_mode = std::min(transmission_mode, 1);
  s.supervisor.electric_allowed = !engine_running;
  return s;
}

ControlOutputs RuleBasedStrategy::step(RuleBasedState& state, const MachineMaps& maps, const ControlInputs& in,
                                       double dt_s) const {
  ControlOutputs out;
  const double w = in.wheel_rad_s;
  const double v = w * plant_.wheel_radius_m;
  const bool standstill = std::abs(v) < 0.1;  // (rolling back is not standing)
  const int tmode = in.transmission_mode;
  if (tmode != state.last_transmission_mode) {
    state.split.engine_speed = {};
    state.mode_control.steady_time_s = state.mode_control.downshift_time_s = 0.0;
    state.last_transmission_mode = tmode;
  }

  // 1. Supervisor.
  const SupervisorDecision sup = supervisor_.step(
      state.supervisor, {in.pedal, v, standstill, in.soc, in.engine_rad_s, in.engine_held, tmode, dt_s});
  if (sup.engine_fired) {
    state.split.engine_speed = {};
    state.split.running_up = true;
  }
  if (sup.engine_state != EngineState::running) state.split.running_up = false;
  const EngineState engine_state = sup.engine_state;
  out.effective_pedal = sup.effective_pedal;
  out.max_performance = sup.max_performance;
  out.engine_state = engine_state;

  // 2. Brakes: the demand; the regenerative line only where used (a lookup a step saved otherwise).
  const BrakeDemand brake = brake_demand(in.brake, in.brake_max_torque_nm, v, cal_.regen_speed_min_m_s);
  const double regen_line_w =
      brake.regen_possible ? energy_.regen_line_w(state.energy, in.soc, in.battery_max_charge_w) : 0.0;  // <= 0
  const SplitInputs split_in{w,  v,     in.engine_rad_s, in.generator_rad_s, in.traction_motor_rad_s, in.pedal,
                             maps.torque_limits(in.generator_rad_s, in.traction_motor_rad_s), brake, in.auxiliary_power_w,
                             in.acceleration_m_s2, in.soc, in.battery_max_discharge_w};

  // 3. Torques.
  SplitTorques torques;
  int wanted = tmode;
  if (engine_state == EngineState::running) {
    const ModeDecision mode = mode_control_.step(state.mode_control, sup.effective_pedal, w, tmode, in.acceleration_m_s2,
                                                 brake.braking, in.grade, dt_s);
    wanted = mode.wanted_transmission_mode;
    out.raw_set_point_rad_s = mode.raw_set_point_rad_s;
    out.set_point_rad_s = mode.set_point_rad_s;
    out.holding_line = mode.holding_line;
    HybridEnergyRequest energy =
        energy_.hybrid_request(state.energy, sup.effective_pedal, in.engine_rad_s, tmode, in.soc, brake.braking,
                               brake.regen_possible, regen_line_w, in.battery_max_charge_w, in.battery_max_discharge_w);
    // Fired but not yet at idle: the engine runs itself up (the PI through the generator helps)
    // before the machines charge from it. Charging at once, with the compensation's torque
    // asked of an engine near its firing speed, drags it back below the firing speed (a stall
    // and a start again, in a loop). The battery's assist stays.
    if (sup.running_up && !brake.regen_possible)
      energy.battery_power_set_w = std::max(energy.battery_power_set_w, 0.0);
    out.battery_power_set_w = energy.battery_power_set_w;
    torques = tmode < 2 ? split_.hybrid(state.split, maps, split_in, tmode, mode.set_point_rad_s,
                                        energy.engine_pedal_torque_nm, energy.engine_full_load_nm,
                                        energy.battery_power_set_w, dt_s)
                        : split_.lockup(state.split, maps, split_in, energy.engine_pedal_torque_nm,
                                        energy.engine_full_load_nm, energy.battery_power_set_w);
    out.compensation_torque_nm = torques.compensation_nm;
  } else {
    // Electric propulsion (engine off, cranking or stopping): the engine is not fuelled.
    const int e = std::min(tmode, 1);
    // At rest with the engine held, the take-off mode is engaged first (all clutches are
    // synchronous at rest); only then does the generator crank the engine.
    const int electric_mode = state.supervisor.electric_mode;
    const bool engaging = standstill && in.engine_held && tmode != electric_mode;
    // The take-off mode is engaged only so (a car creeping off, its engine not held, keeps its
    // mode: the drive torque for one mode would act in the other's gearing against the take-off).
    wanted = engaging ? electric_mode : e;
    const double drive_nm = split_.electric_wheel_torque_nm(e, in.pedal, in.soc, state.split.ev_torque_hints[e]);
    torques = split_.electric(state.split, maps, split_in, e, engine_state, engaging, drive_nm, regen_line_w,
                              in.battery_max_discharge_w, dt_s);
    out.set_point_rad_s = torques.set_point_rad_s;          // the cranking target (0: none)
    out.battery_power_set_w = torques.battery_power_set_w;  // the regen line (0: none)
  }

  // 4. Friction brakes, and the hill hold: the drive's wheel torque by virtual power.
  const double hold_brake_nm =
      hill_hold_torque_nm(state.hill_hold, plant_, in.grade, standstill, brake.braking, in.engine_held, engine_state,
                          tmode, torques.engine_nm, torques.generator_nm, torques.traction_motor_nm);
  out.hill_hold = state.hill_hold.armed;
  out.engine_torque_nm = torques.engine_nm;
  out.fuel_on = engine_state == EngineState::running;
  out.generator_torque_nm = torques.generator_nm;
  out.traction_motor_torque_nm = torques.traction_motor_nm;
  out.regen_wheel_torque_nm = torques.regen_wheel_nm;
  out.friction_brake_torque_nm =
      std::max(friction_brake_torque_nm(brake, torques.regen_wheel_nm), std::min(hold_brake_nm, in.brake_max_torque_nm));
  out.wanted_transmission_mode = wanted;
  const bool electric = engine_state != EngineState::running;
  if (electric) out.mode = std::min(tmode, 1) == 0 ? OperatingMode::electric_1 : OperatingMode::electric_2;
  else out.mode = tmode == 0 ? OperatingMode::hybrid_1 : tmode == 1 ? OperatingMode::hybrid_2 : OperatingMode::lockup;
  return out;
}

namespace {
ControlStrategy make_strategy(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
                              const MachineMaps* maps) {
  switch (cal.strategy) {
    case StrategyKind::rule_based: return RuleBasedStrategy(plant, cal, variogram, maps);
    case StrategyKind::ecms:
    case StrategyKind::replay: return EcmsStrategy(plant, cal, variogram, maps);
  }
  return RuleBasedStrategy(plant, cal, variogram, maps);
}
}  // namespace

ControlUnit::ControlUnit(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
                         const MachineMaps* maps)
    : strategy_(make_strategy(plant, cal, variogram, maps)) {}

}  // namespace hevsim::control
