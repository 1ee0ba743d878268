#include "hybrid/control/ecms.h"

#include <algorithm>
#include <cmath>

#include "hybrid/control/control_unit.h"

namespace hevsim::control {

EcmsStrategy::EcmsStrategy(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
                           const MachineMaps* maps)
    : plant_(plant),
      cal_(cal),
      ecms_(cal.ecms),
      parts_(plant, cal, variogram, maps),
      pi_(cal.engine_speed) {}

EcmsState EcmsStrategy::initial_state(bool engine_running, int transmission_mode) const {
  EcmsState s;
  parts_.initial_state(s, engine_running, transmission_mode);
  s.wanted_mode = transmission_mode;
  return s;
}

double EcmsStrategy::equivalence(double soc) const {
  if (ecms_.equivalence == Equivalence::constant) return ecms_.s;
  return std::clamp(ecms_.s + ecms_.kp_per_soc * (ecms_.soc_target - soc), ecms_.s_min, ecms_.s_max);
}

double EcmsStrategy::wheel_torque_demand_nm(double pedal, int e, TorqueSplitState& split) const {
  return parts_.split().pedal_demand_wheel_nm(e, pedal, split.pedal_demand_hints[e]);
}

EcmsPoint EcmsStrategy::best_point(int mode, double w_lo, double w_hi, const EcmsConditions& c, const MachineMaps& maps,
                                   numerics::Hint2D& fuel_hint) const {
  EcmsPoint best;
  const auto& k = plant_.hybrid[mode];
  const double w = c.wheel_rad_s, tw = c.wheel_torque_nm;
  const double b_e = k.per_wheel[engine], b6 = k.per_wheel[generator], b8 = k.per_wheel[traction_motor];
  const double a_e = k.per_engine[engine], a6 = k.per_engine[generator], a8 = k.per_engine[traction_motor];
  const int nt = ecms_.engine_torque_points;
  auto consider = [&](double we, double te, double tg, double tm, double wg, double wm,
                      const MachineMaps::TorqueLimits& lim) {
    if (tg < lim.generator_min_nm || tg > lim.generator_max_nm || tm < lim.traction_motor_min_nm ||
        tm > lim.traction_motor_max_nm)
      return;
    const double p = maps.generator_electric_power_w(wg, tg) + maps.traction_motor_electric_power_w(wm, tm) +
                     c.auxiliary_power_w;
    if (p > c.battery_max_discharge_w || p < c.battery_max_charge_w) return;
    const double fuel = std::max(0.0, plant_.engine_fuel_rate_hot_g_s(we, te, fuel_hint));
    const double cost = fuel * plant_.engine_fuel_lhv_j_per_g + c.equivalence * p;
    if (cost < best.cost_w) best = {true, mode, we, te, tg, tm, fuel, p, cost};
  };
  auto machines_turn = [&](double wg, double wm) {
    return std::abs(wg) <= plant_.generator_max_rad_s && std::abs(wm) <= plant_.traction_motor_max_rad_s;
  };
  if (!k.engine_coordinate) {  // lock-up: the engine turns with the wheels
    const double we = b_e * w, wg = b6 * w, wm = b8 * w;
    if (we < plant_.engine_idle_rad_s || we > plant_.engine_max_rad_s || !machines_turn(wg, wm)) return best;
    const auto lim = maps.torque_limits(wg, wm);
    const double t_max = plant_.engine_full_load_nm(we);
    const bool by_generator = std::abs(b6) >= std::abs(b8);
    for (int j = 0; j < nt; ++j) {
      const double te = t_max * j / (nt - 1);
      const double rest = tw - b_e * te;
      consider(we, te, by_generator ? rest / b6 : 0.0, by_generator ? 0.0 : rest / b8, wg, wm, lim);
    }
    return best;
  }
  const double det = a6 * b8 - a8 * b6;
  if (std::abs(det) < 1e-12) return best;
  const int ns = w_hi > w_lo ? ecms_.engine_speed_points : 1;
  for (int i = 0; i < ns; ++i) {
    const double we = ns == 1 ? w_lo : w_lo + (w_hi - w_lo) * i / (ns - 1);
    const double wg = k.speed(generator, w, we), wm = k.speed(traction_motor, w, we);
    if (!machines_turn(wg, wm)) continue;
    const auto lim = maps.torque_limits(wg, wm);
    const double t_max = plant_.engine_full_load_nm(we);
    for (int j = 0; j < nt; ++j) {
      const double te = t_max * j / (nt - 1);
      // Engine coordinate unaccelerated, the wheels' coordinate the demand.
      const double re = -a_e * te, rw = tw - b_e * te;
      consider(we, te, (re * b8 - a8 * rw) / det, (a6 * rw - b6 * re) / det, wg, wm, lim);
    }
  }
  return best;
}

void EcmsStrategy::decide(EcmsState& s, const MachineMaps& maps, const EcmsConditions& c, int tmode) const {
  const double idle = plant_.engine_idle_rad_s, top = plant_.engine_max_rad_s, w = c.wheel_rad_s;
  const double w12 = w / plant_.itot_shift_1_2, w23 = w / plant_.itot_lockup;
  auto in_range = [&](double we) { return we >= idle && we <= top; };
  // The present mode's best, the demand scaled down until a point is admissible.
  EcmsConditions cc = c;
  EcmsPoint cur;
  for (const double scale : {1.0, 0.75, 0.5, 0.25, 0.0}) {
    cc.wheel_torque_nm = c.wheel_torque_nm * scale;
    cur = best_point(tmode, idle, top, cc, maps, s.fuel_hint);
    if (cur.ok) break;
  }
  // The engine speed held unless another is cheaper by the margin: each change of speed is a
  // transient the quasi-static choice does not see (the engine's inertia, the wheel torque the
  // PI takes meanwhile), and near-equal points would otherwise alternate.
  if (cur.ok && s.decided && s.wanted_mode == tmode && tmode != 2) {
    const EcmsPoint held = best_point(tmode, s.engine_set_rad_s, s.engine_set_rad_s, cc, maps, s.fuel_hint);
    if (held.ok && held.cost_w <= cur.cost_w + ecms_.switch_margin_w) cur = held;
  }
  s.decided = true;
  // Shifts the kinematics force (as the rule-based mode control): mode 2 below 1.2 x idle on the
  // 1-2 line, lock-up below idle.
  int target = tmode;
  if (tmode == 1 && w12 < 1.2 * idle) target = 0;
  else if (tmode == 2 && !in_range(w23)) target = 1;
  else if (cur.ok) {
    double best_cost = cur.cost_w - ecms_.switch_margin_w;
    auto consider = [&](int mode, bool reachable) {
      if (!reachable) return;
      const EcmsPoint p = best_point(mode, idle, top, cc, maps, s.fuel_hint);
      if (p.ok && p.cost_w < best_cost) {
        best_cost = p.cost_w;
        target = mode;
      }
    };
    if (tmode == 0) consider(1, in_range(w12));
    if (tmode == 1) {
      consider(0, in_range(w12));
      consider(2, in_range(w23));
    }
    if (tmode == 2) consider(1, true);
  }
  s.wanted_mode = target;
  if (target != tmode && tmode != 2) {
    // Towards the shift's synchronous speed, at the present mode's best torque there.
    const double ws = std::clamp(target == 2 ? w23 : w12, idle, top);
    const EcmsPoint at = best_point(tmode, ws, ws, cc, maps, s.fuel_hint);
    s.engine_set_rad_s = ws;
    s.engine_torque_nm = at.ok ? at.engine_nm : (cur.ok ? cur.engine_nm : 0.0);
    s.battery_power_w = at.ok ? at.battery_power_w : cur.battery_power_w;
    return;
  }
  s.battery_power_w = cur.battery_power_w;
  if (cur.ok) {
    s.engine_set_rad_s = cur.engine_rad_s;
    s.engine_torque_nm = cur.engine_nm;
  } else {
    s.engine_set_rad_s = idle;
    s.engine_torque_nm = 0.0;
  }
}

SupervisorDecision EcmsStrategy::follow(EcmsState& s, const ControlInputs& in, int tmode, bool standstill,
                                       double dt_s) const {
  const auto& schedule = *cal_.schedule;
  while (s.entry + 1 < schedule.size() && schedule[s.entry + 1].time_s <= s.time_s + 1e-9) ++s.entry;
  s.time_s += dt_s;
  SupervisorDecision d;
  d.effective_pedal = std::clamp(in.pedal, 0.0, 1.0);
  if (schedule.empty()) return d;
  const ScheduleEntry& e = schedule[s.entry];
  // Lock-up without fuel: the engine turns with the wheels, unfuelled (a negative torque marks it).
  const bool dragged = !e.engine_on && e.transmission_mode == 2;
  const bool want = e.engine_on || (dragged && tmode == 2);
  auto& st = s.supervisor.engine_state;
  switch (st) {
    case EngineState::off:
      if (standstill && !want) s.supervisor.electric_mode = std::min(e.transmission_mode, 1);
      if (want) st = EngineState::cranking;
      break;
    case EngineState::cranking:
      if (in.engine_rad_s >= plant_.engine_firing_rad_s) {
        st = EngineState::running;
        d.engine_fired = true;
      }
      break;
    case EngineState::running:
      if (in.engine_rad_s < 0.5 * plant_.engine_firing_rad_s) st = EngineState::cranking;
      else if (!want && tmode != 2) {
        st = EngineState::stopping;
        s.supervisor.electric_mode = std::min(tmode, 1);
      }
      break;
    case EngineState::stopping:
      if (want) st = in.engine_rad_s >= plant_.engine_firing_rad_s ? EngineState::running : EngineState::cranking;
      else if (in.engine_held) st = EngineState::off;
      break;
  }
  d.engine_state = st;
  // The decision: the schedule's mode (through mode 2 between mode 1 and lock-up), its engine
  // speed and torque; towards a shift's synchronous speed first.
  const double w = in.wheel_rad_s, idle = plant_.engine_idle_rad_s, top = plant_.engine_max_rad_s;
  int target = e.engine_on || dragged ? e.transmission_mode : tmode;
  if (std::abs(target - tmode) > 1) target = 1;
  s.wanted_mode = target;
  s.engine_torque_nm = dragged ? -1.0 : e.engine_nm;
  s.engine_set_rad_s = std::clamp(e.engine_rad_s, idle, top);
  if (target != tmode && tmode != 2)
    s.engine_set_rad_s = std::clamp(target == 2 ? w / plant_.itot_lockup : w / plant_.itot_shift_1_2, idle, top);
  return d;
}

ControlOutputs EcmsStrategy::step(EcmsState& state, const MachineMaps& maps, const ControlInputs& in, double dt_s) const {
  ControlOutputs out;
  const StepFrame f = parts_.begin(state, maps, in, dt_s);
  if (f.mode_changed) state.since_decision_s = std::numeric_limits<double>::infinity();
  const double w = f.wheel_rad_s;
  const int tmode = f.transmission_mode;
  const BrakeDemand& brake = f.brake;
  const auto& limits = f.split.limits;

  // 1. Supervisor: the rule-based strategy's start/stop rules.
  const bool replay = cal_.schedule != nullptr;
  const int e_now = f.electric_mode;
  const double electric_demand_nm =
      !replay && StrategyParts::reads_electric_demand(state, in)
          ? parts_.split().pedal_demand_wheel_nm(e_now, in.pedal, state.split.pedal_demand_hints[e_now])
          : 0.0;
  const SupervisorDecision sup =
      replay ? follow(state, in, tmode, f.standstill, dt_s) : parts_.supervise(state, f, in, dt_s, electric_demand_nm);
  parts_.take(state, sup, out);
  if (sup.engine_fired) state.since_decision_s = std::numeric_limits<double>::infinity();
  const EngineState engine_state = sup.engine_state;

  // 2. Brakes: the demand and the regenerative line (the frame's). 3. Torques.
  SplitTorques torques;
  const int e = f.electric_mode;
  if (engine_state == EngineState::running) {
    EcmsConditions c;
    c.wheel_rad_s = w;
    c.wheel_torque_nm = brake.braking ? (brake.regen_possible ? -brake.wheel_torque_nm : 0.0)
                                      : wheel_torque_demand_nm(sup.effective_pedal, e, state.split);
    c.auxiliary_power_w = in.auxiliary_power_w;
    c.battery_max_discharge_w = in.battery_max_discharge_w;
    c.battery_max_charge_w = brake.regen_possible ? f.regen_line_w : in.battery_max_charge_w;
    c.equivalence = equivalence(in.soc);
    state.since_decision_s += dt_s;
    if (!replay && state.since_decision_s >= ecms_.decision_period_s) {
      decide(state, maps, c, tmode);
      state.equivalence = c.equivalence;
      state.since_decision_s = 0.0;
    }
    out.wanted_transmission_mode = state.wanted_mode;
    // A 1-2 shift's overlap: one degree of freedom at the shift's ratio (TorqueSplit::overlap).
    const bool overlap = in.overlap_oncoming_mode >= 0 && plant_.overlap_1_2_known;
    const auto& k = overlap ? plant_.overlap_1_2 : plant_.hybrid[tmode];
    const double b_e = k.per_wheel[engine], b6 = k.per_wheel[generator], b8 = k.per_wheel[traction_motor];
    const double t_full = plant_.engine_full_load_nm(std::max(in.engine_rad_s, plant_.engine_idle_rad_s),
                                                     state.energy.full_load_hint);
    // The decision's engine power at the present speed: while the PI moves the engine to the set
    // point, the machines see the power the decision was made for.
    const double w_e = std::max(in.engine_rad_s, plant_.engine_idle_rad_s);
    const double te = replay ? std::min(state.engine_torque_nm, t_full)
                             : std::min(state.engine_torque_nm * state.engine_set_rad_s / w_e, t_full);
    double tg = 0.0, tm = 0.0;
    if (k.engine_coordinate) {
      // The engine-speed PI through the machines (its torque on the engine coordinate), the
      // wheels' torque the demand; the speed control has priority when a machine saturates.
      // After firing, until the engine first reaches its set point, the rule-based strategy's
      // run-up (TorqueSplit::speed_action): the proportional action alone, the integral not
      // wound up over the run-up's large error. The replay follows the DP's schedule with the PI.
      const double u_pi =
          replay ? pi_.step(state.split.engine_speed, state.engine_set_rad_s, in.engine_rad_s, dt_s)
                 : parts_.split().speed_action(state.split, state.engine_set_rad_s, in.engine_rad_s, brake.braking, dt_s);
      // A saturated machine leaves the other to hold the engine speed; during the run-up it
      // holds the wheels' torque instead (the run-up would otherwise take the engine's kinetic
      // energy from the wheels, as the rule-based run-up's traction floor prevents), the run-up
      // slower.
      const bool wheels_first = !replay && state.split.running_up;
      const double a_e = k.per_engine[engine], a6 = k.per_engine[generator], a8 = k.per_engine[traction_motor];
      auto solve = [&](double u) {
        // The replay: the wheels' coordinate also carries the reaction of the engine's
        // acceleration through the coupled inertia (plant.h ReducedInertia), so that the engine
        // moving between the DP's set points does not push or hold back the car, which the DP's
        // plant (the engine coordinate unaccelerated, the car on the trace) does not have.
        const double q_coupling =
            replay ? plant_.free_engine_inertia[tmode].wheel_reaction_nm(u, in.acceleration_m_s2 / plant_.wheel_radius_m) : 0.0;
        const double re = u - a_e * te, rw = c.wheel_torque_nm + q_coupling - b_e * te;
        const double det = a6 * b8 - a8 * b6;
        tg = (re * b8 - a8 * rw) / det;
        tm = (a6 * rw - b6 * re) / det;
        if (tg < limits.generator_min_nm || tg > limits.generator_max_nm) {
          tg = std::clamp(tg, limits.generator_min_nm, limits.generator_max_nm);
          if (wheels_first) {
            if (std::abs(b8) > 1e-9) tm = (rw - b6 * tg) / b8;
          } else if (std::abs(a8) > 1e-9) {
            tm = (re - a6 * tg) / a8;
          }
        }
        if (tm < limits.traction_motor_min_nm || tm > limits.traction_motor_max_nm) {
          tm = std::clamp(tm, limits.traction_motor_min_nm, limits.traction_motor_max_nm);
          if (wheels_first) {
            if (std::abs(b6) > 1e-9) tg = std::clamp((rw - b8 * tm) / b6, limits.generator_min_nm, limits.generator_max_nm);
          } else if (std::abs(a6) > 1e-9) {
            tg = std::clamp((re - a8 * tm) / a6, limits.generator_min_nm, limits.generator_max_nm);
          }
        }
      };
      // The battery's discharge bound: beyond it the plant cuts the motor and the generator's
      // torque on the engine coordinate reacts at the wheels instead (the car falls off the
      // trace while the engine is driven to its set point). The wheels' demand has priority
      // then: the PI's torque is taken back (towards none) as far as the bound asks.
      auto draw_w = [&] {
        return maps.generator_electric_power_w(in.generator_rad_s, tg) +
               maps.traction_motor_electric_power_w(in.traction_motor_rad_s, tm) + in.auxiliary_power_w;
      };
      double u = u_pi;
      solve(u);
      if (draw_w() > in.battery_max_discharge_w) {
        solve(0.0);
        if (draw_w() < in.battery_max_discharge_w) {
          double lo = 0.0, hi = 1.0;
          for (int i = 0; i < 30; ++i) {
            const double mid = 0.5 * (lo + hi);
            solve(mid * u_pi);
            (draw_w() > in.battery_max_discharge_w ? hi : lo) = mid;
          }
          u = lo * u_pi;
        }
        solve(u);
      }
      const double achieved = a_e * te + a6 * tg + a8 * tm;
      if (std::abs(achieved - u_pi) > 1e-6) pi_.saturated(state.split.engine_speed, achieved);
    } else {
      // One degree of freedom: the machine that turns faster with the wheels gives the rest of the
      // demand (in the overlap the motor: the generator stands still).
      const double rest = c.wheel_torque_nm - b_e * te;
      if (std::abs(b6) >= std::abs(b8)) tg = std::clamp(rest / b6, limits.generator_min_nm, limits.generator_max_nm);
      else tm = std::clamp(rest / b8, limits.traction_motor_min_nm, limits.traction_motor_max_nm);
    }
    if (overlap) {
      // The engine's speed follows the wheels (the speed loop starts anew after the overlap); at
      // its end the generator takes up the reaction of the mode whose clutch stays.
      state.split.engine_speed = {};
      const int kept = state.wanted_mode == tmode ? tmode : in.overlap_oncoming_mode;
      tg = in.overlap_ends ? parts_.split().overlap_reaction_nm(kept, te, tm, limits) : 0.0;
    }
    torques.engine_nm = te;
    torques.generator_nm = tg;
    torques.traction_motor_nm = tm;
    if (brake.braking) torques.regen_wheel_nm = std::max(0.0, -(b_e * te + b6 * tg + b8 * tm));
    out.raw_set_point_rad_s = out.set_point_rad_s = state.engine_set_rad_s;
    out.battery_power_set_w = state.battery_power_w;
  } else {
    // Electric drive, cranking and stopping: the machines asked for the pedal demand's wheel torque.
    const double drive_nm = parts_.split().pedal_demand_wheel_nm(e, in.pedal, state.split.pedal_demand_hints[e]);
    torques = parts_.electric(state, maps, f, in, engine_state, drive_nm, dt_s, out);
    state.since_decision_s = std::numeric_limits<double>::infinity();
    if (!replay) state.wanted_mode = out.wanted_transmission_mode;
    state.decided = false;
  }

  // 4. Friction brakes, the hill hold and the outputs (the replay's lock-up without fuel unfuelled).
  parts_.finish(state, f, in, engine_state, torques, replay && state.engine_torque_nm < 0.0, out);
  return out;
}

}  // namespace hevsim::control
