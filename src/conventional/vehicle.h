#pragma once
// A runnable conventional car: an engine, a clutch and a manual gearbox described for the
// general transmission solver, and the driver's clutch, gear lever and throttle calibration
// (control.toml), assembled from a vehicle.toml with architecture = "conventional".
//
// Transmission conventions (data/vehicles/conventional-120kw/gearbox.toml): members with the
// roles engine and wheels and a member named "input" (the clutch's driven side); for each gear
// k = 1 .. n two modes, "gear_k" (clutch engaged, one degree of freedom) and "gear_k_open"
// (clutch disengaged or slipping: engine and wheels free). The overall ratio of gear k,
// w_engine / w_wheels, is derived from the data by the solver.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "components/engine.h"
#include "conventional/calibration.h"
#include "driver/driver.h"
#include "numerics/table.h"
#include "components/body.h"
#include "transmission/transmission.h"
#include "vehicle/vehicle.h"

namespace hevsim::conventional {

class ConventionalVehicle {
 public:
  static std::unique_ptr<ConventionalVehicle> build(const vehicle::VehicleSpec& spec, const vehicle::BuildOptions& options = {});

  ConventionalVehicle(const ConventionalVehicle&) = delete;
  ConventionalVehicle& operator=(const ConventionalVehicle&) = delete;

  const vehicle::VehicleSpec& spec() const { return spec_; }
  double mass_kg() const { return mass_kg_; }
  const components::BodyParams& body() const { return spec_.body; }
  // The driver's feel for this car: its body, with the driver's linear pedal feel (no
  // progression: the throttle's torque is linear in the pedal in every gear, and the launch's
  // progression, read through the gears as the power's, followed the traces worse). `soc`: no
  // battery to feel (the hybrid's signature).
  driver::DriverVehicleFeel driver_feel(double soc) const;

  components::Engine engine;
  transmission::Transmission transmission;
  ConventionalCalibration calibration;
  driver::DriverParams driver_params;

  std::size_t m_engine = 0, m_input = 0, m_wheels = 0;
  int gear_count = 0;
  std::array<std::size_t, kMaxGears + 1> closed_mode{}, open_mode{};  // index 1 .. gear_count
  std::array<double, kMaxGears + 1> overall_ratio{};                   // w_engine / w_wheels in gear k
  // The gear of a transmission mode (1 .. gear_count) and whether its clutch is engaged.
  int gear_of(std::size_t mode) const;
  bool clutch_engaged_in(std::size_t mode) const;
  // Vehicle speed per 1000 engine rpm in gear k, km/h (derived from the ratios and r).
  double kmh_per_1000_rpm(int gear) const;

 private:
  ConventionalVehicle(vehicle::VehicleSpec spec, const vehicle::BuildOptions& options);
  vehicle::VehicleSpec spec_;
  double mass_kg_ = 0;
};

}  // namespace hevsim::conventional
