#pragma once
// The control unit's view of its machines: limits at a speed and the electric power maps.
#include <cstddef>

namespace hevsim::control {

// A machine's DC electric power at one speed against its torque, as the maps give it: the loss
// map is interpolated linearly in torque between its torque nodes at a fixed speed (and
// extrapolated linearly beyond the outer ones), so the power is piecewise linear in torque with
// its knots at those nodes. A view into the map (valid while the maps are): knot n = 0 ...
// knots() - 1, in rising torque, at torque_nm(n) with power_w(n).
struct PowerCurve {
  const double* axis = nullptr;  // the map's torque axis (map units, rising)
  const double* row0 = nullptr;  // the map's loss at the speed row below the speed, on that axis
  const double* row1 = nullptr;  // and at the row above
  std::size_t size = 0;
  double row_fraction = 0.0;  // the speed's fraction between the two rows
  double speed_rad_s = 0.0;
  double torque_scale = 1.0;  // machine torque per map torque; negative where the speed is (the map is read mirrored)
  double loss_scale = 1.0;    // machine loss per map loss

  std::size_t knots() const { return size; }
  double torque_nm(std::size_t n) const { return torque_scale * axis[index(n)]; }
  double power_w(std::size_t n) const {
    const std::size_t j = index(n);
    return speed_rad_s * torque_scale * axis[j] + loss_scale * (row0[j] + row_fraction * (row1[j] - row0[j]));
  }

 private:
  std::size_t index(std::size_t n) const { return torque_scale > 0.0 ? n : size - 1 - n; }
};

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
  // The electric power at a speed against torque (the same numbers as *_electric_power_w at
  // the knots, to a rounding).
  virtual PowerCurve generator_power_curve(double speed_rad_s) const = 0;
  virtual PowerCurve traction_motor_power_curve(double speed_rad_s) const = 0;
};

}  // namespace hevsim::control
