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

ConventionalControlState ConventionalControl::initial_state(int gear, ClutchPhase phase) const {
  ConventionalControlState s;
  s.gear = gear;
  s.phase = phase;
  s.launch = phase == ClutchPhase::open;
  return s;
}

int ConventionalControl::scheduled_gear(ConventionalControlState& st, const RegulatedGears& table, double t) const {
  const auto& iv = table.intervals;
  const double tc = std::fmod(t, table.duration_s);  // multicycles repeat the table
  if (st.cursor >= iv.size() || tc < iv[st.cursor].from_s) st.cursor = 0;
  while (st.cursor + 1 < iv.size() && tc >= iv[st.cursor].to_s) ++st.cursor;
  return iv[st.cursor].gear;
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

int ConventionalControl::engine_speed_gear(const ConventionalControlState& st, const ConventionalInputs& in) const {
  const int n = v_.gear_count, k = st.gear;
  const double w = in.wheel_rad_s, wk = engine_speed_in(k, w);
  if (in.pedal >= c_.full_load_pedal) {
    const double peak = e_.params().max_power_speed_rad_s;
    if (wk >= peak && k < n) return k + 1;  // upshift at the power peak
    int best = n;                           // the most powerful gear: lowest below the peak
    for (int j = n; j >= 1; --j)
      if (engine_speed_in(j, w) < peak) best = j;
    // Kickdown, but not straight after a shift: the speed lost while the clutch was open
    // makes the driver floor the pedal for a moment, which must not undo the upshift. After a
    // part-load downshift it waits too: on a cycle the extra shifts lose more speed with the
    // clutch open than they gain (worse trace following, more fuel); the price is a slower
    // 80-120 km/h (README, "The conventional car").
    return best < k && st.time_in_gear_s >= c_.min_time_in_gear_s ? best : k;
  }
  if (st.time_in_gear_s < c_.min_time_in_gear_s) return k;
  const double up = c_.upshift_rad_s(in.pedal), down = c_.downshift_rad_s(in.pedal);
  if (k < n && !st.kicked_down && wk > up && engine_speed_in(k + 1, w) >= down * c_.upshift_margin) return k + 1;
  if (k > 1 && wk < down && engine_speed_in(k - 1, w) < up) return k - 1;
  return k;
}

ConventionalOutputs ConventionalControl::step(ConventionalControlState& st, const ConventionalInputs& in,
                                              const RegulatedGears* regulated, double h) const {
  const auto& ep = e_.params();
  const int n = v_.gear_count;
  const double w = in.wheel_rad_s, w_e = in.engine_rad_s, w_in = in.input_rad_s;
  const int sched = regulated ? scheduled_gear(st, *regulated, in.cycle_time_s) : -1;
  st.time_in_gear_s += h;
  if (st.phase == ClutchPhase::engaging && in.clutch_engaged) st.phase = ClutchPhase::locked;
  if (in.pedal < c_.kickdown_release_pedal) st.kicked_down = false;

  switch (st.phase) {
    case ClutchPhase::locked: {
      int want = sched > 0 ? sched : sched < 0 ? engine_speed_gear(st, in) : st.gear;
      while (want < n && engine_speed_in(want, w) > ep.max_speed_rad_s) ++want;  // never over-rev
      const bool braking_down = sched < 0 && in.brake > 0.0 && want < st.gear;
      if (w_e < c_.declutch_below_rad_s || sched == 0 || braking_down) {
        st.phase = ClutchPhase::open;
      } else if (want != st.gear) {
        if (want < st.gear && in.pedal >= c_.full_load_pedal) st.kicked_down = true;
        st.gear = want;
        ++st.shifts;
        st.time_in_gear_s = 0;
        st.phase = ClutchPhase::shifting;
        st.shift_timer_s = c_.shift_open_time_s;
      }
      break;
    }
    case ClutchPhase::open: {
      int want = sched > 0 ? sched : sched == 0 ? st.gear : (w > 0.0 ? gear_for_speed(w, in.pedal) : 1);
      while (want < n && engine_speed_in(want, w) > ep.max_speed_rad_s) ++want;
      if (want != st.gear) {
        st.gear = want;
        st.time_in_gear_s = 0;
      }
      // The accelerator starts the engagement, with the brake still held or not: a start on a
      // grade lets the clutch bite before the brake is released (a hill start), else the car
      // rolls back while the engine revs up.
      if (sched != 0 && in.pedal > c_.engage_pedal) {
        st.phase = ClutchPhase::engaging;
        st.launch = w_in < ep.idle_speed_rad_s;
      }
      break;
    }
    case ClutchPhase::shifting:
      st.shift_timer_s -= h;
      if (sched == 0) st.phase = ClutchPhase::open;
      else if (st.shift_timer_s <= 0.0) {
        st.phase = ClutchPhase::engaging;
        st.launch = false;
      }
      break;
    case ClutchPhase::engaging: {
      const bool light = in.pedal <= c_.engage_pedal;
      // Declutch near standstill when the pedal lifts, or on the brake unless launching (a hill
      // start holds the brake while the clutch bites).
      if (sched == 0 || (w_in < c_.declutch_below_rad_s && (light || (in.brake > 0.0 && !st.launch)))) st.phase = ClutchPhase::open;
      break;
    }
  }

  ConventionalOutputs o;
  o.gear = st.gear;
  o.phase = st.phase;
  o.scheduled_gear = sched;
  o.fuel_on = true;
  switch (st.phase) {
    case ClutchPhase::open:
    case ClutchPhase::shifting:
      o.engine_target_rad_s = ep.idle_speed_rad_s;
      o.engine_torque_nm = idle_governor_nm(w_e, in.alternator_torque_nm);
      break;
    case ClutchPhase::engaging: {
      const bool light = in.pedal <= c_.engage_pedal;
      const double j_engine = v_.transmission.inertia_kgm2()(static_cast<Eigen::Index>(v_.m_engine));
      if (st.launch && !light) {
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
