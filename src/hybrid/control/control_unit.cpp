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
  const int e_now = f.electric_mode;
  const double electric_demand_nm =
      StrategyParts::reads_electric_demand(state, in)
          ? parts_.split().electric_wheel_torque_nm(e_now, in.pedal, in.soc, state.split.ev_torque_hints[e_now])
          : 0.0;
  const SupervisorDecision sup = parts_.supervise(state, f, in, dt_s, electric_demand_nm);
  parts_.take(state, sup, out);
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
    auto energy_request = [&](EnergyManagementState& energy_state, int request_mode) {
      HybridEnergyRequest r = parts_.energy().hybrid_request(
          energy_state, sup.effective_pedal, in.engine_rad_s, request_mode, in.soc, brake.braking, brake.regen_possible,
          f.regen_line_w, in.battery_max_charge_w, in.battery_max_discharge_w);
      // Fired but not yet at idle: the engine runs itself up (the PI through the generator helps)
      // before the machines charge from it. Charging at once, with the compensation's torque
      // asked of an engine near its firing speed, drags it back below the firing speed (a stall
      // and a start again, in a loop). The battery's assist stays.
      if (sup.running_up && !brake.regen_possible) r.battery_power_set_w = std::max(r.battery_power_set_w, 0.0);
      return r;
    };
    const HybridEnergyRequest energy = energy_request(state.energy, tmode);
    out.battery_power_set_w = energy.battery_power_set_w;
    const TorqueSplit& split = parts_.split();
    if (in.overlap_oncoming_mode >= 0 && parts_.plant().overlap_1_2_known) {
      // A 1-2 shift's overlap: one degree of freedom at the shift's ratio. At its end the clutch
      // of the mode the control wants stays closed (the oncoming mode's, or the mode left's again).
      // The torques ramp from the mode left's split, which runs on in the control's state as
      // before the overlap, to the oncoming mode's split as that mode's first step after the
      // overlap will run it: on copies of the states, its engine-speed loop started anew (a mode
      // change starts it), its set point its own mode control's (after a 1-2 shift the engine
      // leaves the shift line for the pedal's set point) and its battery power its own mode's
      // SOCogram's. The ramp runs over the shift time towards the mode wanted: back again if the
      // control comes to want the mode left.
      const int oncoming_mode = in.overlap_oncoming_mode;
      const bool keep_oncoming = mode.wanted_transmission_mode != tmode;
      TorqueSplitState oncoming_split = state.split;
      const SplitTorques offgoing =
          split.hybrid(state.split, maps, f.split, tmode, mode.set_point_rad_s, energy.engine_pedal_torque_nm,
                       energy.engine_full_load_nm, energy.battery_power_set_w, dt_s);
      SplitTorques oncoming = offgoing;
      if (oncoming_mode != tmode) {
        ModeControlState oncoming_mode_control = state.mode_control;
        oncoming_mode_control.steady_time_s = oncoming_mode_control.downshift_time_s = 0.0;
        const ModeDecision oncoming_decision = mode_control_.step(oncoming_mode_control, sup.effective_pedal, w, oncoming_mode,
                                                                  in.acceleration_m_s2, brake.braking, in.grade, dt_s);
        EnergyManagementState oncoming_energy_state = state.energy;
        const HybridEnergyRequest oncoming_energy = energy_request(oncoming_energy_state, oncoming_mode);
        oncoming_split.engine_speed = {};
        oncoming = split.hybrid(oncoming_split, maps, f.split, oncoming_mode, oncoming_decision.set_point_rad_s,
                                oncoming_energy.engine_pedal_torque_nm, oncoming_energy.engine_full_load_nm,
                                oncoming_energy.battery_power_set_w, dt_s);
      }
      double& blend = state.split.overlap_blend;
      blend = in.overlap_ends ? (keep_oncoming ? 1.0 : 0.0)
                              : std::clamp(blend + (keep_oncoming ? 1.0 : -1.0) * in.overlap_step_fraction, 0.0, 1.0);
      torques = split.overlap(offgoing, tmode, oncoming, oncoming_mode, blend, in.overlap_ends, brake.braking, f.split);
    } else {
      torques = tmode < 2 ? split.hybrid(state.split, maps, f.split, tmode, mode.set_point_rad_s,
                                       energy.engine_pedal_torque_nm, energy.engine_full_load_nm,
                                       energy.battery_power_set_w, dt_s)
                        : split.lockup(state.split, maps, f.split, energy.engine_pedal_torque_nm,
                                       energy.engine_full_load_nm, energy.battery_power_set_w);
    }
    out.compensation_torque_nm = torques.compensation_nm;
  } else {
    // Electric propulsion: the machines' wheel torque matched to the hybrid traction.
    // (Braking, the machines are asked for no drive torque: the table is not read then.)
    const int e = f.electric_mode;
    const double drive_nm =
        brake.braking ? 0.0 : parts_.split().electric_wheel_torque_nm(e, in.pedal, in.soc, state.split.ev_torque_hints[e]);
    torques = parts_.electric(state, maps, f, in, engine_state, drive_nm, dt_s, out);
  }

  // A shift's next overlap starts its ramp from the mode it leaves.
  if (in.overlap_oncoming_mode < 0 || in.overlap_ends) state.split.overlap_blend = 0.0;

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

double ControlUnit::electric_drive_wheel_torque_nm(int electric_mode, double pedal, double soc) const {
  const TorqueSplit& split = parts().split();
  if (std::holds_alternative<EcmsStrategy>(strategy_)) {
    numerics::SegmentHint hint;
    return split.pedal_demand_wheel_nm(electric_mode, pedal, hint);
  }
  numerics::Hint2D hint;
  return split.electric_wheel_torque_nm(electric_mode, pedal, soc, hint);
}

}  // namespace hevsim::control
