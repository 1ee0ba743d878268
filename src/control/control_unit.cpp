#include "control/control_unit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hevsim::control {

const char* name(OperatingMode m) {
  switch (m) {
    case OperatingMode::electric_1: return "electric_1";
    case OperatingMode::electric_2: return "electric_2";
    case OperatingMode::hybrid_1: return "hybrid_1";
    case OperatingMode::hybrid_2: return "hybrid_2";
    case OperatingMode::lockup: return "lockup";
  }
  return "?";
}

const char* name(EngineState s) {
  switch (s) {
    case EngineState::off: return "off";
    case EngineState::cranking: return "cranking";
    case EngineState::running: return "running";
    case EngineState::stopping: return "stopping";
  }
  return "?";
}

namespace {

// Engine-torque change per unit change of the charging machine's torque that keeps the
// wheel torque, with the engine-speed balance kept by the PI (CVT modes) or with the
// generator as the charging machine (lock-up).
double derive_compensation(const ModeKinematics& k) {
  if (!k.engine_coordinate) {
    if (std::abs(k.per_wheel[engine]) < 1e-12) return 0.0;
    return -k.per_wheel[generator] / k.per_wheel[engine];
  }
  const double det = k.per_wheel[engine] * k.per_engine[generator] - k.per_wheel[generator] * k.per_engine[engine];
  if (std::abs(det) < 1e-12) return 0.0;
  return (-k.per_wheel[traction_motor] * k.per_engine[generator] + k.per_wheel[generator] * k.per_engine[traction_motor]) /
         det;
}

}  // namespace

double ControlUnit::motor_wheel_factor(int m) const {
  const auto& k = plant_.hybrid[m];
  if (!k.engine_coordinate || std::abs(k.per_engine[generator]) < 1e-12) return k.per_wheel[traction_motor];
  return k.per_wheel[traction_motor] -
         k.per_wheel[generator] * k.per_engine[traction_motor] / k.per_engine[generator];
}

ControlUnit::ControlUnit(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram)
    : plant_(plant), cal_(cal), variogram_(variogram), pi_(cal.engine_speed) {
  for (int m = 0; m < 3; ++m) compensation_[m] = derive_compensation(plant_.hybrid[m]);

  // Electric propulsion torque (thesis fig. 4.7): the traction-motor torque that gives, in
  // each electric mode, the wheel torque the hybrid gives at the same pedal at the match speed.
  const double w = cal_.electric.match_speed_m_s / plant_.wheel_radius_m;
  std::vector<double> pedals;
  for (int i = 0; i <= 20; ++i) pedals.push_back(0.05 * i);
  for (int e = 0; e < 2; ++e) {
    std::vector<double> torque;
    for (double p : pedals) {
      const double sp = variogram_.engine_speed_rad_s(p, w);
      const int m = (w / sp) < plant_.itot_shift_1_2 ? 0 : 1;
      const auto& k = plant_.hybrid[m];
      const double t_engine = std::min(cal_.pedal_peak_torque_fraction(p) * plant_.engine_peak_torque_nm, plant_.engine_full_load_nm(sp));
      const double t_gen = -k.per_engine[engine] * t_engine / k.per_engine[generator];
      const double wheel = k.per_wheel[engine] * t_engine + k.per_wheel[generator] * t_gen;
      const double per = plant_.electric[e].per_wheel[traction_motor];
      if (std::abs(per) < 1e-12) throw std::invalid_argument("electric mode without traction-motor drive");
      // The motor may turn backwards in an electric mode (mode 2): the sign follows the gearing.
      const double t = wheel / per, cap = cal_.electric.traction_motor_max_torque_nm;
      torque.push_back(std::clamp(t, -cap, cap));
    }
    ev_torque_[e] = numerics::Table1D(pedals, torque, numerics::Extrapolation::clamp, "electric propulsion torque");
  }
}

ControlState ControlUnit::initial_state(bool engine_running, int transmission_mode) const {
  ControlState s;
  s.engine_state = engine_running ? EngineState::running : EngineState::off;
  s.electric_mode = std::min(transmission_mode, 1);
  s.electric_allowed = !engine_running;
  return s;
}

