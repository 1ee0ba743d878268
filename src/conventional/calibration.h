#pragma once
// The conventional car's control calibration (control.toml of architecture = "conventional"):
// the driver's clutch, gear lever and throttle, the idle governor, the alternator and the
// gear-shift schedule, with the regulated gear tables of the cycles that prescribe gears.
//
// Gearbox convention (data/vehicles/conventional-120kw/gearbox.toml): for each gear k = 1 .. n
// two transmission modes, "gear_k" (clutch engaged) and "gear_k_open" (clutch open or slipping).
#include <filesystem>
#include <string>
#include <vector>

#include "numerics/table.h"
#include "transmission/description.h"

namespace hevsim::conventional {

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
  double kickdown_release_pedal = 0;  // after a kickdown, part-load upshifts wait for the pedal below this
  std::vector<RegulatedGears> regulated;
};

// Reads control.toml strictly (file:line:key errors); gear tables are checked against gear_count.
ConventionalCalibration load_conventional_calibration(const std::filesystem::path& file, int gear_count);

// The number of gears of a gearbox description: modes gear_1, gear_2, ... without a gap.
int gear_count(const transmission::TransmissionDescription& gearbox);

}  // namespace hevsim::conventional
