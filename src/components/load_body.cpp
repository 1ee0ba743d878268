#include "components/load.h"

namespace hevsim::components {

BodyParams load_body(io::TomlReader& t) {
  BodyParams b;
  // Plausibility ranges (README "Validated ranges"): wide enough for any road vehicle from a
  // quadricycle to a loaded truck, narrow enough to refuse typing slips and unit mix-ups.
  b.test_mass_kg = t.number("test_mass_kg", io::between(min_mass_kg, max_mass_kg));
  b.gross_vehicle_mass_kg = t.number("gross_vehicle_mass_kg", io::between(b.test_mass_kg, max_mass_kg));
  b.drag_coefficient = t.number("drag_coefficient", io::between(0.05, 2));  // record cars 0.1, a box 1.2
  b.frontal_area_m2 = t.number("frontal_area_m2", io::between(0.3, 20));
  b.rolling_resistance_coefficient = t.number("rolling_resistance_coefficient", io::between(0, 0.1));
  b.wheel_radius_m = t.number("wheel_radius_m", io::between(0.1, 2));
  b.wheel_inertia_kg_m2 = t.number("wheel_inertia_kg_m2", io::between(0, 1000));
  b.air_density_kg_m3 = t.number("air_density_kg_m3", io::between(0.5, 1.6));  // high mountains to -40 C
  b.gravity_m_s2 = t.number("gravity_m_s2", io::between(9.7, 9.9));            // on the Earth's surface
  b.auxiliary_load_w = t.number("auxiliary_load_w", io::between(0, 1e5));
  b.friction_brake_max_torque_nm = t.number("friction_brake_max_torque_nm", io::Range{0, 1e6, true, false});
  t.finish();
  return b;
}

}  // namespace hevsim::components
