#pragma once
// What both control strategies (the rule-based one, control_unit.h; ECMS, ecms.h) do in every
// step around their own choice of torques with the engine running, in this order:
//   1. the step's frame: the wheels' speed, standstill, a mode change (the engine-speed PI
//      starts anew), the driver's brake demand, the regenerative line where braking
//      regeneratively is possible, the machines' limits;
//   2. the supervisor's decision taken: a fired engine starts the PI anew and runs up
//      (TorqueSplit::speed_action), the pedal and the engine state recorded;
//   3. with the engine not running, the electric drive (torque_split.h): the take-off mode
//      engaged at rest first, cranking, letting down, regenerative braking;
//   4. the friction brakes for what the regenerative braking leaves, the hill hold (the drive's
//      wheel torque by virtual power), the outputs and the operating mode.
// Each strategy adds its own resets to 1 and 2 and its own traction-motor demand to 3. The step
// functions are inline, so that each strategy's step compiles them into itself rather than
// calling them.
#include <algorithm>
#include <cmath>

#include "hybrid/control/brakes.h"
#include "hybrid/control/calibration.h"
#include "hybrid/control/control_io.h"
#include "hybrid/control/energy_management.h"
#include "hybrid/control/machine_maps.h"
#include "hybrid/control/modes.h"
#include "hybrid/control/plant.h"
#include "hybrid/control/supervisor.h"
#include "hybrid/control/torque_split.h"
#include "hybrid/control/variogram.h"

namespace hevsim::control {

// The run state of the shared parts (each strategy's state extends it).
struct StrategyState {
  int last_transmission_mode = -1;  // a mode change starts the engine-speed PI anew
  SupervisorState supervisor;
  EnergyManagementState energy;  // the regenerative line's lookup (and the rule-based requests')
  TorqueSplitState split;        // electric drive and the engine-speed PI
  HillHoldState hill_hold;
  // The machines' speeds at the last step's start and its length (0: no step yet): the limits
  // of a step are read at the speed each machine reaches by its end.
  double last_generator_rad_s = 0.0, last_traction_motor_rad_s = 0.0, last_step_s = 0.0;
};

// What a step reads once, for all its parts.
struct StepFrame {
  double wheel_rad_s = 0.0, speed_m_s = 0.0;
  bool standstill = false;  // (rolling back is not standing)
  int transmission_mode = 0;  // the actual mode
  int electric_mode = 0;      // its electric mode: 0 electric 1, 1 electric 2
  bool mode_changed = false;  // since the last step
  BrakeDemand brake;
  double regen_line_w = 0.0;  // <= 0; 0 where braking regeneratively is not possible
  SplitInputs split;
};

class StrategyParts {
 public:
  // `maps` (may be null: the tables built without machine losses) is read only while building.
  StrategyParts(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
                const MachineMaps* maps = nullptr);

  // The starting state: engine at rest (electric) or running.
  void initial_state(StrategyState& s, bool engine_running, int transmission_mode) const;

  // 1. The step's frame of a step of `dt_s`; on a mode change the engine-speed PI starts anew.
  StepFrame begin(StrategyState& s, const MachineMaps& maps, const ControlInputs& in, double dt_s) const;
  // 2. The supervisor's decision (its start/stop rules); `electric_demand_nm`: the strategy's
  // electric wheel torque demand at this pedal (needed at full pedal with the engine off only).
  SupervisorDecision supervise(StrategyState& s, const StepFrame& f, const ControlInputs& in, double dt_s,
                               double electric_demand_nm) const;
  // Whether the supervisor reads the electric demand this step (full pedal, the engine off).
  static bool reads_electric_demand(const StrategyState& s, const ControlInputs& in) {
    return in.pedal >= 0.999 && s.supervisor.engine_state == EngineState::off;
  }
  // 2. A decision taken (the supervisor's or another's): a fired engine starts the engine-speed
  // PI anew and its run-up (split.running_up, cleared with the engine not running); the pedal,
  // the maximum performance and the engine state recorded.
  void take(StrategyState& s, const SupervisorDecision& sup, ControlOutputs& out) const;
  // 3. Electric propulsion (engine off, cranking or stopping), the machines asked for the wheel
  // torque `drive_nm` (the strategy's demand in electric mode f.electric_mode) while not braking; sets
  // the wanted mode, the cranking target and the regenerative line in `out`.
  SplitTorques electric(StrategyState& s, const MachineMaps& maps, const StepFrame& f, const ControlInputs& in,
                        EngineState engine_state, double drive_nm, double dt_s, ControlOutputs& out) const;
  // 4. Friction brakes, the hill hold and the outputs of `torques`; the engine is fuelled when
  // running unless `dragged` (turned unfuelled by the wheels).
  void finish(StrategyState& s, const StepFrame& f, const ControlInputs& in, EngineState engine_state,
              const SplitTorques& torques, bool dragged, ControlOutputs& out) const;

