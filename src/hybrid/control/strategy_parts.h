#pragma once
// What both control strategies (the rule-based one, control_unit.h; ECMS, ecms.h) do in every
// step around their own choice of torques with the engine running, in this order:
//   1. the step's frame: the wheels' speed, standstill, a mode change (the engine-speed PI
//      starts anew), the driver's brake demand, the regenerative line where braking
//      regeneratively is possible, the machines' limits;
//   2. the supervisor's decision taken: a fired engine starts the PI anew, the pedal and the
//      engine state recorded;
//   3. with the engine not running, the electric drive (torque_split.h): the take-off mode
//      engaged at rest first, cranking, letting down, regenerative braking;
//   4. the friction brakes for what the regenerative braking leaves, the hill hold (the drive's
//      wheel torque by virtual power), the outputs and the operating mode.
// Each strategy adds its own resets to 1 and 2 and its own traction-motor demand to 3.
#include "hybrid/control/brakes.h"
#include "hybrid/control/calibration.h"
#include "hybrid/control/energy_management.h"
#include "hybrid/control/machine_maps.h"
#include "hybrid/control/modes.h"
#include "hybrid/control/plant.h"
#include "hybrid/control/supervisor.h"
#include "hybrid/control/torque_split.h"
#include "hybrid/control/variogram.h"

namespace hevsim::control {

struct ControlInputs;  // control_unit.h
struct ControlOutputs;

// The run state of the shared parts (each strategy's state extends it).
struct StrategyState {
  int last_transmission_mode = -1;  // a mode change starts the engine-speed PI anew
  SupervisorState supervisor;
  EnergyManagementState energy;  // the regenerative line's lookup (and the rule-based requests')
  TorqueSplitState split;        // electric drive and the engine-speed PI
  HillHoldState hill_hold;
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

  // 1. The step's frame; on a mode change the engine-speed PI starts anew.
  StepFrame begin(StrategyState& s, const MachineMaps& maps, const ControlInputs& in) const;
  // 2. The supervisor's decision (its start/stop rules).
  SupervisorDecision supervise(StrategyState& s, const StepFrame& f, const ControlInputs& in, double dt_s) const;
  // 2. A decision taken (the supervisor's or another's): a fired engine starts the engine-speed
  // PI anew; the pedal, the maximum performance and the engine state recorded.
  void take(StrategyState& s, const SupervisorDecision& sup, ControlOutputs& out) const;
  // 3. Electric propulsion (engine off, cranking or stopping), the traction motor asked for
  // `drive_nm` (the strategy's demand in electric mode f.electric_mode) while not braking; sets
  // the wanted mode, the cranking target and the regenerative line in `out`.
  SplitTorques electric(StrategyState& s, const MachineMaps& maps, const StepFrame& f, const ControlInputs& in,
                        EngineState engine_state, double drive_nm, double dt_s, ControlOutputs& out) const;
  // 4. Friction brakes, the hill hold and the outputs of `torques`; the engine is fuelled when
  // running unless `dragged` (turned unfuelled by the wheels).
  void finish(StrategyState& s, const StepFrame& f, const ControlInputs& in, EngineState engine_state,
              const SplitTorques& torques, bool dragged, ControlOutputs& out) const;

  const Supervisor& supervisor() const { return supervisor_; }
  const EnergyManagement& energy() const { return energy_; }
  const TorqueSplit& split() const { return split_; }

 private:
  const PlantFigures& plant_;
  const ControlCalibration& cal_;
  Supervisor supervisor_;
  EnergyManagement energy_;
  TorqueSplit split_;
};

}  // namespace hevsim::control
