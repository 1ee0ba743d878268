#include "control/speed_controller.h"

#include <algorithm>
#include <cmath>

namespace hevsim::control {

EngineSpeedController::Result EngineSpeedController::step(double set_point_rad_s, double engine_rad_s,
                                                          const ModeKinematics& k, double engine_torque_nm,
                                                          double traction_motor_torque_nm, double gen_min_nm,
                                                          double gen_max_nm, double dt_s) {
  const double a_gen = k.per_engine[generator];
  if (std::abs(a_gen) < 1e-12) return {0.0, false};  // the generator cannot act on the engine in this mode
  const double error = set_point_rad_s - engine_rad_s;
  integral_ += error * dt_s;
  const double others = k.per_engine[engine] * engine_torque_nm + k.per_engine[traction_motor] * traction_motor_torque_nm;
  const double u = gains_.kp_nm_per_rad_s * error + gains_.ki_nm_per_rad * integral_;
  const double wanted = (u - others) / a_gen;
  const double torque = std::clamp(wanted, gen_min_nm, gen_max_nm);
  const bool saturated = torque != wanted;
  if (saturated && gains_.ki_nm_per_rad > 0.0) {
    const double u_achieved = a_gen * torque + others;
    integral_ = (u_achieved - gains_.kp_nm_per_rad_s * error) / gains_.ki_nm_per_rad;
  }
  return {torque, saturated};
}

}  // namespace hevsim::control
