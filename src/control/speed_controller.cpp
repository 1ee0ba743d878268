#include "control/speed_controller.h"

namespace hevsim::control {

double EngineSpeedController::step(double set_point_rad_s, double engine_rad_s, double dt_s) {
  error_ = set_point_rad_s - engine_rad_s;
  integral_ += error_ * dt_s;
  return gains_.kp_nm_per_rad_s * error_ + gains_.ki_nm_per_rad * integral_;
}

void EngineSpeedController::saturated(double achieved_nm) {
  if (gains_.ki_nm_per_rad > 0.0) integral_ = (achieved_nm - gains_.kp_nm_per_rad_s * error_) / gains_.ki_nm_per_rad;
}

}  // namespace hevsim::control
