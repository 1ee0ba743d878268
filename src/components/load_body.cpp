#include "components/load.h"

namespace hevsim::components {

BodyParams load_body(io::TomlReader& t) {
  BodyParams b;
  b.test_mass_kg = t.number("test_mass_kg", io::positive);
  b.gross_vehicle_mass_kg = t.number("gross_vehicle_mass_kg", io::Range{b.test_mass_kg, 1e6, false, false});
  b.drag_coefficient = t.number("drag_coefficient", io::between(0, 2));
  b.frontal_area_m2 = t.number("frontal_area_m2", io::positive);
  b.rolling_resistance_coefficient = t.number("rolling_resistance_coefficient", io::between(0, 0.1));
  b.wheel_radius_m = t.number("wheel_radius_m", io::positive);
  b.wheel_inertia_kg_m2 = t.number("wheel_inertia_kg_m2", io::non_negative);
  b.air_density_kg_m3 = t.number("air_density_kg_m3", io::positive);
  b.gravity_m_s2 = t.number("gravity_m_s2", io::positive);
  b.auxiliary_load_w = t.number("auxiliary_load_w", io::non_negative);
  b.friction_brake_max_torque_nm = t.number("friction_brake_max_torque_nm", io::positive);
  t.finish();
  return b;
}

}  // namespace hevsim::components
