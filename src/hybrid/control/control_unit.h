#pragma once
// The control unit: the control software of the vehicle's control unit, run every step as in
// the vehicle:
//
//   pedal, brake, measured speeds, SOC  ->  engine torque request and fuel, generator
//   torque, traction-motor torque, friction-brake torque, wanted transmission mode.
//
// It runs one control strategy, chosen in control.toml (`strategy`): a closed set, so that a
// new strategy is a new alternative of ControlStrategy and ControlState, beside the others
// (the rule-based strategy below; ECMS, ecms.h).
//
// The rule-based strategy of the thesis (sections 4.2-4.4) runs its parts in this order:
//   1. supervisor (supervisor.h): pedal interpretation, electric propulsion, engine start/stop;
//   2. brakes (brakes.h): the driver's brake demand;
//   3. with the engine running: mode control (mode_control.h: variogram and hysteresis),
//      energy management (energy_management.h: SOCogram set point, pedal torque) and the
//      hybrid or lock-up torque split (torque_split.h: engine-speed PI, compensation);
//      otherwise the electric torque split (electric drive, cranking, regenerative braking);
//   4. brakes: friction brakes for what the regenerative braking leaves; standing uphill, the
//      hill hold keeps them on until the drive torque holds the car (a car that cannot take off
//      stays held instead of rolling back).
// Steps 1, 2 and 4 and the electric split of 3 are the parts it shares with ECMS
// (strategy_parts.h).
//
// Sign convention: machine torque positive = motoring; battery power positive = discharge.
#include <variant>

#include "hybrid/control/brakes.h"
#include "hybrid/control/calibration.h"
#include "hybrid/control/control_io.h"
#include "hybrid/control/ecms.h"
#include "hybrid/control/energy_management.h"
#include "hybrid/control/machine_maps.h"
#include "hybrid/control/mode_control.h"
#include "hybrid/control/modes.h"
#include "hybrid/control/plant.h"
#include "hybrid/control/speed_controller.h"
#include "hybrid/control/strategy_parts.h"
#include "hybrid/control/supervisor.h"
#include "hybrid/control/torque_split.h"
#include "hybrid/control/variogram.h"

namespace hevsim::control {

// The rule-based strategy's run state: its parts' states (a mode change also starts the mode
// timers anew).
struct RuleBasedState : StrategyState {
  ModeControlState mode_control;
};

// The thesis' rule-based strategy (variogram, mode hysteresis, electric propulsion, SOCogram
// with torque compensation, engine-speed PI through the generator).
class RuleBasedStrategy {
 public:
  RuleBasedStrategy(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
                    const MachineMaps* maps = nullptr);
  RuleBasedState initial_state(bool engine_running, int transmission_mode) const;
  ControlOutputs step(RuleBasedState& state, const MachineMaps& maps, const ControlInputs& in, double dt_s) const;
  const StrategyParts& parts() const { return parts_; }

 private:
  StrategyParts parts_;
  ModeControl mode_control_;
};

// The strategies, and their run states in the same order.
using ControlStrategy = std::variant<RuleBasedStrategy, EcmsStrategy>;
using ControlState = std::variant<RuleBasedState, EcmsState>;

// The control software with its calibration: immutable, shared by every run of a vehicle.
class ControlUnit {
 public:
  // `maps` (may be null: the tables built without machine losses) is read only while building.
  ControlUnit(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
              const MachineMaps* maps = nullptr);

  // One control cycle: reads the inputs and the run's state, updates the state. The machine
  // maps are the run's (they keep the run's lookup memory).
  ControlOutputs step(ControlState& state, const MachineMaps& maps, const ControlInputs& in, double dt_s) const {
    return std::visit(
        [&](const auto& strategy) -> ControlOutputs {
          using State = decltype(strategy.initial_state(false, 0));
          return strategy.step(std::get<State>(state), maps, in, dt_s);
        },
        strategy_);
  }

  // The starting state: engine at rest (electric) or running (warm start in hybrid).
  ControlState initial_state(bool engine_running, int transmission_mode) const {
    return std::visit([&](const auto& strategy) { return ControlState{strategy.initial_state(engine_running, transmission_mode)}; },
                      strategy_);
  }

  const ControlStrategy& strategy() const { return strategy_; }
  // The parts the strategies share, with their tables.
  const StrategyParts& parts() const {
    return std::visit([](const auto& strategy) -> const StrategyParts& { return strategy.parts(); }, strategy_);
  }
  // The wheel torque of electric drive (both machines) in electric mode `electric_mode` at
  // `pedal`, the battery at `soc`, as the strategy asks for it: the rule-based strategy's torque
  // table (thesis fig. 4.7, SOC-dependent), the ECMS' pedal demand (no SOC in it).
  double electric_drive_wheel_torque_nm(int electric_mode, double pedal, double soc) const;

 private:
  ControlStrategy strategy_;
};

}  // namespace hevsim::control