ControlOutputs ControlUnit::step(ControlState& state, const MachineMaps& maps, const ControlInputs& in,
                                 double dt_s) const {
  ControlOutputs out;
  const ControlState::SplitMemory split_memory = state.split_memory;
  state.split_memory.valid = false;  // kept only by a step that runs the hybrid split
  const double r = plant_.wheel_radius_m;
  const double w = in.wheel_rad_s;
  const double v = w * r;
  const bool standstill = v < 0.1;
  const int tmode = in.transmission_mode;
  if (tmode != state.last_mode) {
    state.engine_speed = {};
    state.steady_time_s = state.downshift_time_s = 0.0;
    state.last_mode = tmode;
  }

  // 1. Pedal interpretation.
  if (in.pedal >= 0.999 && v < cal_.variogram.max_performance_below_m_s) state.max_performance = true;
  if (in.pedal < 0.999) state.max_performance = false;
  const double pedal = state.max_performance ? 1.1 : std::clamp(in.pedal, 0.0, 1.0);
  const bool braking = in.brake > 0.0;
  out.effective_pedal = pedal;
  out.max_performance = state.max_performance;

  // 2. Electric propulsion and 3. engine start/stop.
  if (standstill || (in.pedal <= 0.0 && v < cal_.electric.reentry_speed_m_s)) state.electric_allowed = true;
  const bool soc_ok = in.soc > cal_.electric.soc_min;
  const bool wants_engine = in.pedal >= 0.999 || !soc_ok || v > cal_.electric.max_speed_m_s(in.pedal, state.hints.electric_max_speed);
  switch (state.engine_state) {
    case EngineState::off:
      if (standstill && (in.pedal > 0.0 || !soc_ok))
        state.electric_mode = (in.pedal > cal_.electric.mode_1_pedal_min || !soc_ok) ? 0 : 1;
      if (wants_engine || !state.electric_allowed) state.engine_state = EngineState::cranking;
      break;
    case EngineState::cranking:
      if (in.engine_rad_s >= plant_.engine_firing_rad_s) {
        state.engine_state = EngineState::running;
        state.electric_allowed = false;
        state.engine_speed = {};
      }
      break;
    case EngineState::running:
      if (in.engine_rad_s < 0.5 * plant_.engine_firing_rad_s) {
        // Dragged down to (nearly) rest: it stalled; crank it again.
        state.engine_state = EngineState::cranking;
      } else if (standstill && tmode == 1) {
        // Stopped in mode 2 with the engine running: no synchronous way back to mode 1.
        // Stop the engine, shift at rest, start again in mode 1.
        state.engine_state = EngineState::stopping;
        state.electric_mode = 0;
      } else if (state.electric_allowed && !wants_engine && in.soc > cal_.electric.soc_min + cal_.electric.soc_stop_margin &&
                 tmode != 2) {
        state.engine_state = EngineState::stopping;
        state.electric_mode = std::min(tmode, 1);
      }
      break;
    case EngineState::stopping:
      if (wants_engine) state.engine_state = in.engine_rad_s >= plant_.engine_firing_rad_s ? EngineState::running
                                                                                      : EngineState::cranking;
      else if (in.engine_held) state.engine_state = EngineState::off;
      break;
  }
  out.engine_state = state.engine_state;

  const auto limits = maps.torque_limits(in.generator_rad_s, in.traction_motor_rad_s);
  const double gen_min = limits.generator_min_nm, gen_max = limits.generator_max_nm;
  const double tm_min = limits.traction_motor_min_nm, tm_max = limits.traction_motor_max_nm;
  const double brake_demand_nm = std::clamp(in.brake, 0.0, 1.0) * in.brake_max_torque_nm;
  const bool regen_possible = braking && v > cal_.regen_speed_min_m_s;
  // Only braking reads it (a lookup a step saved otherwise).
  const double regen_line_w =
      regen_possible ? std::max(cal_.socogram.regen_power_w(in.soc, state.hints.regen_line), in.battery_max_charge_w) : 0.0;  // both <= 0

  double t_engine = 0.0, t_gen = 0.0, t_tm = 0.0, regen_wheel = 0.0;
  int wanted = tmode;

  if (state.engine_state == EngineState::running) {
    // 4. Variogram and mode control with hysteresis.
    const double raw = variogram_.engine_speed_rad_s(pedal, w, state.hints.variogram);
    const double i12 = plant_.itot_shift_1_2, i23 = plant_.itot_lockup;
    const double z12 = cal_.variogram.shift_zone_1_2, z23 = cal_.variogram.shift_zone_2_3;
    const double itot_raw = w / raw;
    double sp = raw;
    int hold = 0;
    const bool steady = std::abs(in.acceleration_m_s2) < cal_.mode.lockup_steady_accel_m_s2;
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
        state.downshift_time_s += dt_s;
        if (itot_raw < i12 * (1.0 - z12) || state.downshift_time_s > cal_.mode.downshift_delay_s) wanted = 0;
      } else {
        state.downshift_time_s = 0.0;
        if (itot_raw > i23 * (1.0 - z23)) {
          sp = w / i23;
          hold = 2;
          state.steady_time_s = (steady && !braking) ? state.steady_time_s + dt_s : 0.0;
          if (state.steady_time_s >= cal_.mode.lockup_steady_time_s && itot_raw <= i23 * (1.0 + z23) &&
              w / i23 >= plant_.engine_idle_rad_s)
            wanted = 2;
        } else {
          state.steady_time_s = 0.0;
        }
      }
      sp = std::max(sp, w / i23);
    } else {
      sp = w / i23;
      hold = 2;
      if (braking || itot_raw < i23 * (1.0 - z23) || itot_raw > i23 * (1.0 + z23) ||
          w / i23 < plant_.engine_idle_rad_s)
        wanted = 1;
    }
    sp = std::clamp(sp, plant_.engine_idle_rad_s, plant_.engine_max_rad_s);
    out.raw_set_point_rad_s = raw;
    out.set_point_rad_s = sp;
    out.holding_line = hold;

    // 5. Charge control, 7. brakes, 6. engine-speed PI.
    const double t_full = plant_.engine_full_load_nm(in.engine_rad_s, state.hints.full_load);
    const double t_pedal =
        braking ? 0.0
                : std::min(cal_.pedal_peak_torque_fraction(std::min(pedal, 1.0), state.hints.pedal_torque) * plant_.engine_peak_torque_nm,
                           t_full);
    double p_set = regen_possible ? regen_line_w
                                   : cal_.socogram.power_w[tmode](braking ? 0.0 : pedal, in.soc, state.hints.socogram[tmode]);
    p_set = std::clamp(p_set, in.battery_max_charge_w, in.battery_max_discharge_w);
    out.battery_power_set_w = p_set;
    const double aux = in.auxiliary_power_w;
    const double w_engine = std::max(in.engine_rad_s, plant_.engine_idle_rad_s);
    if (tmode < 2) {
      const auto& k = plant_.hybrid[tmode];
      const double u = pi_.step(state.engine_speed, sp, in.engine_rad_s, dt_s);
      const double a6 = k.per_engine[generator], a8 = k.per_engine[traction_motor];
      const double w6 = in.generator_rad_s, w8 = in.traction_motor_rad_s;
      // Generator and motor torques that give the engine coordinate u and put p_mech into
      // the machines' shafts, for a given engine torque; returns the machines' losses (when
      // asked: the last call's torques are the answer, its losses would be thrown away).
      double t_g = 0.0, t_m = 0.0;
      const int e_mode = std::min(tmode, 1);
      const double fade = std::max(0.0, 1.0 - v / cal_.electric.match_speed_m_s);
      const double q_floor =
          fade > 0.0 ? fade * plant_.electric[e_mode].per_wheel[traction_motor] *
                             ev_torque_[e_mode](std::min(in.pedal, 1.0), state.hints.ev_torque[e_mode])
                     : 0.0;
      // The split's invariants, out of its passes.
      const double a_engine = k.per_engine[engine];
      const double b_engine = k.per_wheel[engine], b6 = k.per_wheel[generator], b8 = k.per_wheel[traction_motor];
      const double det = a6 * w8 - a8 * w6;
      const bool regular =
          std::abs(det) > 1e-3 * (std::abs(a6) + std::abs(a8)) * std::max({std::abs(w6), std::abs(w8), 1.0});
      // The passes run one after the other: a multiplication in each rather than two divisions.
      const double inv_det = regular ? 1.0 / det : 0.0;
      const bool floor_applies = !braking && std::abs(b8) > 1e-9;
      const double inv_a6 = 1.0 / a6, inv_a8 = 1.0 / a8, inv_b8 = 1.0 / b8;  // used only where finite
      auto split = [&](double t_eng, double p_mech) {
        const double rhs = u - a_engine * t_eng;
        if (regular) {
          t_g = (rhs * w8 - a8 * p_mech) * inv_det;
          t_m = (a6 * p_mech - w6 * rhs) * inv_det;
        } else {
          t_m = 0.0;
          t_g = std::abs(a6) > 1e-12 ? rhs / a6 : 0.0;
        }
        // Speed control has priority: a saturated machine leaves the other to hold the engine speed.
        if (t_g < gen_min || t_g > gen_max) {
          t_g = std::clamp(t_g, gen_min, gen_max);
          if (std::abs(a8) > 1e-9) t_m = (rhs - a6 * t_g) * inv_a8;
        }
        if (t_m < tm_min || t_m > tm_max) {
          t_m = std::clamp(t_m, tm_min, tm_max);
          if (std::abs(a6) > 1e-9) t_g = std::clamp((rhs - a8 * t_m) * inv_a6, gen_min, gen_max);
        }
        // Near standstill the motor cannot take the power the battery target asks for (its
        // speed is near zero): there it gives at least the electric take-off's wheel torque
        // for this pedal, fading out by the match speed, and never a braking torque.
        const double q_wheels = b_engine * t_eng + b6 * t_g + b8 * t_m;
        if (floor_applies && q_wheels < q_floor) {
          t_m = std::clamp(t_m + (q_floor - q_wheels) * inv_b8, tm_min, tm_max);
          if (std::abs(a6) > 1e-9) t_g = std::clamp((rhs - a8 * t_m) * inv_a6, gen_min, gen_max);
        }
        return maps.generator_loss_w(w6, t_g) + maps.traction_motor_loss_w(w8, t_m);
      };
      const double regen_floor = regen_possible ? -brake_demand_nm * w : -1e300;  // no more regen than braking asks
      // Neutral split (battery power zero): the wheel torque the pedal asks for.
      const bool adjust = p_set != 0.0 || regen_possible;
      const bool compensate = adjust && !regen_possible && p_set < 0.0;
      // The machines' losses close the balance by fixed-point passes (the loss depends on the
      // torques the loss decides). Step after step in the same split, the last step's losses
      // start them and one pass a step carries the fixed point on (the losses move little in
      // 10 ms; as a control unit iterates once a cycle): the cycles' fuel is within 1e-4 of thirty
      // passes a step (two passes: 2e-4; bench/README.md). From cold, three passes. The
      // last pass's loss is evaluated too: it is the next step's start, and the plant evaluates
      // the same point (kept in the machines' cache).
      const bool warm = split_memory.valid && split_memory.transmission_mode == tmode &&
                        split_memory.adjust == adjust && split_memory.compensate == compensate;
      // The neutral split gives the torques (no adjustment), the compensation's reference, or
      // the first passes' start; warm, adjusting and not compensating, none of them is used.
      double loss = split_memory.neutral_loss_w;
      if (!(warm && adjust && !compensate)) {
        if (!warm) loss = split(t_pedal, -aux);
        loss = split(t_pedal, -aux - loss);
      }
      const double neutral_loss = loss;
      const double p_mech_neutral = -aux - loss;
      t_engine = t_pedal;
      if (adjust) {
        const int passes = warm ? 1 : 3;
        const double inv_w_engine = 1.0 / w_engine;  // the passes run in sequence: no division in them
        if (warm) loss = split_memory.loss_w;
        for (int pass = 0; pass < passes; ++pass) {
          const double p_mech = std::max(p_set - aux - loss, regen_floor);
          // Torque compensation while charging (thesis 4.4.5): by virtual power, with the
          // engine speed held, the engine supplies the extra mechanical power the machines
          // take, so the wheel torque stays what the pedal asked for.
          if (compensate) t_engine = std::min(t_pedal - (p_mech - p_mech_neutral) * inv_w_engine, t_full);
          loss = split(t_engine, p_mech);
        }
      }
      state.split_memory = {true, tmode, adjust, compensate, neutral_loss, loss};
      out.compensation_torque_nm = t_engine - t_pedal;
      t_gen = t_g;
      t_tm = t_m;
      const double achieved = k.per_engine[engine] * t_engine + k.per_engine[generator] * t_gen +
                              k.per_engine[traction_motor] * t_tm;
      if (std::abs(achieved - u) > 1e-6) pi_.saturated(state.engine_speed, achieved);
      if (braking) {
        // Wheel torque of the machines (the engine gives none while braking), by virtual power.
        const double q_wheels = k.per_wheel[engine] * t_engine + k.per_wheel[generator] * t_gen +
                                k.per_wheel[traction_motor] * t_tm;
        regen_wheel = std::max(0.0, -q_wheels);
      }
    } else {
      // Lock-up: the traction motor stands still; the generator turns with the engine and charges.
      const double tm_standby = maps.traction_motor_electric_power_w(0.0, 0.0);
      t_gen = maps.generator_torque_for_power_nm(in.generator_rad_s, p_set - tm_standby - aux);
      t_gen = std::clamp(t_gen, gen_min, gen_max);
      t_engine = t_pedal;
      if (!regen_possible && p_set < 0.0) t_engine = std::min(t_pedal - in.generator_rad_s * t_gen / w_engine, t_full);
      out.compensation_torque_nm = t_engine - t_pedal;
      t_tm = 0.0;
    }
  } else {
    // Electric propulsion (engine off, cranking or stopping): the engine is not fuelled.
    const int e = std::min(tmode, 1);
    // At rest with the engine held, the take-off mode is engaged first (all clutches are
    // synchronous at rest); only then does the generator crank the engine.
    const bool engaging = standstill && in.engine_held && tmode != state.electric_mode;
    wanted = (state.engine_state == EngineState::off || engaging) ? state.electric_mode : e;
    t_tm = braking ? 0.0 : ev_torque_[e](std::clamp(in.pedal, 0.0, 1.0), state.hints.ev_torque[e]);
    if (engaging) {
      t_tm = 0.0;
    } else if (state.engine_state == EngineState::cranking ||
        (state.engine_state == EngineState::stopping && in.engine_rad_s >= cal_.start.stop_below_rad_s)) {
      // The generator spins the engine up (or down) while the pair keeps the electric
      // traction: Q_engine = u from the PI, Q_wheels = the electric drive torque. When the
      // machines saturate, the engine start keeps priority and the traction dips (thesis 5.1.1).
      const double target = state.engine_state == EngineState::cranking ? cal_.start.crank_target_rad_s : 0.0;
      out.set_point_rad_s = target;
      const auto& k = plant_.hybrid[e];
      const double u = pi_.step(state.engine_speed, target, in.engine_rad_s, dt_s);
      const double q_drive = plant_.electric[e].per_wheel[traction_motor] * t_tm;
      const double a6 = k.per_engine[generator], a8 = k.per_engine[traction_motor];
      const double b6 = k.per_wheel[generator], b8 = k.per_wheel[traction_motor];
      const double det = a6 * b8 - a8 * b6;
      double t6 = (u * b8 - a8 * q_drive) / det, t8 = (a6 * q_drive - b6 * u) / det;
      if (t6 < gen_min || t6 > gen_max) {
        t6 = std::clamp(t6, gen_min, gen_max);
        if (std::abs(a8) > 1e-9) t8 = (u - a6 * t6) / a8;
        else if (std::abs(b8) > 1e-9) t8 = (q_drive - b6 * t6) / b8;
      }
      t8 = std::clamp(t8, tm_min, tm_max);
      t_gen = t6;
      t_tm = t8;
      const double achieved = a6 * t_gen + a8 * t_tm;
      if (std::abs(achieved - u) > 1e-6) pi_.saturated(state.engine_speed, achieved);
    }
    if (regen_possible && state.engine_state == EngineState::off) {
      // Regenerative braking with the engine at rest: the generator and the motor share the
      // braking torque so that the engine coordinate feels none (Q_engine = 0) and the
      // one-way clutch stays engaged (in mode 2 the motor alone would spin the engine up).
      const auto& k = plant_.hybrid[e];
      const double a6 = k.per_engine[generator], a8 = k.per_engine[traction_motor];
      const double b6 = k.per_wheel[generator], b8 = k.per_wheel[traction_motor];
      const double det = a6 * b8 - a8 * b6;
      if (std::abs(det) > 1e-9) {
        const double q = -brake_demand_nm;
        const double qe = -1.0;  // a little holding torque, so that the one-way clutch stays engaged
        double t6 = (qe * b8 - a8 * q) / det, t8 = (a6 * q - b6 * qe) / det;
        // Bounded by the regen line's power and by the machines' limits (same scale on both).
        const double p_floor = regen_line_w - in.auxiliary_power_w;
        const double p_mech = t6 * in.generator_rad_s + t8 * in.traction_motor_rad_s;
        double scale = p_mech < p_floor && p_mech < 0.0 ? p_floor / p_mech : 1.0;
        if (t6 * scale < gen_min) scale = std::min(scale, gen_min / t6);
        if (t6 * scale > gen_max) scale = std::min(scale, gen_max / t6);
        if (t8 * scale < tm_min) scale = std::min(scale, tm_min / t8);
        if (t8 * scale > tm_max) scale = std::min(scale, tm_max / t8);
        scale = std::clamp(scale, 0.0, 1.0);
        t_gen = t6 * scale;
        t_tm = t8 * scale;
        regen_wheel = brake_demand_nm * scale;
      }
      out.battery_power_set_w = regen_line_w;
    }
    // The battery's limits bound the motor's share of the bus.
    const double gen_power_now = maps.generator_electric_power_w(in.generator_rad_s, t_gen);
    const double p_max = in.battery_max_discharge_w - gen_power_now - in.auxiliary_power_w;
    // (The inverse only when the bound bites: it is the costly part of this branch.)
    if (maps.traction_motor_electric_power_w(in.traction_motor_rad_s, t_tm) > p_max)
      t_tm = maps.traction_motor_torque_for_power_nm(in.traction_motor_rad_s, p_max);
    t_tm = std::clamp(t_tm, tm_min, tm_max);
  }

  out.engine_torque_nm = t_engine;
  out.fuel_on = state.engine_state == EngineState::running;
  out.generator_torque_nm = t_gen;
  out.traction_motor_torque_nm = t_tm;
  out.regen_wheel_torque_nm = regen_wheel;
  out.friction_brake_torque_nm = braking ? std::max(0.0, brake_demand_nm - regen_wheel) : 0.0;
  out.wanted_transmission_mode = wanted;
  const bool electric = state.engine_state != EngineState::running;
  if (electric) out.mode = std::min(tmode, 1) == 0 ? OperatingMode::electric_1 : OperatingMode::electric_2;
  else out.mode = tmode == 0 ? OperatingMode::hybrid_1 : tmode == 1 ? OperatingMode::hybrid_2 : OperatingMode::lockup;
  return out;
}

}  // namespace hevsim::control
