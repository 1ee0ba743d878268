#pragma once
// The rule-based strategy's supervisor (thesis 4.4.2): reads the pedal (kickdown, and the
// maximum-performance line 1.1 latched by full pedal below a low speed), decides electric
// propulsion (electric mode 1 or 2 chosen by the take-off pedal, no mode change while
// electric; back to electric only from standstill or after the pedal was released below the
// re-entry speed) and runs the engine's start/stop state machine: the generator cranks the
// engine through the planetary set, fuel on above the firing speed, a stopping engine is let
// down to rest where the one-way clutch holds it; a start on full pedal, above the pedal's
// electric speed limit or below the SOC limit; where the electric drive at full pedal (both
// machines) asks more wheel torque than hybrid mode 1 can give at all, full pedal with the engine
// off starts it only once the electric drive falls short of its demand and below that bound (the
// battery's discharge bound or the machines' limits cut it as the speed rises), so that more pedal
// never gives less traction at rest. A fired engine is not stopped by a decision
// within its minimum run time, and a stopped one is not started again by the speed limit
// within its minimum off time (full pedal and the SOC limit start it at once): a start the
// supervisor would undo within seconds is not made.
#include "hybrid/control/calibration.h"
#include "hybrid/control/modes.h"
#include "hybrid/control/plant.h"

namespace hevsim::control {

struct SupervisorState {
  EngineState engine_state = EngineState::off;
  int electric_mode = 1;  // 0 electric 1, 1 electric 2
  bool takeoff_chosen = false;  // at rest: the take-off's mode read on the settled pedal
  double last_pedal = 0.0;      // the pedal of the step before (its rate)
  bool max_performance = false;
  bool electric_allowed = true;
  double run_s = 0.0;   // time since the engine fired
  bool running_up = false;  // fired, not yet at idle since
  double off_s = 1e9;   // time since the engine was stopped (long ago at the start)
  numerics::SegmentHint electric_max_speed_hint;
};

struct SupervisorInputs {
  double pedal = 0.0;  // the driver's accelerator, 0 ... 1
  double speed_m_s = 0.0;
  bool standstill = false;
  double soc = 0.0;
  double engine_rad_s = 0.0;
  bool engine_held = true;
  int transmission_mode = 0;  // 0 mode 1, 1 mode 2, 2 mode 3
  double dt_s = 0.0;
  // Full pedal with the engine off: the electric drive's wheel torque demand at this pedal (the
  // strategy's), and the last step's electric drive (TorqueSplitState): what it gave, and whether
  // that fell short of its demand.
  double electric_demand_nm = 0.0;
  double electric_wheel_nm = 0.0;
  bool electric_short = false;
};

struct SupervisorDecision {
  double effective_pedal = 0.0;  // the pedal the variogram reads (1.1: maximum performance)
  bool max_performance = false;
  EngineState engine_state = EngineState::off;
  bool engine_fired = false;  // the engine reached its firing speed this step (the PI starts anew)
  bool running_up = false;    // fired and not yet at idle since: run it up before charging from it
};

class Supervisor {
 public:
  Supervisor(const PlantFigures& plant, const ControlCalibration& cal);
  SupervisorDecision step(SupervisorState& state, const SupervisorInputs& in) const;

 private:
  const PlantFigures& plant_;
  const ControlCalibration& cal_;
  double hybrid_bound_nm_ = 0.0;
};

}  // namespace hevsim::control
