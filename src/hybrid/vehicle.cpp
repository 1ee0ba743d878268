#include "hybrid/vehicle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hybrid/control/torque_split.h"
#include "io/error.h"

namespace hevsim::hybrid {

namespace {

const components::EngineParams& need(const std::optional<components::EngineParams>& p, const vehicle::VehicleSpec& s) {
  if (!p) throw io::DataError(s.file.string() + ": engine: a power-split hybrid needs an engine");
  return *p;
}
const components::MachineParams& need(const std::optional<components::MachineParams>& p, const vehicle::VehicleSpec& s,
                                      const char* what) {
  if (!p) throw io::DataError(s.file.string() + ": " + what + ": a power-split hybrid needs a " + what);
  return *p;
}
const components::BatteryParams& need(const std::optional<components::BatteryParams>& p, const vehicle::VehicleSpec& s) {
  if (!p) throw io::DataError(s.file.string() + ": battery: a power-split hybrid needs a battery");
  return *p;
}
const control::ControlCalibration& need(const std::optional<control::ControlCalibration>& p, const vehicle::VehicleSpec& s) {
  if (!p) throw io::DataError(s.control_file.string() + ": a power-split hybrid needs its control calibration");
  return *p;
}

control::ModeKinematics one_dof_kinematics(const transmission::Transmission& t, std::size_t mode, bool engine_held,
                                           const std::array<std::size_t, 3>& members, std::size_t wheels) {
  const auto& T = t.kinematic_map(mode, engine_held);
  if (T.cols() != 1) throw std::logic_error("expected a one-degree-of-freedom mode");
  control::ModeKinematics k;
  for (int i = 0; i < 3; ++i) k.per_wheel[i] = T(static_cast<Eigen::Index>(members[i]), 0) / T(static_cast<Eigen::Index>(wheels), 0);
  k.engine_coordinate = false;
  return k;
}

}  // namespace

control::PlantFigures derive_plant_figures(const vehicle::VehicleSpec& spec, double mass_kg,
                                           const transmission::Transmission& t, const components::Engine& engine,
                                           const components::Machine& generator, const components::Machine& tm,
                                           const std::array<std::size_t, 3>& mode) {
  using transmission::Role;
  control::PlantFigures p;
  const std::array<std::size_t, 3> members{t.role_index(Role::engine), t.role_index(Role::generator),
                                           t.role_index(Role::traction_motor)};
  const std::size_t wheels = t.role_index(Role::wheels);
  const auto& inertia = t.inertia_kgm2();
  for (int m = 0; m < 3; ++m) {
    if (t.degrees_of_freedom(mode[m], false) == 2) {
      const auto w1 = t.speeds_at(mode[m], 1.0, 0.0);
      const auto e1 = t.speeds_at(mode[m], 0.0, 1.0);
      auto& k = p.hybrid[m];
      for (int i = 0; i < 3; ++i) {
        k.per_wheel[i] = w1(static_cast<Eigen::Index>(members[i]));
        k.per_engine[i] = e1(static_cast<Eigen::Index>(members[i]));
      }
      k.engine_coordinate = true;
      if (m < 2) {
        auto& M = p.free_engine_inertia[static_cast<std::size_t>(m)];
        M.wheels_kgm2 = (w1.array() * inertia.array() * w1.array()).sum();
        M.coupling_kgm2 = (w1.array() * inertia.array() * e1.array()).sum();
        M.engine_kgm2 = (e1.array() * inertia.array() * e1.array()).sum();
      }
    } else {
      p.hybrid[m] = one_dof_kinematics(t, mode[m], false, members, wheels);
    }
  }
  for (int e = 0; e < 2; ++e) p.electric[e] = one_dof_kinematics(t, mode[e], true, members, wheels);
  p.itot_shift_1_2 = t.synchronous_itot(mode[0], mode[1]);
  if (const std::size_t overlap = t.overlap_mode(mode[0], mode[1]); overlap != transmission::npos) {
    p.overlap_1_2 = one_dof_kinematics(t, overlap, false, members, wheels);
    p.overlap_1_2_known = true;
  }
  p.itot_lockup = t.synchronous_itot(mode[1], mode[2]);
  if (!std::isfinite(p.itot_shift_1_2) || !std::isfinite(p.itot_lockup))
    throw io::DataError(spec.transmission_file.string() + ": modes: expected synchronous shift points 1->2 and 2->3");

  const auto& ep = engine.params();
  p.engine_full_load_nm = ep.max_torque_nm;
  p.engine_motoring_nm = ep.motoring_torque_nm;
  p.engine_idle_rad_s = ep.idle_speed_rad_s;
  p.engine_max_rad_s = ep.max_speed_rad_s;
  p.engine_firing_rad_s = ep.firing_speed_rad_s;
  p.engine_max_power_rad_s = ep.max_power_speed_rad_s;
  p.engine_max_torque_rad_s = ep.peak_torque_speed_rad_s;
  p.engine_peak_torque_nm = ep.peak_torque_nm;
  p.engine_fuel_rate_hot_g_s = ep.fuel_rate_hot_g_s;
  p.engine_fuel_lhv_j_per_g = ep.fuel_lhv_j_per_g;
  p.generator_continuous_power_w = generator.params().continuous_power_w;
  p.generator_peak_torque_nm = generator.params().peak_torque_nm;
  p.traction_motor_peak_torque_nm = tm.params().peak_torque_nm;
  p.generator_max_rad_s = generator.params().max_speed_rad_s;
  p.traction_motor_max_rad_s = tm.params().max_speed_rad_s;
  const auto& b = spec.body;
  p.wheel_radius_m = b.wheel_radius_m;
  p.mass_kg = mass_kg;
  p.cd_a_m2 = b.drag_coefficient * b.frontal_area_m2;
  p.rolling_coefficient = b.rolling_resistance_coefficient;
  p.air_density_kg_m3 = b.air_density_kg_m3;
  p.gravity_m_s2 = b.gravity_m_s2;
  p.auxiliary_power_w = b.auxiliary_load_w;
  return p;
}

HybridVehicle::HybridVehicle(vehicle::VehicleSpec spec, const vehicle::BuildOptions& options)
    : engine(need(spec.engine, spec)),
      generator(need(spec.generator, spec, "generator")),
      traction_motor(need(spec.traction_motor, spec, "traction_motor")),
      battery(need(spec.battery, spec)),
      transmission(spec.transmission),
      calibration(need(spec.hybrid_control, spec)),
      driver_params(spec.driver),
      spec_(std::move(spec)) {
  using transmission::Role;
  mass_kg_ = options.mass_kg.value_or(spec_.body.test_mass_kg);
  if (!(mass_kg_ > 0.0)) throw io::DataError("--mass-kg: expected a positive mass, found " + std::to_string(mass_kg_));
  generator.set_limits_lifted(options.lift_machine_limits || generator.params().limits_lifted);
  traction_motor.set_limits_lifted(options.lift_machine_limits || traction_motor.params().limits_lifted);

  m_engine = transmission.role_index(Role::engine);
  m_generator = transmission.role_index(Role::generator);
  m_traction_motor = transmission.role_index(Role::traction_motor);
  m_wheels = transmission.role_index(Role::wheels);
  // The rule-based strategy's transmission modes 1, 2, 3, found by their roles in the data.
  const transmission::ModeRole roles[3] = {transmission::ModeRole::input_split, transmission::ModeRole::compound_split,
                                           transmission::ModeRole::lockup};
  for (int m = 0; m < 3; ++m) mode_index[m] = transmission.mode_role_index(roles[m]);
  control_mode_.assign(transmission.mode_count(), 0);
  for (int m = 0; m < 3; ++m) control_mode_[mode_index[m]] = m;
  if (shift_time_s() > 0.0) {
    overlap_1_2_ = transmission.overlap_mode(mode_index[0], mode_index[1]);
    if (overlap_1_2_ == transmission::npos)
      throw io::DataError(spec_.transmission_file.string() +
                          ": shift.shift_time_s: expected a [[mode]] engaging the clutches of modes 1 and 2 together "
                          "(the 1-2 shift keeps both closed that long)");
  }

  // Component inertias on their members; the vehicle's mass reflected at the wheels.
  const double r = spec_.body.wheel_radius_m;
  transmission.add_external_inertias({{m_engine, engine.params().inertia_kg_m2},
                                      {m_generator, generator.params().inertia_kg_m2},
                                      {m_traction_motor, traction_motor.params().inertia_kg_m2},
                                      {m_wheels, mass_kg_ * r * r + spec_.body.wheel_inertia_kg_m2}});

  plant = derive_plant_figures(spec_, mass_kg_, transmission, engine, generator, traction_motor, mode_index);
  try {
    variogram = control::build_variogram(plant, calibration);
  } catch (const std::invalid_argument& e) {
    throw io::DataError(e.what());
  }
  // The control unit's tables read the machines' losses through a lookup memory of their own.
  components::Machine::Lookup generator_lookup, traction_motor_lookup;
  const ComponentMaps maps(generator, generator_lookup, traction_motor, traction_motor_lookup);
  control_unit_ = std::make_unique<control::ControlUnit>(plant, calibration, variogram, &maps);
}

std::unique_ptr<HybridVehicle> HybridVehicle::build(const vehicle::VehicleSpec& spec, const vehicle::BuildOptions& options) {
  if (spec.architecture != vehicle::Architecture::power_split)
    throw io::DataError(spec.file.string() + ": architecture: expected \"power-split\" for the hybrid simulation, found \"" +
                        vehicle::to_string(spec.architecture) + "\"");
  return std::unique_ptr<HybridVehicle>(new HybridVehicle(spec, options));
}

driver::DriverVehicleFeel HybridVehicle::driver_feel(double soc) const {
  const auto& b = spec_.body;
  auto feel = driver::feel_for(mass_kg_, b.wheel_radius_m, b.wheel_inertia_kg_m2, b.rolling_resistance_coefficient,
                               b.gravity_m_s2, b.air_density_kg_m3, b.drag_coefficient * b.frontal_area_m2,
                               b.friction_brake_max_torque_nm);
  // The take-off drives the machines with the wheels (the engine held): their inertia is part
  // of what the driver pushes off (the larger of the two electric modes').
  double takeoff_inertia_kgm2 = 0.0;
  for (const auto& m : plant.free_engine_inertia) takeoff_inertia_kgm2 = std::max(takeoff_inertia_kgm2, m.wheels_kgm2);
  feel.takeoff_effective_mass_kg =
      std::max(feel.effective_mass_kg, takeoff_inertia_kgm2 / (b.wheel_radius_m * b.wheel_radius_m));
  // The electric drive's pedal axis (every breakpoint that shapes both strategies' tables) and
  // the choice's pedal.
  const control::ControlUnit& unit = control_unit();
  std::vector<double> pedals = unit.parts().split().electric_wheel_torque_nm(0).x();
  const double choice = calibration.electric.mode_1_pedal_min;
  if (choice > 0.0 && choice < 1.0 && !std::binary_search(pedals.begin(), pedals.end(), choice))
    pedals.insert(std::upper_bound(pedals.begin(), pedals.end(), choice), choice);
  std::vector<double> force;
  force.reserve(pedals.size());
  for (double p : pedals) {
    const int e = p > calibration.electric.mode_1_pedal_min ? 0 : 1;
    force.push_back(std::abs(unit.electric_drive_wheel_torque_nm(e, p, soc)) / plant.wheel_radius_m);
  }
  driver::set_progression(feel, std::move(pedals), std::move(force));
  return feel;
}

}  // namespace hevsim::hybrid
