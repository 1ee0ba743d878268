#include "conventional/vehicle.h"

#include <cmath>

#include "io/csv.h"
#include "io/data_paths.h"
#include "io/error.h"
#include "io/toml_reader.h"
#include "numerics/units.h"

namespace hevsim::conventional {

ConventionalVehicle::ConventionalVehicle(vehicle::VehicleSpec spec, const vehicle::BuildOptions& options)
    : engine(*spec.engine),
      transmission(spec.transmission),
      calibration(*spec.conventional_control),
      driver_params(spec.driver),
      spec_(std::move(spec)) {
  using transmission::Role;
  const auto& tf = spec_.transmission_file;
  mass_kg_ = options.mass_kg.value_or(spec_.body.test_mass_kg);
  if (!(mass_kg_ > 0.0)) throw io::DataError("--mass-kg: expected a positive mass, found " + std::to_string(mass_kg_));
  m_engine = transmission.role_index(Role::engine);
  m_wheels = transmission.role_index(Role::wheels);
  m_input = transmission.member_index("input");
  for (int k = 1; k <= kMaxGears; ++k) {
    const std::string closed = "gear_" + std::to_string(k);
    bool has = false;
    for (const auto& m : transmission.description().modes) has = has || m.name == closed;
    if (!has) break;
    gear_count = k;
    closed_mode[static_cast<std::size_t>(k)] = transmission.mode_index(closed);
    open_mode[static_cast<std::size_t>(k)] = transmission.mode_index(closed + "_open");
    const double r = transmission.member_ratio(closed_mode[static_cast<std::size_t>(k)], m_engine, m_wheels);
    if (!(std::isfinite(r) && r > 0.0))
      throw io::DataError(tf.string() + ": mode " + closed + ": expected a fixed forward ratio engine/wheels");
    overall_ratio[static_cast<std::size_t>(k)] = r;
  }
  if (gear_count == 0) throw io::DataError(tf.string() + ": modes: expected modes gear_1, gear_1_open, ...");
  for (int k = 2; k <= gear_count; ++k)
    if (!(overall_ratio[static_cast<std::size_t>(k)] < overall_ratio[static_cast<std::size_t>(k - 1)]))
      throw io::DataError(tf.string() + ": modes: expected gear ratios falling from gear 1 up");

  const double r = spec_.body.wheel_radius_m;
  transmission.add_external_inertias(
      {{m_engine, engine.params().inertia_kg_m2}, {m_wheels, mass_kg_ * r * r + spec_.body.wheel_inertia_kg_m2}});
}

std::unique_ptr<ConventionalVehicle> ConventionalVehicle::build(const vehicle::VehicleSpec& spec,
                                                                const vehicle::BuildOptions& options) {
  if (spec.architecture != vehicle::Architecture::conventional)
    throw io::DataError(spec.file.string() + ": architecture: expected \"conventional\" for the conventional simulation, found \"" +
                        vehicle::to_string(spec.architecture) + "\"");
  if (!spec.engine) throw io::DataError(spec.file.string() + ": engine: a conventional car needs an engine");
  if (!spec.conventional_control)
    throw io::DataError(spec.control_file.string() + ": a conventional car needs its control calibration");
  return std::unique_ptr<ConventionalVehicle>(new ConventionalVehicle(spec, options));
}

driver::DriverVehicleFeel ConventionalVehicle::driver_feel(double /*soc*/) const {
  const auto& b = spec_.body;
  return driver::feel_for(mass_kg_, b.wheel_radius_m, b.wheel_inertia_kg_m2, b.rolling_resistance_coefficient,
                          b.gravity_m_s2, b.air_density_kg_m3, b.drag_coefficient * b.frontal_area_m2,
                          b.friction_brake_max_torque_nm);
}

int ConventionalVehicle::gear_of(std::size_t mode) const {
  for (int k = 1; k <= gear_count; ++k)
    if (closed_mode[static_cast<std::size_t>(k)] == mode || open_mode[static_cast<std::size_t>(k)] == mode) return k;
  return 0;
}

bool ConventionalVehicle::clutch_engaged_in(std::size_t mode) const {
  for (int k = 1; k <= gear_count; ++k)
    if (closed_mode[static_cast<std::size_t>(k)] == mode) return true;
  return false;
}

double ConventionalVehicle::kmh_per_1000_rpm(int gear) const {
  return units::rpm(1000.0) / overall_ratio[static_cast<std::size_t>(gear)] * spec_.body.wheel_radius_m * units::m_s_to_kmh;
}

}  // namespace hevsim::conventional
