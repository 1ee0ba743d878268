#include "hybrid/control/speed_controller.h"

namespace hevsim::control {

double EngineSpeedController::step(SpeedControllerState& s, double set_point_rad_s, double engine_rad_s,
                                   double dt_s) const {
  s.error_rad_s = set_point_rad_s - engine_rad_s;
  s.integral_rad += s.error_rad_s * dt_s;
  return gains_.kp_nm_per_rad_s * s.error_rad_s + gains_.ki_nm_per_rad * s.integral_rad;
}

double EngineSpeedController::step_proportional(SpeedControllerState& s, double set_point_rad_s,
                                                double engine_rad_s) const {
  s.error_rad_s = set_point_rad_s - engine_rad_s;
  s.integral_rad = 0.0;
  return gains_.kp_nm_per_rad_s * s.error_rad_s;
}

void EngineSpeedController::saturated(SpeedControllerState& s, double achieved_nm) const {
  if (gains_.ki_nm_per_rad > 0.0)
    s.integral_rad = (achieved_nm - gains_.kp_nm_per_rad_s * s.error_rad_s) / gains_.ki_nm_per_rad;
}

}  // namespace hevsim::control
