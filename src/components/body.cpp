#include "components/body.h"

#include <cmath>

namespace hevsim::components {

double aerodynamic_force_n(const BodyParams& b, double speed_m_s) {
  return 0.5 * b.air_density_kg_m3 * b.drag_coefficient * b.frontal_area_m2 * speed_m_s * std::abs(speed_m_s);
}

double rolling_force_n(const BodyParams& b, double speed_m_s, double grade, double mass_kg) {
  if (speed_m_s == 0.0) return 0.0;
  const double sign = speed_m_s > 0 ? 1.0 : -1.0;
  // (Most cycles are flat: skip the trigonometry there; cos(atan(0)) is exactly 1.)
  const double cos_slope = grade == 0.0 ? 1.0 : std::cos(std::atan(grade));
  return sign * b.rolling_resistance_coefficient * mass_kg * b.gravity_m_s2 * cos_slope;
}

double grade_force_n(const BodyParams& b, double grade, double mass_kg) {
  const double sin_slope = grade == 0.0 ? grade : std::sin(std::atan(grade));
  return mass_kg * b.gravity_m_s2 * sin_slope;
}

double road_load_force_n(const BodyParams& b, double speed_m_s, double grade, double mass_kg) {
  return aerodynamic_force_n(b, speed_m_s) + rolling_force_n(b, speed_m_s, grade, mass_kg) +
         grade_force_n(b, grade, mass_kg);
}

double road_load_power_w(const BodyParams& b, double speed_m_s, double grade, double mass_kg) {
  return road_load_force_n(b, speed_m_s, grade, mass_kg) * speed_m_s;
}

}  // namespace hevsim::components
