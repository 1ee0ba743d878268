#pragma once
// What a conventional car's run records each sample: the driveline columns and the gearbox's
// and clutch's own.
#include <vector>

#include "sim/time_series.h"

namespace hevsim::conventional {

struct Sample : sim::DrivelineSample {
  int gear = 0;            // the gear engaged in the gearbox (1 .. N)
  int clutch_phase = 0;    // ClutchPhase: 0 open, 1 engaging, 2 locked, 3 shifting
  int clutch_locked = 0;   // 1 while the clutch transmits without slip
  double engine_set_point_rpm = 0;    // the idle governor's and launch control's target
  double clutch_input_speed_rpm = 0;  // the gearbox input shaft
  double clutch_torque_nm = 0;        // friction torque while slipping

  static const std::vector<sim::Field<Sample>>& fields();
};

}  // namespace hevsim::conventional
