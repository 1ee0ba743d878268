#pragma once
// Engine-speed control through the generator (thesis 4.2.1): a PI controller whose
// output is the generalized torque wanted on the engine coordinate,
//   u = kp e + ki integral(e),  e = w_set - w_engine,
// turned into a generator torque with the mode's kinematics and the known engine and
// traction-motor torques (feed-forward):
//   tau_gen = (u - a_eng tau_eng - a_tm tau_tm) / a_gen,  a_k = per_engine[k].
// Anti-windup by back-calculation: when tau_gen saturates, the integral is set so that
// u equals what the saturated torque delivers. reset() on every mode change.
#include "control/calibration.h"
#include "control/plant.h"

namespace hevsim::control {

class EngineSpeedController {
 public:
  explicit EngineSpeedController(SpeedControllerGains gains = {}) : gains_(gains) {}

  struct Result {
    double generator_torque_nm = 0.0;
    bool saturated = false;
  };
  Result step(double set_point_rad_s, double engine_rad_s, const ModeKinematics& k, double engine_torque_nm,
              double traction_motor_torque_nm, double gen_min_nm, double gen_max_nm, double dt_s);
  void reset() { integral_ = 0.0; }
  double integral() const { return integral_; }

 private:
  SpeedControllerGains gains_;
  double integral_ = 0.0;  // integral of the speed error, rad
};

}  // namespace hevsim::control
