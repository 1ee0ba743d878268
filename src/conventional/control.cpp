#include "conventional/control.h"

#include <algorithm>
#include <cmath>

namespace hevsim::conventional {

const char* name(ClutchPhase p) {
  switch (p) {
    case ClutchPhase::open: return "open";
    case ClutchPhase::engaging: return "engaging";
    case ClutchPhase::locked: return "locked";
    case ClutchPhase::shifting: return "shifting";
  }
  return "?";
}

void ConventionalControl::reset(int gear, ClutchPhase phase) {
  gear_ = gear;
  phase_ = phase;
  time_in_gear_s_ = 0;
  shift_timer_s_ = 0;
  shifts_ = 0;
  cursor_ = 0;
  launch_ = phase == ClutchPhase::open;
  kicked_down_ = false;
}

int ConventionalControl::scheduled_gear(double t) {
  const auto& iv = regulated_->intervals;
  const double tc = std::fmod(t, regulated_->duration_s);  // multicycles repeat the table
  if (cursor_ >= iv.size() || tc < iv[cursor_].from_s) cursor_ = 0;
  while (cursor_ + 1 < iv.size() && tc >= iv[cursor_].to_s) ++cursor_;
  return iv[cursor_].gear;
}

double ConventionalControl::idle_governor_nm(double w_engine, double alternator_nm) const {
  // Feed-forward of the alternator load so that the engine settles exactly at idle.
  return alternator_nm + c_.idle_gain_nm_per_rad_s * (e_.params().idle_speed_rad_s - w_engine);
}

int ConventionalControl::gear_for_speed(double w, double pedal) const {
  const double floor = c_.downshift_rad_s(pedal) * c_.upshift_margin;
  for (int k = v_.gear_count; k > 1; --k)
    if (engine_speed_in(k, w) >= floor) return k;
  return 1;
}

int ConventionalControl::engine_speed_gear(const ConventionalInputs& in) const {
  const int n = v_.gear_count, k = gear_;
  const double w = in.wheel_rad_s, wk = engine_speed_in(k, w);
  if (in.pedal >= c_.full_load_pedal) {
    const double peak = e_.params().max_power_speed_rad_s;
    if (wk >= peak && k < n) return k + 1;  // upshift at the power peak
    int best = n;                           // the most powerful gear: lowest below the peak
    for (int j = n; j >= 1; --j)
      if (engine_speed_in(j, w) < peak) best = j;
    // Kickdown, but not straight after a shift: the speed lost while the clutch was open
    // makes the driver floor the pedal for a moment, which must not undo the upshift.
    return best < k && time_in_gear_s_ >= c_.min_time_in_gear_s ? best : k;
  }
  if (time_in_gear_s_ < c_.min_time_in_gear_s) return k;
  const double up = c_.upshift_rad_s(in.pedal), down = c_.downshift_rad_s(in.pedal);
  if (k < n && !kicked_down_ && wk > up && engine_speed_in(k + 1, w) >= down * c_.upshift_margin) return k + 1;
  if (k > 1 && wk < down && engine_speed_in(k - 1, w) < up) return k - 1;
  return k;
}

ConventionalOutputs ConventionalControl::step(const ConventionalInputs& in, double h) {
  const auto& ep = e_.params();
  const int n = v_.gear_count;
  const double w = in.wheel_rad_s, w_e = in.engine_rad_s, w_in = in.input_rad_s;
  const int sched = regulated_ ? scheduled_gear(in.cycle_time_s) : -1;
  time_in_gear_s_ += h;
  if (phase_ == ClutchPhase::engaging && in.clutch_engaged) phase_ = ClutchPhase::locked;
  if (in.pedal < c_.kickdown_release_pedal) kicked_down_ = false;

  switch (phase_) {
    case ClutchPhase::locked: {
      int want = sched > 0 ? sched : sched < 0 ? engine_speed_gear(in) : gear_;
      while (want < n && engine_speed_in(want, w) > ep.max_speed_rad_s) ++want;  // never over-rev
      const bool braking_down = sched < 0 && in.brake > 0.0 && want < gear_;
      if (w_e < c_.declutch_below_rad_s || sched == 0 || braking_down) {
        phase_ = ClutchPhase::open;
      } else if (want != gear_) {
        if (want < gear_ && in.pedal >= c_.full_load_pedal) kicked_down_ = true;
        gear_ = want;
        ++shifts_;
        time_in_gear_s_ = 0;
        phase_ = ClutchPhase::shifting;
        shift_timer_s_ = c_.shift_open_time_s;
      }
      break;
    }
    case ClutchPhase::open: {
      int want = sched > 0 ? sched : sched == 0 ? gear_ : (w > 0.0 ? gear_for_speed(w, in.pedal) : 1);
      while (want < n && engine_speed_in(want, w) > ep.max_speed_rad_s) ++want;
      if (want != gear_) {
        gear_ = want;
        time_in_gear_s_ = 0;
      }
      // The accelerator starts the engagement, with the brake still held or not: a start on a
      // grade lets the clutch bite before the brake is released (a hill start), else the car
      // rolls back while the engine revs up.
      if (sched != 0 && in.pedal > c_.engage_pedal) {
        phase_ = ClutchPhase::engaging;
        launch_ = w_in < ep.idle_speed_rad_s;
      }
      break;
    }
    case ClutchPhase::shifting:
      shift_timer_s_ -= h;
      if (sched == 0) phase_ = ClutchPhase::open;
      else if (shift_timer_s_ <= 0.0) {
        phase_ = ClutchPhase::engaging;
        launch_ = false;
      }
      break;
    case ClutchPhase::engaging: {
      const bool light = in.pedal <= c_.engage_pedal;
      // Declutch near standstill when the pedal lifts, or on the brake unless launching (a hill
      // start holds the brake while the clutch bites).
      if (sched == 0 || (w_in < c_.declutch_below_rad_s && (light || (in.brake > 0.0 && !launch_)))) phase_ = ClutchPhase::open;
      break;
    }
  }

  ConventionalOutputs o;
  o.gear = gear_;
  o.phase = phase_;
  o.scheduled_gear = sched;
  o.fuel_on = true;
  switch (phase_) {
    case ClutchPhase::open:
    case ClutchPhase::shifting:
      o.engine_target_rad_s = ep.idle_speed_rad_s;
      o.engine_torque_nm = idle_governor_nm(w_e, in.alternator_torque_nm);
      break;
    case ClutchPhase::engaging: {
      const bool light = in.pedal <= c_.engage_pedal;
      const double j_engine = v_.transmission.inertia_kgm2()(static_cast<Eigen::Index>(v_.m_engine));
      if (launch_ && !light) {
        // A start from rest: the throttle as locked (but never less than what brings the
        // engine to its launch speed); the clutch passes what the engine gives beyond the
        // alternator and the torque that brings and holds it at that speed.
        const double w_launch =
            c_.launch_speed_rad_s + in.pedal * (c_.launch_full_pedal_speed_rad_s - c_.launch_speed_rad_s);
        o.engine_target_rad_s = std::max(w_in, w_launch);
        const double hold = in.alternator_torque_nm + j_engine * c_.speed_gain_per_s * (o.engine_target_rad_s - w_e);
        const double t_max = e_.max_torque_nm(w_e), t_mot = e_.motoring_torque_nm(w_e);
        o.engine_torque_nm = std::max(t_mot + in.pedal * (t_max - t_mot), hold);
        o.clutch_torque_nm = std::clamp(std::min(o.engine_torque_nm, t_max) - hold, 0.0, c_.clutch_capacity_nm);
        break;
      }
      // A re-engagement while rolling (after a shift, or at light pedal): the engine follows
      // the input shaft so that the clutch closes at once.
      o.engine_target_rad_s = w_in;
      o.clutch_torque_nm =
          light ? 0.0 : std::min(c_.clutch_capacity_nm, c_.reengage_torque_fraction * in.pedal * e_.max_torque_nm(w_e));
      const double slip = w_e - w_in;
      const double signed_clutch = slip > 0 ? o.clutch_torque_nm : slip < 0 ? -o.clutch_torque_nm : 0.0;
      o.engine_torque_nm = signed_clutch + in.alternator_torque_nm +
                           j_engine * c_.speed_gain_per_s * (o.engine_target_rad_s - w_e);
      break;
    }
    case ClutchPhase::locked: {
      const double t_mot = e_.motoring_torque_nm(w_e);
      o.engine_torque_nm = t_mot + in.pedal * (e_.max_torque_nm(w_e) - t_mot);
      if (w_e < ep.idle_speed_rad_s && in.brake <= 0.0)
        o.engine_torque_nm = std::max(o.engine_torque_nm, idle_governor_nm(w_e, in.alternator_torque_nm));
      o.engine_target_rad_s = w_e;
      break;
    }
  }
  return o;
}

}  // namespace hevsim::conventional
