#pragma once
// Engine-speed control through the generator (thesis 4.2.1): a PI controller whose
// output is the generalized torque wanted on the engine coordinate,
//   u = kp e + ki integral(e),  e = w_set - w_engine.
// The control unit turns u into machine torques with the mode's kinematics (the
// generator's torque, together with the traction motor's, must deliver u). When the
// machines saturate, the caller reports the generalized torque actually achieved and the
// integral is back-calculated so that it does not wind up. The state is reset on every
// mode change.
#include "hybrid/control/calibration.h"

namespace hevsim::control {

// The controller's run state.
struct SpeedControllerState {
  double integral_rad = 0.0;  // integral of the speed error
  double error_rad_s = 0.0;   // the last step's error
};

class EngineSpeedController {
 public:
  explicit EngineSpeedController(SpeedControllerGains gains = {}) : gains_(gains) {}

  // The wanted generalized torque on the engine coordinate, N m.
  double step(SpeedControllerState& state, double set_point_rad_s, double engine_rad_s, double dt_s) const;
  // The same with the integral held at zero (proportional action only).
  double step_proportional(SpeedControllerState& state, double set_point_rad_s, double engine_rad_s) const;
  // After saturation: the generalized torque the machines could deliver this step.
  void saturated(SpeedControllerState& state, double achieved_nm) const;

 private:
  SpeedControllerGains gains_;
};

}  // namespace hevsim::control
