#pragma once
// Engine-speed control through the generator (thesis 4.2.1): a PI controller whose
// output is the generalized torque wanted on the engine coordinate,
//   u = kp e + ki integral(e),  e = w_set - w_engine.
// The control unit turns u into machine torques with the mode's kinematics (the
// generator's torque, together with the traction motor's, must deliver u). When the
// machines saturate, the caller reports the generalized torque actually achieved and the
// integral is back-calculated so that it does not wind up. reset() on every mode change.
#include "control/calibration.h"

namespace hevsim::control {

class EngineSpeedController {
 public:
  explicit EngineSpeedController(SpeedControllerGains gains = {}) : gains_(gains) {}

  // The wanted generalized torque on the engine coordinate, N m.
  double step(double set_point_rad_s, double engine_rad_s, double dt_s);
  // After saturation: the generalized torque the machines could deliver this step.
  void saturated(double achieved_nm);
  void reset() { integral_ = 0.0; }
  double integral() const { return integral_; }

 private:
  SpeedControllerGains gains_;
  double integral_ = 0.0;  // integral of the speed error, rad
  double error_ = 0.0;
};

}  // namespace hevsim::control
