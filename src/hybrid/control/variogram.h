#pragma once
// Variogram (thesis 4.4.1): engine-speed set point from pedal (0 ... 1.1) and wheel speed.
//
// Lines, each an engine speed against wheel speed:
//   0 ... 0.99  cruising; evenly spread between the 0 line and the 0.99 line at every
//               wheel speed, and the 0.2 ... 0.6 lines meet the lock-up line where
//               that pedal, through the engine's pedal map alone, levels the car in
//               mode 3 on a level road (so the car cruises into lock-up);
//   1.0         kickdown: a fixed-ratio climb just inside the 1-2 shift zone (so that an
//               80-120 km/h kickdown stays in mode 2), between the engine's speeds of
//               maximum torque and maximum power;
//   1.1         maximum performance: in mode 1 the highest engine speed whose full-load
//               power the generator can carry continuously, |P_gen| = P_engine (1 - Itot/Itot_12);
//               in mode 2 the speed of maximum power.
// build_variogram() is the calibration generator: every line is computed from the vehicle
// data (PlantFigures) and the calibration rules, never typed in.
#include <vector>

#include "hybrid/control/calibration.h"
#include "hybrid/control/plant.h"
#include "numerics/table.h"

namespace hevsim::control {

struct LevelOutPoint {
  double pedal = 0.0;
  double wheel_rad_s = 0.0;   // where this pedal levels the car in lock-up
  double engine_rad_s = 0.0;  // on the lock-up line
};

class Variogram {
 public:
  Variogram() = default;
  Variogram(numerics::Table2D lines, double itot_shift_1_2, double itot_lockup, std::vector<LevelOutPoint> level_out);

  // Set point in rad/s for pedal in [0, 1.1] and wheel speed in rad/s.
  double engine_speed_rad_s(double pedal, double wheel_rad_s) const { return lines_(pedal, wheel_rad_s); }
  // The same, trying the caller's last segments first (the control unit, step after step).
  double engine_speed_rad_s(double pedal, double wheel_rad_s, numerics::Hint2D& hint) const {
    return lines_(pedal, wheel_rad_s, hint);
  }
  double shift_line_1_2_rad_s(double wheel_rad_s) const { return wheel_rad_s / itot_shift_1_2_; }
  double lockup_line_rad_s(double wheel_rad_s) const { return wheel_rad_s / itot_lockup_; }
  double itot_shift_1_2() const { return itot_shift_1_2_; }
  double itot_lockup() const { return itot_lockup_; }

  const numerics::Table2D& lines() const { return lines_; }  // (pedal, wheel speed) -> engine speed
  const std::vector<LevelOutPoint>& level_out() const { return level_out_; }

 private:
  numerics::Table2D lines_;
  double itot_shift_1_2_ = 0.0, itot_lockup_ = 0.0;
  std::vector<LevelOutPoint> level_out_;
};

Variogram build_variogram(const PlantFigures& plant, const ControlCalibration& cal);

// Wheel speed where `pedal` levels the car in lock-up on a level road, or a negative
// value where it cannot (too little torque at the lowest lock-up speed, or more than
// the road load at the grid's top speed).
double level_out_wheel_speed(const PlantFigures& plant, const ControlCalibration& cal, double pedal);

}  // namespace hevsim::control
