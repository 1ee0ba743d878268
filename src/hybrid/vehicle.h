#pragma once
// A runnable power-split hybrid: the components, the transmission and the control unit
// of one vehicle, assembled from its data. Immutable once built: a run keeps its own state
// (HybridRunState, simulation.h), so one vehicle serves many runs and threads at once.
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "components/battery.h"
#include "components/body.h"
#include "components/engine.h"
#include "components/machine.h"
#include "hybrid/control/calibration.h"
#include "hybrid/control/control_unit.h"
#include "hybrid/control/plant.h"
#include "hybrid/control/variogram.h"
#include "driver/driver.h"
#include "transmission/transmission.h"
#include "vehicle/vehicle.h"

namespace hevsim::hybrid {

// The ECU's access to the machine maps, through the component models and a run's lookup memory.
class ComponentMaps final : public control::MachineMaps {
 public:
  ComponentMaps(const components::Machine& generator, components::Machine::Lookup& generator_lookup,
                const components::Machine& traction_motor, components::Machine::Lookup& traction_motor_lookup)
      : gen_(generator), tm_(traction_motor), gen_memo_(generator_lookup), tm_memo_(traction_motor_lookup) {}
  TorqueLimits torque_limits(double w_gen, double w_tm) const override {
    const double gen_max = gen_.max_torque_nm(w_gen), tm_max = tm_.max_torque_nm(w_tm);
    return {-gen_max, gen_max, -tm_max, tm_max};
  }
  double generator_torque_for_power_nm(double w, double p) const override {
    return gen_.torque_for_electric_power_nm(w, p, gen_memo_);
  }
  double traction_motor_torque_for_power_nm(double w, double p) const override {
    return tm_.torque_for_electric_power_nm(w, p, tm_memo_);
  }
  double generator_electric_power_w(double w, double t) const override { return gen_.electric_power_w(w, t, gen_memo_); }
  double traction_motor_electric_power_w(double w, double t) const override {
    return tm_.electric_power_w(w, t, tm_memo_);
  }
  double generator_loss_w(double w, double t) const override { return gen_.loss_w(w, t, gen_memo_); }
  double traction_motor_loss_w(double w, double t) const override { return tm_.loss_w(w, t, tm_memo_); }
  control::PowerCurve generator_power_curve(double w) const override { return curve(gen_, w, gen_memo_); }
  control::PowerCurve traction_motor_power_curve(double w) const override { return curve(tm_, w, tm_memo_); }

 private:
  // The loss map's two speed rows around w (the run's row memory: the step's other lookups read
  // the same row), with the machine's scaling and the mirroring at a negative speed.
  static control::PowerCurve curve(const components::Machine& m, double w, components::Machine::Lookup& memo) {
    const auto& row = m.row_at(w, memo);
    const auto& map = m.params().map_loss_w;
    const std::size_t n = map.y().size();
    const double* row0 = map.values().data() + row.map_row.i * n;
    return {map.y().data(), row0,        row0 + n, n, row.map_row.t, w, (w < 0 ? -1.0 : 1.0) * m.params().torque_scale,
            m.loss_scale()};
  }
  const components::Machine& gen_;
  const components::Machine& tm_;
  components::Machine::Lookup& gen_memo_;
  components::Machine::Lookup& tm_memo_;
};

class HybridVehicle {
 public:
  static std::unique_ptr<HybridVehicle> build(const vehicle::VehicleSpec& spec, const vehicle::BuildOptions& options = {});

  HybridVehicle(const HybridVehicle&) = delete;
  HybridVehicle& operator=(const HybridVehicle&) = delete;

  const vehicle::VehicleSpec& spec() const { return spec_; }
  double mass_kg() const { return mass_kg_; }
  const components::BodyParams& body() const { return spec_.body; }

  components::Engine engine;
  components::Machine generator;
  components::Machine traction_motor;
  components::Battery battery;
  transmission::Transmission transmission;
  control::ControlCalibration calibration;
  control::PlantFigures plant;
  control::Variogram variogram;
  driver::DriverParams driver_params;

  // Transmission members by role, and the transmission modes 1, 2, 3 by name.
  std::size_t m_engine = 0, m_generator = 0, m_traction_motor = 0, m_wheels = 0;
  std::array<std::size_t, 3> mode_index{};

  const control::ControlUnit& control_unit() const { return *control_unit_; }
  // The driver's feel for this car with the battery at `soc`: its body with the inertia of the
  // electric take-off (the machines turning with the wheels), and its pedal
  // progression, the wheel force of the electric take-off (the control unit's electric drive
  // torque, ControlUnit::electric_drive_wheel_torque_nm, in the electric mode the take-off's pedal
  // chooses: mode 2 up to [electric_propulsion] mode_1_pedal_min, mode 1 above).
  driver::DriverVehicleFeel driver_feel(double soc) const;
  // The mode a shift between transmission modes a and b passes through, both modes' clutches
  // closed, for the transmission's shift_time_s (Transmission::overlap_mode); npos when that
  // shift is instant (lock-up: its clutches are a superset of mode 2's, nothing to overlap).
  std::size_t shift_overlap(std::size_t a, std::size_t b) const {
    return (a == mode_index[0] && b == mode_index[1]) || (a == mode_index[1] && b == mode_index[0]) ? overlap_1_2_
                                                                                                      : transmission::npos;
  }
  double shift_time_s() const { return transmission.description().shift_time_s; }
  // Transmission mode index (0, 1, 2 for modes 1, 2, 3) of a transmission mode (0 for others).
  int control_mode_of(std::size_t transmission_mode) const {
    return transmission_mode < control_mode_.size() ? control_mode_[transmission_mode] : 0;
  }

 private:
  HybridVehicle(vehicle::VehicleSpec spec, const vehicle::BuildOptions& options);
  vehicle::VehicleSpec spec_;
  double mass_kg_ = 0.0;
  std::vector<int> control_mode_;  // per transmission mode (the step asks every step)
  std::size_t overlap_1_2_ = transmission::npos;  // the 1-2 shift's mode (shift_overlap)
  std::unique_ptr<control::ControlUnit> control_unit_;
};

// The control unit's figures, derived from the transmission and the components.
control::PlantFigures derive_plant_figures(const vehicle::VehicleSpec& spec, double mass_kg,
                                           const transmission::Transmission& t, const components::Engine& engine,
                                           const components::Machine& generator, const components::Machine& tm,
                                           const std::array<std::size_t, 3>& mode_index);

}  // namespace hevsim::hybrid