  const EnergyManagement& energy() const { return energy_; }
  const TorqueSplit& split() const { return split_; }
  const PlantFigures& plant() const { return plant_; }

 private:
  const PlantFigures& plant_;
  const ControlCalibration& cal_;
  Supervisor supervisor_;
  EnergyManagement energy_;
  TorqueSplit split_;
};

inline StepFrame StrategyParts::begin(StrategyState& s, const MachineMaps& maps, const ControlInputs& in,
                                      double dt_s) const {
  const double speed_m_s = in.wheel_rad_s * plant_.wheel_radius_m;
  const bool mode_changed = in.transmission_mode != s.last_transmission_mode;
  if (mode_changed) {
    s.split.engine_speed = {};
    s.last_transmission_mode = in.transmission_mode;
  }
  // The regenerative line only where used (a lookup a step saved otherwise).
  const BrakeDemand brake = brake_demand(in.brake, in.brake_max_torque_nm, speed_m_s, cal_.regen_speed_min_m_s);
  const double regen_line_w = brake.regen_possible ? energy_.regen_line_w(s.energy, in.soc, in.battery_max_charge_w) : 0.0;
  // The machines' limits over the step, at the faster of a machine's speed now and the speed
  // it reaches by the step's end if it changes as over the last step: a machine gives its
  // torque through the step, and in its constant-power region the limit at the step's start
  // speed is above the one at its end (US06's full-pedal engine start out of an electric
  // mode 1 take-off: the motor's speed rises 3 % a step at 5 000 rpm).
  auto faster = [](double now, double end) { return std::abs(end) > std::abs(now) ? end : now; };
  double w_gen = in.generator_rad_s, w_tm = in.traction_motor_rad_s;
  if (s.last_step_s > 0.0) {
    const double k = dt_s / s.last_step_s;
    w_gen = faster(w_gen, w_gen + k * (w_gen - s.last_generator_rad_s));
    w_tm = faster(w_tm, w_tm + k * (w_tm - s.last_traction_motor_rad_s));
  }
  s.last_generator_rad_s = in.generator_rad_s;
  s.last_traction_motor_rad_s = in.traction_motor_rad_s;
  s.last_step_s = dt_s;
  // Every member given (the frame is built in place, not cleared first and then written).
  return {in.wheel_rad_s,
          speed_m_s,
          std::abs(speed_m_s) < 0.1,
          in.transmission_mode,
          std::min(in.transmission_mode, 1),
          mode_changed,
          brake,
          regen_line_w,
          {in.wheel_rad_s, speed_m_s, in.engine_rad_s, in.generator_rad_s, in.traction_motor_rad_s, in.pedal,
           maps.torque_limits(w_gen, w_tm), brake, in.auxiliary_power_w, in.acceleration_m_s2, in.soc, false,
           in.battery_max_charge_w, in.battery_max_discharge_w}};
}

inline SupervisorDecision StrategyParts::supervise(StrategyState& s, const StepFrame& f, const ControlInputs& in,
                                                   double dt_s, double electric_demand_nm) const {
  return supervisor_.step(s.supervisor, {in.pedal, f.speed_m_s, f.standstill, in.soc, in.engine_rad_s, in.engine_held,
                                         f.transmission_mode, dt_s, electric_demand_nm, s.split.electric_wheel_nm,
                                         s.split.electric_short});
}

inline void StrategyParts::take(StrategyState& s, const SupervisorDecision& sup, ControlOutputs& out) const {
  if (sup.engine_fired) {
    s.split.engine_speed = {};
    s.split.running_up = true;
  }
  if (sup.engine_state != EngineState::running) s.split.running_up = false;
  out.effective_pedal = sup.effective_pedal;
  out.max_performance = sup.max_performance;
  out.engine_state = sup.engine_state;
}

inline SplitTorques StrategyParts::electric(StrategyState& s, const MachineMaps& maps, const StepFrame& f,
                                            const ControlInputs& in, EngineState engine_state, double drive_nm,
                                            double dt_s, ControlOutputs& out) const {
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

inline void StrategyParts::finish(StrategyState& s, const StepFrame& f, const ControlInputs& in,
                                  EngineState engine_state, const SplitTorques& torques, bool dragged,
                                  ControlOutputs& out) const {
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
