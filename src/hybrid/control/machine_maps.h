#pragma once
// The control unit's view of its machines: limits at a speed and the electric power maps.
namespace hevsim::control {

class MachineMaps {
 public:
  virtual ~MachineMaps() = default;
  // The machines' peak torque limits at their speeds (one call a step: the control unit needs all four).
  struct TorqueLimits {
    double generator_min_nm, generator_max_nm, traction_motor_min_nm, traction_motor_max_nm;
  };
  virtual TorqueLimits torque_limits(double generator_rad_s, double traction_motor_rad_s) const = 0;
  virtual double generator_torque_for_power_nm(double speed_rad_s, double electric_power_w) const = 0;
  virtual double traction_motor_torque_for_power_nm(double speed_rad_s, double electric_power_w) const = 0;
  virtual double generator_electric_power_w(double speed_rad_s, double torque_nm) const = 0;
  virtual double traction_motor_electric_power_w(double speed_rad_s, double torque_nm) const = 0;
  // Electric power less shaft power.
  virtual double generator_loss_w(double speed_rad_s, double torque_nm) const = 0;
  virtual double traction_motor_loss_w(double speed_rad_s, double torque_nm) const = 0;
};

}  // namespace hevsim::control
