#pragma once
// Vehicle body and road load.
//
// Inputs: vehicle speed v [m/s] (> 0 forward), road grade g (rise / run, > 0 uphill), mass m [kg].
// Outputs: resisting forces [N] (> 0 oppose forward motion) and road-load power F v [W].
// State: none.
//   F_aero  = 1/2 rho c_d A v |v|
//   F_roll  = c_r m g_n cos(atan g) sign(v)     (0 at v = 0: rolling resistance acts only when
//             moving; at standstill the caller holds the car with the brakes)
//   F_grade = m g_n sin(atan g)
// Pure functions: no allocation, no I/O.
#include <cmath>

namespace hevsim::components {

// The vehicle masses the model admits (body.test_mass_kg, gross_vehicle_mass_kg, --mass-kg):
// from a light quadricycle to a heavy truck and trailer; outside that the road load and driver
// calibrations mean nothing.
inline constexpr double min_mass_kg = 100.0;
inline constexpr double max_mass_kg = 100000.0;

struct BodyParams {
  double test_mass_kg = 0;
  double gross_vehicle_mass_kg = 0;
  double drag_coefficient = 0;
  double frontal_area_m2 = 0;
  double rolling_resistance_coefficient = 0;
  double wheel_radius_m = 0;             // dynamic rolling radius
  double wheel_inertia_kg_m2 = 0;        // all wheels, tyres and brakes, at the wheel speed
  double air_density_kg_m3 = 0;
  double gravity_m_s2 = 0;
  double auxiliary_load_w = 0;           // electrical, drawn from the battery
  double friction_brake_max_torque_nm = 0;  // all wheels together
};

// (Inline: the step loop asks for them every step.)
inline double aerodynamic_force_n(const BodyParams& b, double speed_m_s) {
  return 0.5 * b.air_density_kg_m3 * b.drag_coefficient * b.frontal_area_m2 * speed_m_s * std::abs(speed_m_s);
}

inline double rolling_force_n(const BodyParams& b, double speed_m_s, double grade, double mass_kg) {
  if (speed_m_s == 0.0) return 0.0;
  const double sign = speed_m_s > 0 ? 1.0 : -1.0;
  // (Most cycles are flat: skip the trigonometry there; cos(atan(0)) is exactly 1.)
  const double cos_slope = grade == 0.0 ? 1.0 : std::cos(std::atan(grade));
  return sign * b.rolling_resistance_coefficient * mass_kg * b.gravity_m_s2 * cos_slope;
}

inline double grade_force_n(const BodyParams& b, double grade, double mass_kg) {
  const double sin_slope = grade == 0.0 ? grade : std::sin(std::atan(grade));
  return mass_kg * b.gravity_m_s2 * sin_slope;
}
double road_load_force_n(const BodyParams& b, double speed_m_s, double grade, double mass_kg);
double road_load_power_w(const BodyParams& b, double speed_m_s, double grade, double mass_kg);

}  // namespace hevsim::components
