#pragma once
// The equivalent consumption minimisation strategy (ECMS, issue 19), a second control strategy
// beside the rule-based one (control.toml: strategy = "ecms", calibration in [ecms]).
//
// With the engine running it chooses, every decision_period_s, the transmission mode and the
// engine's speed and torque that minimise the equivalent power
//     P_eq = fuel rate x heating value + s x battery power      (W; battery power > 0 discharging)
// over a grid of engine speeds (idle ... maximum) and torques (0 ... full load) in the present
// mode and the modes a synchronous shift reaches (1 <-> 2, 2 <-> lock-up), for the wheel torque
// the pedal asks for. Each point is evaluated quasi-statically with the control unit's own view
// of the car: the modes' kinematics (PlantFigures, from the transmission's equations; the engine
// coordinate unaccelerated, the wheels' torque the demand), the machines' limits and electric
// power maps (MachineMaps), the hot fuel map, the battery's limits of the step. A point outside
// any limit is inadmissible; when no point is, the demand is scaled down until one is.
// Between decisions the engine-speed PI (through the generator, as in the rule-based strategy)
// holds the chosen speed, the engine gives the chosen torque and the machines give the wheel
// torque the pedal asks for: the battery takes the difference.
// Another engine speed or mode is chosen only when cheaper by switch_margin_kw (the transients
// of a change are not in the quasi-static cost); a shift first moves the engine to the
// synchronous speed of the shift, at the present mode's best torque there.
//
// The equivalence factor s: constant (found per cycle so that the battery ends where it started:
// optimal/ecms_tuning.h), or adaptive, s = s0 + kp (soc_target - soc) within [s_min, s_max].
//
// Replay (StrategyKind::replay, a schedule in the calibration): the same strategy with its
// decisions read from the schedule (an optimal control sequence) instead of made, and the engine
// started and stopped when the schedule says (cranked by the generator, let down to rest as the
// supervisor does); electric modes change only at rest; a schedule's shift waits for the
// synchronous speed as the strategy's own.
//
// Shared with the rule-based strategy: the supervisor (pedal interpretation, electric
// propulsion and the engine's start/stop rules), the brakes (demand, regenerative line,
// friction brakes, hill hold) and the electric drive with the engine off (strategy_parts.h).
// The pedal asks for the wheel torque the electric drive gives at that pedal (matched to the
// rule-based hybrid traction at the match speed), so that starting and stopping the engine
// does not change the traction.
#include <cstddef>
#include <limits>

#include "hybrid/control/brakes.h"
#include "hybrid/control/calibration.h"
#include "hybrid/control/energy_management.h"
#include "hybrid/control/machine_maps.h"
#include "hybrid/control/plant.h"
#include "hybrid/control/speed_controller.h"
#include "hybrid/control/strategy_parts.h"
#include "hybrid/control/supervisor.h"
#include "hybrid/control/torque_split.h"
#include "hybrid/control/variogram.h"

namespace hevsim::control {

struct EcmsState : StrategyState {
  // The held decision: the wanted mode, the engine's speed set point and torque.
  double since_decision_s = std::numeric_limits<double>::infinity();
  bool decided = false;  // a decision holds (since the engine runs)
  int wanted_mode = 0;
  double engine_set_rad_s = 0.0, engine_torque_nm = 0.0;
  double battery_power_w = 0.0;  // the decision's quasi-static battery power (recorded as the set point)
  double equivalence = 0.0;      // s at the last decision
  numerics::Hint2D fuel_hint;
  double time_s = 0.0;            // replay: the run's time, and the schedule's entry
  std::size_t entry = 0;
};

// One admissible operating point (the decision's candidate).
struct EcmsPoint {
  bool ok = false;
  int mode = 0;  // 0 mode 1, 1 mode 2, 2 lock-up
  double engine_rad_s = 0.0, engine_nm = 0.0, generator_nm = 0.0, traction_motor_nm = 0.0;
  double fuel_g_s = 0.0, battery_power_w = 0.0, cost_w = std::numeric_limits<double>::infinity();
};

// What a decision reads.
struct EcmsConditions {
  double wheel_rad_s = 0.0;
  double wheel_torque_nm = 0.0;  // the demand (generalized torque on the wheels' coordinate)
  double auxiliary_power_w = 0.0;
  double battery_max_discharge_w = 0.0, battery_max_charge_w = 0.0;  // >= 0, <= 0
  double equivalence = 0.0;
};

class EcmsStrategy {
 public:
  EcmsStrategy(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
               const MachineMaps* maps = nullptr);
  EcmsState initial_state(bool engine_running, int transmission_mode) const;
  ControlOutputs step(EcmsState& state, const MachineMaps& maps, const ControlInputs& in, double dt_s) const;
  const StrategyParts& parts() const { return parts_; }

  // The equivalence factor at this SOC (constant, or the adaptive law).
  double equivalence(double soc) const;
  // The best point of mode `mode` with the engine between w_lo and w_hi (one speed when equal;
  // lock-up: the wheels' speed decides), for these conditions.
  EcmsPoint best_point(int mode, double w_lo_rad_s, double w_hi_rad_s, const EcmsConditions& c, const MachineMaps& maps,
                       numerics::Hint2D& fuel_hint) const;
  // The wheel torque the pedal asks for in electric mode `electric_mode`'s terms.
  double wheel_torque_demand_nm(double pedal, int electric_mode, TorqueSplitState& split) const;

 private:
  void decide(EcmsState& state, const MachineMaps& maps, const EcmsConditions& c, int transmission_mode) const;
  // Replay: the schedule's engine state and decision for this step.
  SupervisorDecision follow(EcmsState& state, const ControlInputs& in, int transmission_mode, bool standstill,
                            double dt_s) const;
  const PlantFigures& plant_;
  const ControlCalibration& cal_;
  const EcmsCalibration& ecms_;
  StrategyParts parts_;
  EngineSpeedController pi_;
};

}  // namespace hevsim::control
