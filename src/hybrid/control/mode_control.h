#pragma once
// The rule-based strategy's mode control (thesis 4.2.4, 4.4.1, 4.4.4): the variogram gives the
// engine-speed set point for the pedal and the wheel speed; the set point follows a shift line
// while the pedal's own line is in the shift zone, and shifts are asked for only on the line
// (where the clutches are synchronous). Lock-up engages after a steady time on the lock-up line
// and releases when the pedal's line leaves the zone, on braking, or on a road steeper than the
// thesis' table 4.1 allows; on a grade the zone is read on the pedal less the grade's share of it
// (the pedal that would hold the speed on the level), and lock-up engages again only when the
// grade is within a fraction of the release gradient (a hysteresis that cannot hunt).
#include "hybrid/control/calibration.h"
#include "hybrid/control/plant.h"
#include "hybrid/control/variogram.h"

namespace hevsim::control {

struct ModeControlState {
  double steady_time_s = 0.0;     // steady on the lock-up line
  double downshift_time_s = 0.0;  // held on the 1-2 line below the pedal's line
  numerics::Hint2D variogram_hint;
};

struct ModeDecision {
  double raw_set_point_rad_s = 0.0;  // the pedal's own variogram line
  double set_point_rad_s = 0.0;      // after the hysteresis, within idle ... maximum speed
  int holding_line = 0;              // 0 none, 1 the 1-2 shift line, 2 the lock-up line
  int wanted_transmission_mode = 0;  // 0 mode 1, 1 mode 2, 2 mode 3
};

class ModeControl {
 public:
  ModeControl(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram)
      : plant_(plant), cal_(cal), variogram_(variogram) {}
  // With the engine running, in transmission mode `transmission_mode`, on road grade `grade`
  // (rise over run).
  ModeDecision step(ModeControlState& state, double pedal, double wheel_rad_s, int transmission_mode,
                    double acceleration_m_s2, bool braking, double grade, double dt_s) const;

 private:
  // The pedal that gives the lock-up's engine torque less what the grade takes of it.
  double level_pedal(double pedal, double wheel_rad_s, double grade) const;

  const PlantFigures& plant_;
  const ControlCalibration& cal_;
  const Variogram& variogram_;
};

}  // namespace hevsim::control
