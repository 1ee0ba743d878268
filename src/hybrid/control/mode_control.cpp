#include "hybrid/control/mode_control.h"

#include <algorithm>
#include <cmath>

namespace hevsim::control {

double ModeControl::level_pedal(double pedal, double w, double grade) const {
  const double v = w * plant_.wheel_radius_m;
  const double grade_force_n = plant_.road_load_force_n(v, grade) - plant_.road_load_force_n(v);
  const double grade_engine_nm = grade_force_n * plant_.wheel_radius_m / plant_.hybrid[2].per_wheel[engine];
  const double fraction = cal_.pedal_peak_torque_fraction(std::min(pedal, 1.0)) - grade_engine_nm / plant_.engine_peak_torque_nm;
  return cal_.pedal_of_peak_torque_fraction(fraction);
}

ModeDecision ModeControl::step(ModeControlState& s, double pedal, double w, int tmode, double acceleration_m_s2,
                               bool braking, double grade, double dt_s) const {
  ModeDecision d;
  int wanted = tmode;
  const double raw = variogram_.engine_speed_rad_s(pedal, w, s.variogram_hint);
  const double i12 = plant_.itot_shift_1_2, i23 = plant_.itot_lockup;
  const double z12 = cal_.variogram.shift_zone_1_2, z23 = cal_.variogram.shift_zone_2_3;
  const double itot_raw = w / raw;
  double sp = raw;
  int hold = 0;
  const bool steady = std::abs(acceleration_m_s2) < cal_.mode.lockup_steady_accel_m_s2;
  // Table 4.1's gradients at this speed, and the lock-up's zone read on the level pedal where
  // lock-up may hold (beyond those gradients the pedal's own line decides, as on the level: a
  // car climbing a steep grade in mode 2 needs its engine speed, not the lock-up line's).
  const bool near_lockup = tmode == 2 || (tmode == 1 && itot_raw >= i12);
  double uphill = 0.0, downhill = 0.0;
  if (near_lockup) {
    const double v = w * plant_.wheel_radius_m;
    uphill = cal_.mode.lockup_release_uphill(v);
    downhill = cal_.mode.lockup_release_downhill(v);
  }
  const bool lockup_grade = grade != 0.0 && near_lockup && grade <= uphill && grade >= -downhill;
  const double itot_lock =
      lockup_grade ? w / variogram_.engine_speed_rad_s(level_pedal(pedal, w, grade), w, s.variogram_hint) : itot_raw;
  if (tmode == 0) {
    // The pedal's line lies in mode 2: follow the 1-2 line and shift as soon as the
    // clutch is synchronous on it. The way back needs the far edge of the zone (below).
    if (itot_raw > i12) {
      sp = w / i12;
      hold = 1;
      wanted = 1;
    }
  } else if (tmode == 1) {
    if (w / i12 < 1.2 * plant_.engine_idle_rad_s) {
      // Slowing down in mode 2: meet the 1-2 line while it is still above idle, and shift
      // down there; below it only mode 1 can run the engine.
      sp = w / i12;
      hold = 1;
      wanted = 0;
    } else if (itot_raw < i12) {
      sp = w / i12;
      hold = 1;
      s.downshift_time_s += dt_s;
      if (itot_raw < i12 * (1.0 - z12) || s.downshift_time_s > cal_.mode.downshift_delay_s) wanted = 0;
    } else {
      s.downshift_time_s = 0.0;
      if (itot_lock > i23 * (1.0 - z23)) {
        sp = w / i23;
        hold = 2;
        const double f = cal_.mode.lockup_engage_fraction;
        const bool gentle = grade <= f * uphill && grade >= -f * downhill;
        s.steady_time_s = (steady && !braking && gentle) ? s.steady_time_s + dt_s : 0.0;
        if (s.steady_time_s >= cal_.mode.lockup_steady_time_s && itot_lock <= i23 * (1.0 + z23) &&
            w / i23 >= plant_.engine_idle_rad_s)
          wanted = 2;
      } else {
        s.steady_time_s = 0.0;
      }
    }
    sp = std::max(sp, w / i23);
  } else {
    sp = w / i23;
    hold = 2;
    if (braking || itot_lock < i23 * (1.0 - z23) || itot_lock > i23 * (1.0 + z23) || w / i23 < plant_.engine_idle_rad_s ||
        grade > uphill || grade < -downhill)
      wanted = 1;
  }
  d.raw_set_point_rad_s = raw;
  d.set_point_rad_s = std::clamp(sp, plant_.engine_idle_rad_s, plant_.engine_max_rad_s);
  d.holding_line = hold;
  d.wanted_transmission_mode = wanted;
  return d;
}

}  // namespace hevsim::control
