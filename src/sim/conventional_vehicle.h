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
#include "driver/driver.h"
#include "numerics/table.h"
#include "sim/hybrid_vehicle.h"
#include "transmission/transmission.h"
#include "vehicle/vehicle.h"

namespace hevsim::sim {

inline constexpr int kMaxGears = 8;

// One regulated gear table (R83 Annex 4a): gear per time interval; gear 0 = clutch disengaged.
struct GearInterval {
  double from_s = 0, to_s = 0;
  int gear = 0;
};
struct RegulatedGears {
  std::string cycle;                  // applies to a cycle of this name
  std::vector<GearInterval> intervals;  // contiguous from 0 (parts joined)
  double duration_s = 0;
};

struct ConventionalCalibration {
  // [clutch]
  double clutch_capacity_nm = 0;
  double shift_open_time_s = 0;
  double declutch_below_rad_s = 0;
  double reengage_torque_fraction = 0;
  // [launch]
  double launch_speed_rad_s = 0, launch_full_pedal_speed_rad_s = 0;
  double speed_gain_per_s = 0;
  double engage_pedal = 0;
  // [idle]
  double idle_gain_nm_per_rad_s = 0;
  // [alternator]
  double alternator_efficiency = 1;
  // [shift_schedule]: engine-speed thresholds over the pedal
  numerics::Table1D upshift_rad_s, downshift_rad_s;
  double full_load_pedal = 1;
  double min_time_in_gear_s = 0;
  double upshift_margin = 1;
  std::vector<RegulatedGears> regulated;
};

// Reads control.toml strictly (file:line:key errors); gear tables are checked against gear_count.
ConventionalCalibration load_conventional_calibration(const std::filesystem::path& file, int gear_count);

class ConventionalVehicle {
 public:
  static std::unique_ptr<ConventionalVehicle> build(const vehicle::VehicleSpec& spec, const BuildOptions& options = {});

  ConventionalVehicle(const ConventionalVehicle&) = delete;
  ConventionalVehicle& operator=(const ConventionalVehicle&) = delete;

  const vehicle::VehicleSpec& spec() const { return spec_; }
  double mass_kg() const { return mass_kg_; }
  const components::BodyParams& body() const { return spec_.body; }
  driver::DriverVehicleFeel driver_feel() const;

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
  ConventionalVehicle(vehicle::VehicleSpec spec, const BuildOptions& options);
  vehicle::VehicleSpec spec_;
  double mass_kg_ = 0;
};

}  // namespace hevsim::sim
