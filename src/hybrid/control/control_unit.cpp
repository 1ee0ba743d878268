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
    : parts_(plant, cal, variogram, maps), mode_control_(plant, cal, variogram) {}

RuleBasedState RuleBasedStrategy::initial_state(bool engine_running, int transmission_mode) const {
  RuleBasedState s;
  parts_.initial_state(s, engine_running, transmission_mode);
  return s;
}

ControlOutputs RuleBasedStrategy::step(RuleBasedState& state, const MachineMaps& maps, const ControlInputs& in,
                                       double dt_s) const {
  ControlOutputs out;
  StepFrame f = parts_.begin(state, maps, in, dt_s);
  if (f.mode_changed) state.mode_control.steady_time_s = state.mode_control.downshift_time_s = 0.0;
  const double w = f.wheel_rad_s;
  const int tmode = f.transmission_mode;
  const BrakeDemand& brake = f.brake;

  // 1. Supervisor.
  const SupervisorDecision sup = parts_.supervise(state, f, in, dt_s);
  parts_.take(state, sup, out);
  if (sup.engine_fired) state.split.running_up = true;
  if (sup.engine_state != EngineState::running) state.split.running_up = false;
  const EngineState engine_state = sup.engine_state;
  // Full pedal keeps the hybrid's traction near standstill (no ceiling).
  f.split.max_performance = sup.max_performance || in.pedal >= 0.999;

  // 2. Brakes: the demand and the regenerative line (the frame's). 3. Torques.
  SplitTorques torques;
  if (engine_state == EngineState::running) {
    const ModeDecision mode = mode_control_.step(state.mode_control, sup.effective_pedal, w, tmode, in.acceleration_m_s2,
                                                 brake.braking, in.grade, dt_s);
    out.wanted_transmission_mode = mode.wanted_transmission_mode;
    out.raw_set_point_rad_s = mode.raw_set_point_rad_s;
    out.set_point_rad_s = mode.set_point_rad_s;
    out.holding_line = mode.holding_line;
    HybridEnergyRequest energy = parts_.energy().hybrid_request(
        state.energy, sup.effective_pedal, in.engine_rad_s, tmode, in.soc, brake.braking, brake.regen_possible,
        f.regen_line_w, in.battery_max_charge_w, in.battery_max_discharge_w);
    // Fired but not yet at idle: the engine runs itself up (the PI through the generator helps)
    // before the machines charge from it. Charging at once, with the compensation's torque
    // asked of an engine near its firing speed, drags it back below the firing speed (a stall
    // and a start again, in a loop). The battery's assist stays.
    if (sup.running_up && !brake.regen_possible)
      energy.battery_power_set_w = std::max(energy.battery_power_set_w, 0.0);
    out.battery_power_set_w = energy.battery_power_set_w;
    const TorqueSplit& split = parts_.split();
    torques = tmode < 2 ? split.hybrid(state.split, maps, f.split, tmode, mode.set_point_rad_s,
                                       energy.engine_pedal_torque_nm, energy.engine_full_load_nm,
                                       energy.battery_power_set_w, dt_s)
                        : split.lockup(state.split, maps, f.split, energy.engine_pedal_torque_nm,
                                       energy.engine_full_load_nm, energy.battery_power_set_w);
    out.compensation_torque_nm = torques.compensation_nm;
  } else {
    // Electric propulsion: the traction motor's torque matched to the hybrid traction.
    const int e = f.electric_mode;
    const double drive_nm = parts_.split().electric_motor_torque_nm(e, in.pedal, in.soc, state.split.ev_torque_hints[e]);
    torques = parts_.electric(state, maps, f, in, engine_state, drive_nm, dt_s, out);
  }

  // 4. Friction brakes, the hill hold and the outputs.
  parts_.finish(state, f, in, engine_state, torques, false, out);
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

double ControlUnit::electric_drive_torque_nm(int electric_mode, double pedal, double soc) const {
  const TorqueSplit& split = parts().split();
  if (std::holds_alternative<EcmsStrategy>(strategy_)) {
    numerics::SegmentHint hint;
    return split.pedal_demand_motor_nm(electric_mode, pedal, hint);
  }
  numerics::Hint2D hint;
  return split.electric_motor_torque_nm(electric_mode, pedal, soc, hint);
}

}  // namespace hevsim::control
