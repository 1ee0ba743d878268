#include "components/body.h"

#include <cmath>

namespace hevsim::components {

double road_load_force_n(const BodyParams& b, double speed_m_s, double grade, double mass_kg) {
  return aerodynamic_force_n(b, speed_m_s) + rolling_force_n(b, speed_m_s, grade, mass_kg) +
         grade_force_n(b, grade, mass_kg);
}

double road_load_power_w(const BodyParams& b, double speed_m_s, double grade, double mass_kg) {
  return road_load_force_n(b, speed_m_s, grade, mass_kg) * speed_m_s;
}

}  // namespace hevsim::components
