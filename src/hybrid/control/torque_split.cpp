#include "hybrid/control/torque_split.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace hevsim::control {

namespace {

// The union of the axes, within [lo, hi], rising.
std::vector<double> merged_axis(std::initializer_list<const std::vector<double>*> axes, double lo, double hi) {
  std::vector<double> x;
  for (const auto* a : axes)
    for (double v : *a)
      if (v >= lo && v <= hi) x.push_back(v);
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  return x;
}

// The machines' steady split: the generator and traction-motor torques (t6, t8) that give the
// engine coordinate q_engine (a6 t6 + a8 t8) and put p_mech into the machines' shafts
// (w6 t6 + w8 t8) at their speeds w6, w8. Where the pair is near singular (the machines' speeds
// in nearly the proportion of their gearing on the engine), the generator alone balances the
// engine coordinate. The hybrid split solves it in each of its passes, the electric torque table
// at the steady split the hybrid split holds.
class MachineSplit {
 public:
  // The last rounding: the hybrid split's passes run one after the other, a multiplication by
  // the reciprocal in each rather than two divisions; the table, built once, divides (the
  // reciprocal would move a sixth of its entries by a rounding).
  enum class Rounding { division, reciprocal };

  MachineSplit(double a6, double a8, double w6, double w8)
      : a6_(a6), a8_(a8), w6_(w6), w8_(w8), det_(a6 * w8 - a8 * w6) {
    regular_ = std::abs(det_) > 1e-3 * (std::abs(a6) + std::abs(a8)) * std::max({std::abs(w6), std::abs(w8), 1.0});
    inv_det_ = regular_ ? 1.0 / det_ : 0.0;
  }

  template <Rounding rounding>
  void solve(double q_engine, double p_mech, double& t6, double& t8) const {
    if (regular_) {
      const double n6 = q_engine * w8_ - a8_ * p_mech, n8 = a6_ * p_mech - w6_ * q_engine;
      if constexpr (rounding == Rounding::reciprocal) {
        t6 = n6 * inv_det_;
        t8 = n8 * inv_det_;
      } else {
        t6 = n6 / det_;
        t8 = n8 / det_;
      }
    } else {
      t8 = 0.0;
      t6 = std::abs(a6_) > 1e-12 ? q_engine / a6_ : 0.0;
    }
  }

 private:
  double a6_, a8_, w6_, w8_, det_;
  bool regular_ = false;
  double inv_det_ = 0.0;
};

// The scale (at most `scale`, not below 0) of a change d of a machine's torque from `base` that
// keeps the torque within [lo, hi].
double within_limits(double scale, double base, double d, double lo, double hi) {
  if (d > 0.0 && base + scale * d > hi) return std::max(0.0, (hi - base) / d);
  if (d < 0.0 && base + scale * d < lo) return std::max(0.0, (lo - base) / d);
  return scale;
}

// One machine's electric power along a line of its torques, t(x) = t0 + dt x, walked in rising
// x from where it starts: piecewise linear in x (the power is in torque at a fixed speed), with
// knots where t(x) passes the curve's. The end segments extend beyond the outer knots. (Walked
// on the map's own torque axis, y = t / torque_scale, in the direction the line runs on it.)
class PowerAlong {
 public:
  PowerAlong(const PowerCurve& c, double t0, double dt, double x)
      : axis_(c.axis), row0_(c.row0), row1_(c.row1), n_(c.size), fraction_(c.row_fraction),
        power_per_y_(c.speed_rad_s * c.torque_scale), loss_scale_(c.loss_scale), y0_(t0 / c.torque_scale),
        dy_(dt / c.torque_scale), step_(dy_ < 0.0 ? -1 : 1) {
    // The segment [j, j + 1] holding y(x) (the last knot at or below it, the end segments
    // extended); the knot behind and the knot ahead on the way.
    const double y = y0_ + dy_ * x;
    std::size_t lo = 0, hi = n_ - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (axis_[mid] <= y ? lo : hi) = mid;
    }
    const std::size_t behind = step_ > 0 ? lo : lo + 1;
    ahead_ = step_ > 0 ? lo + 1 : lo;
    ya_ = axis_[behind];
    pa_ = knot_power(behind);
    enter();
  }
  // The x of the next knot on the way (infinity: none ahead).
  double next_knot() const { return next_x_; }
  void pass_knot() {
    ya_ = yb_;
    pa_ = pb_;
    ahead_ += static_cast<std::size_t>(step_);
    enter();
  }
  // The power at x on the present segment (between the knot behind and the one ahead).
  double power(double x) const { return pa_ + slope_ * (y0_ + dy_ * x - ya_); }

 private:
  double knot_power(std::size_t j) const {
    return power_per_y_ * axis_[j] + loss_scale_ * (row0_[j] + fraction_ * (row1_[j] - row0_[j]));
  }
  void enter() {
    yb_ = axis_[ahead_];
    pb_ = knot_power(ahead_);
    slope_ = (pb_ - pa_) / (yb_ - ya_);
    // An end knot is none: the end segment extends beyond it.
    next_x_ = ahead_ - 1 < n_ - 2 && dy_ != 0.0 ? (yb_ - y0_) / dy_ : std::numeric_limits<double>::infinity();
  }
  const double *axis_, *row0_, *row1_;
  std::size_t n_, ahead_ = 0;
  double fraction_, power_per_y_, loss_scale_, y0_, dy_;
  int step_;
  double ya_ = 0.0, pa_ = 0.0, yb_ = 0.0, pb_ = 0.0, slope_ = 0.0, next_x_ = 0.0;
};

// The two machines' electric power with their torques moved together from (g0, m0) by s (dg, dm):
// the least s in [0, 1] at which it reaches `level` (0 if it does at s = 0, 1 if at none),
// solved on the linear piece where it first does.
double scale_to_power(const PowerCurve& generator, double g0, double dg, const PowerCurve& motor, double m0, double dm,
                      double level) {
  PowerAlong pg(generator, g0, dg, 0.0), pm(motor, m0, dm, 0.0);
  double s0 = 0.0, p0 = pg.power(0.0) + pm.power(0.0);
  if (p0 >= level) return 0.0;
  for (;;) {
    const double s1 = std::min({pg.next_knot(), pm.next_knot(), 1.0});
    const double p1 = pg.power(s1) + pm.power(s1);
    if (p1 >= level) return std::clamp(s0 + (level - p0) * (s1 - s0) / (p1 - p0), s0, s1);
    if (s1 >= 1.0) return 1.0;
    if (pg.next_knot() == s1) pg.pass_knot();
    if (pm.next_knot() == s1) pm.pass_knot();
    s0 = s1;
    p0 = p1;
  }
}

}  // namespace

bool generator_drives(const PlantFigures& plant, const ControlCalibration& cal, int e) {
  // With the engine held, the generator's torque reaches the wheels through its planetary set,
  // the engine's member reacting it: it drives where its motoring torque towards the wheels
  // loads the one-way clutch (its share of the engine coordinate's torque <= 0), never where it
  // would turn the engine forward.
  const double b6 = plant.electric[e].per_wheel[generator], a6 = plant.hybrid[e].per_engine[generator];
  return cal.electric.generator_max_torque_nm > 0.0 && std::abs(b6) > 1e-12 && a6 * b6 <= 0.0;
}

double electric_wheel_cap_nm(const PlantFigures& plant, const ControlCalibration& cal, int e) {
  return cal.electric.traction_motor_max_torque_nm * std::abs(plant.electric[e].per_wheel[traction_motor]) +
         (generator_drives(plant, cal, e)
              ? cal.electric.generator_max_torque_nm * std::abs(plant.electric[e].per_wheel[generator])
              : 0.0);
}

double hybrid_wheel_bound_nm(const PlantFigures& plant) {
  const auto& k = plant.hybrid[0];
  if (std::abs(k.per_engine[generator]) < 1e-12) return 0.0;
  // The generator's reaction of the engine's torque on the engine coordinate (steady speed).
  const double per_engine_nm = -k.per_engine[engine] / k.per_engine[generator];
  const double t_engine = std::min(plant.engine_peak_torque_nm, plant.generator_peak_torque_nm / std::abs(per_engine_nm));
  const double engine_path = k.per_wheel[engine] * t_engine + k.per_wheel[generator] * per_engine_nm * t_engine;
  return std::abs(engine_path) + plant.traction_motor_peak_torque_nm * std::abs(k.per_wheel[traction_motor]);
}

TorqueSplit::TorqueSplit(const PlantFigures& plant, const ControlCalibration& cal, const Variogram& variogram,
                         const MachineMaps* maps)
    : plant_(plant), cal_(cal), pi_(cal.engine_speed) {
  // Electric propulsion torque (thesis 4.4.2, fig. 4.7): in electric mode e, the traction-motor
  // torque that gives the wheel torque hybrid mode e (the mode the engine start hands over to)
  // gives at the same pedal and SOC at the pedal's changeover speed, at the steady split the
  // hybrid split holds there: the engine at the variogram's set point with the pedal's torque,
  // the engine coordinate balanced, the machines' shafts taking the SOCogram's battery power
  // less the auxiliaries and their losses, the engine compensating a charging power. The pedal
  // axis holds every breakpoint of the pedal tables that shape it, the SOC axis the SOCogram's.
  const std::vector<double> pedals =
      merged_axis({&cal_.pedal_peak_torque_fraction.x(), &cal_.electric.max_speed_m_s.x(), &cal_.socogram.power_w[0].x(),
                   &cal_.socogram.power_w[1].x(), &cal_.variogram.cruise_pedals},
                  0.0, 1.0);
  const std::vector<double> socs =
      merged_axis({&cal_.socogram.power_w[0].y(), &cal_.socogram.power_w[1].y()}, 0.0, 1.0);
  const double aux = plant_.auxiliary_power_w, cap = cal_.electric.traction_motor_max_torque_nm;
  for (int e = 0; e < 2; ++e) {
    generator_drives_[e] = control::generator_drives(plant_, cal_, e);
    wheel_cap_nm_[e] = control::electric_wheel_cap_nm(plant_, cal_, e);
  }
  auto loss_w = [&](double w6, double t6, double w8, double t8) {
    return maps ? maps->generator_loss_w(w6, t6) + maps->traction_motor_loss_w(w8, t8) : 0.0;
  };
  for (int e = 0; e < 2; ++e) {
    const auto& k = plant_.hybrid[e];
    const double per = plant_.electric[e].per_wheel[traction_motor];
    if (std::abs(per) < 1e-12) throw std::invalid_argument("electric mode without traction-motor drive");
    const double a_e = k.per_engine[engine], a6 = k.per_engine[generator], a8 = k.per_engine[traction_motor];
    std::vector<double> torque;
    torque.reserve(pedals.size() * socs.size());
    for (double p : pedals) {
      const double w = cal_.electric.max_speed_m_s(p) / plant_.wheel_radius_m;
      const double sp = std::max(variogram.engine_speed_rad_s(p, w), plant_.engine_idle_rad_s);
      const double t_full = plant_.engine_full_load_nm(sp);
      const double t_pedal = std::min(cal_.pedal_peak_torque_fraction(p) * plant_.engine_peak_torque_nm, t_full);
      const double w6 = k.speed(generator, w, sp), w8 = k.speed(traction_motor, w, sp);
      const MachineSplit machines(a6, a8, w6, w8);
      // The machines' torques that balance the engine coordinate and put p_mech into their shafts.
      auto split = [&](double t_eng, double p_mech, double& t6, double& t8) {
        machines.solve<MachineSplit::Rounding::division>(-a_e * t_eng, p_mech, t6, t8);
        return loss_w(w6, t6, w8, t8);
      };
      // The neutral split (no battery power): the compensation's reference.
      double t6 = 0.0, t8 = 0.0, loss = 0.0;
      for (int pass = 0; pass < 3; ++pass) loss = split(t_pedal, -aux - loss, t6, t8);
      const double p_mech_neutral = -aux - loss;
      for (double soc : socs) {
        const double p_set = cal_.socogram.power_w[e](p, soc);
        double t_engine = t_pedal, l = loss;
        for (int pass = 0; pass < 3; ++pass) {
          const double p_mech = p_set - aux - l;
          if (p_set < 0.0) t_engine = std::min(t_pedal - (p_mech - p_mech_neutral) / sp, t_full);
          l = split(t_engine, p_mech, t6, t8);
        }
        const double wheel = k.per_wheel[engine] * t_engine + k.per_wheel[generator] * t6 + k.per_wheel[traction_motor] * t8;
        torque.push_back(std::min(std::max(wheel, 0.0), wheel_cap_nm_[e]));
      }
    }
    ev_torque_[e] = numerics::Table2D(pedals, socs, std::move(torque), numerics::Extrapolation::clamp,
                                      "electric propulsion torque");
  }
  // The ECMS' pedal demand (its equivalence factor, not the SOCogram, looks after the battery).
  const double w_match = cal_.electric.match_speed_m_s / plant_.wheel_radius_m;
  for (int e = 0; e < 2; ++e) {
    std::vector<double> torque;
    for (double p : pedals) {
      const double sp = variogram.engine_speed_rad_s(p, w_match);
      const auto& k = plant_.hybrid[(w_match / sp) < plant_.itot_shift_1_2 ? 0 : 1];
      const double t_engine =
          std::min(cal_.pedal_peak_torque_fraction(p) * plant_.engine_peak_torque_nm, plant_.engine_full_load_nm(sp));
      const double t_gen = -k.per_engine[engine] * t_engine / k.per_engine[generator];
      const double wheel = k.per_wheel[engine] * t_engine + k.per_wheel[generator] * t_gen;
      // The motor may turn backwards in an electric mode (mode 2): the sign follows the gearing.
      const double per = plant_.electric[e].per_wheel[traction_motor];
      torque.push_back(per * std::clamp(wheel / per, -cap, cap));
    }
    pedal_demand_[e] = numerics::Table1D(pedals, torque, numerics::Extrapolation::clamp, "ECMS pedal demand");
  }
}

double TorqueSplit::speed_action(TorqueSplitState& state, double sp, double engine_rad_s, bool braking,
                                 double dt_s) const {
  // After firing, until the engine first reaches its set point: the integral would wind up
  // over the run-up's large error and carry the engine far past its set point; the split
  // feeds the engine torque forward, so the proportional action alone brings it there.
  if (state.running_up && (braking || engine_rad_s >= sp)) state.running_up = false;
  return state.running_up ? pi_.step_proportional(state.engine_speed, sp, engine_rad_s)
                          : pi_.step(state.engine_speed, sp, engine_rad_s, dt_s);
}

SplitTorques TorqueSplit::hybrid(TorqueSplitState& state, const MachineMaps& maps, const SplitInputs& in, int tmode,
                                 double sp, double t_pedal, double t_full, double p_set, double dt_s) const {
  SplitTorques out;
  const TorqueSplitState::SplitMemory split_memory = state.memory;
  const double v = in.speed_m_s, w = in.wheel_rad_s;
  const bool braking = in.brake.braking, regen_possible = in.brake.regen_possible;
  const double brake_demand_nm = in.brake.wheel_torque_nm;
  const double gen_min = in.limits.generator_min_nm, gen_max = in.limits.generator_max_nm;
  const double tm_min = in.limits.traction_motor_min_nm, tm_max = in.limits.traction_motor_max_nm;
  const double aux = in.auxiliary_power_w;
  const double w_engine = std::max(in.engine_rad_s, plant_.engine_idle_rad_s);
  const auto& k = plant_.hybrid[tmode];
  const double u = speed_action(state, sp, in.engine_rad_s, braking, dt_s);
  const bool running_up = state.running_up;
  const double a6 = k.per_engine[generator], a8 = k.per_engine[traction_motor];
  const double w6 = in.generator_rad_s, w8 = in.traction_motor_rad_s;
  // Generator and motor torques that give the engine coordinate u and put p_mech into
  // the machines' shafts, for a given engine torque; returns the machines' losses (when
  // asked: the last call's torques are the answer, its losses would be thrown away).
  double t_g = 0.0, t_m = 0.0;
  const int e_mode = std::min(tmode, 1);
  const double fade = std::max(0.0, 1.0 - v / cal_.electric.match_speed_m_s);
  const double ceiling_fade = 1.0 - v / cal_.electric.ceiling_speed_m_s;
  const bool has_ceiling = ceiling_fade > 0.0 && !in.max_performance;
  // The electric take-off's wheel torque for this pedal, which the floor, the ceiling and the
  // run-up's floor below are made of (looked up once, where one of them applies), within the
  // motor's cap: in hybrid drive the generator holds the engine speed, so the motor alone gives
  // them.
  const double motor_wheel_cap = cal_.electric.traction_motor_max_torque_nm *
                                 std::abs(plant_.electric[e_mode].per_wheel[traction_motor]);
  const double q_electric =
      fade > 0.0 || has_ceiling || (running_up && tmode < 2)
          ? std::min(electric_wheel_torque_nm(e_mode, in.pedal, in.soc, state.ev_torque_hints[e_mode]), motor_wheel_cap)
          : 0.0;
  double q_floor = fade > 0.0 ? fade * q_electric : 0.0;
  // Near standstill the battery's set point, met through a motor that barely turns, asks it
  // for the power divided by its speed: the wheel torque would follow every change of the
  // engine's speed loop and of the machines' losses with that gain (step by step between the
  // motor's limits, 6 kN apart, in hybrid mode 1 at 1 ... 4 km/h). There the wheels get at
  // most the electric take-off's torque for this pedal, divided by the fade to the ceiling
  // speed (no ceiling from it on), and the battery takes the difference; full pedal keeps the
  // hybrid's whole traction.
  const double q_ceiling = has_ceiling ? q_electric / ceiling_fade : std::numeric_limits<double>::infinity();
  // The traction felt is the machines' and the engine's wheel torque less the reaction of the
  // engine's acceleration through the coupled inertia: the floor holds for the felt traction
  // too. The speed loop brings the engine back from below its set point (in mode 2 at 0.37
  // damping the engine undershot a lifted pedal's set point by 290 rpm at 47 km/h), and its
  // acceleration took -0.3 kN from the wheels under the pedal; the battery gives it instead.
  q_floor = std::max(q_floor, q_floor + plant_.free_engine_inertia[tmode].wheel_reaction_nm(
                                            u, in.acceleration_m_s2 / plant_.wheel_radius_m));
  if (running_up && tmode < 2) {
    // The engine's run-up would take its kinetic energy from the wheels (the battery's set
    // point holds the machines' power): the traction stays at least the electric drive's for
    // this pedal, with the reaction of the engine's acceleration through the coupled inertia
    // (as while cranking), the battery giving the difference.
    const double q_run_up = q_electric +
                            plant_.free_engine_inertia[tmode].wheel_reaction_nm(u, in.acceleration_m_s2 / plant_.wheel_radius_m);
    q_floor = std::max(q_floor, q_run_up);
  }
  // The split's invariants, out of its passes.
  const double a_engine = k.per_engine[engine];
  const double b_engine = k.per_wheel[engine], b6 = k.per_wheel[generator], b8 = k.per_wheel[traction_motor];
  const MachineSplit machines(a6, a8, w6, w8);
  const bool floor_applies = !braking && std::abs(b8) > 1e-9;
  // Braking below the regenerative speed the machines brake nothing: rolling near standstill
  // their wheel torque is held between none and the ceiling too (the set point through the
  // slow motor gave -5 kN for a step as the driver touched the brake at 1 km/h). At rest the
  // friction brakes hold the car and the motor, not turning, takes no power.
  const bool band_applies =
      floor_applies || (!regen_possible && v > 0.0 && ceiling_fade > 0.0 && std::abs(b8) > 1e-9);
  const double inv_a6 = 1.0 / a6, inv_a8 = 1.0 / a8, inv_b8 = 1.0 / b8;  // used only where finite
  const double pair_det = a6 * b8 - a8 * b6;  // the pair's determinant on (engine, wheels)
  const bool regular_pair = std::abs(pair_det) > 1e-9;
  const double inv_pair_det = regular_pair ? 1.0 / pair_det : 0.0;
  auto split = [&](double t_eng, double p_mech) __attribute__((always_inline)) {
    const double rhs = u - a_engine * t_eng;
    machines.solve<MachineSplit::Rounding::reciprocal>(rhs, p_mech, t_g, t_m);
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
    // for this pedal, fading out by the match speed, and never a braking torque; and at
    // most the ceiling above.
    const double q_wheels = b_engine * t_eng + b6 * t_g + b8 * t_m;
    const double q_low = floor_applies ? q_floor : 0.0;
    const double q_bound = q_wheels < q_low ? q_low : std::min(q_wheels, q_ceiling);
    if (band_applies && q_bound != q_wheels) {
      const double t_g0 = t_g, t_m0 = t_m;
      if (std::abs(a8) > 1e-9 && regular_pair) {
        // Both machines act on both coordinates (mode 2): the pair that gives the engine
        // coordinate rhs and the wheels the floor together.
        const double q_machines = q_bound - b_engine * t_eng;
        t_m = std::clamp((a6 * q_machines - b6 * rhs) * inv_pair_det, tm_min, tm_max);
      } else {
        t_m = std::clamp(t_m + (q_bound - q_wheels) * inv_b8, tm_min, tm_max);
      }
      if (std::abs(a6) > 1e-9) t_g = std::clamp((rhs - a8 * t_m) * inv_a6, gen_min, gen_max);
      // The floor only as far as the battery's discharge bound delivers it: beyond it the
      // machines would not get their power (the motor cut first), and in mode 2, where the
      // motor acts on the engine coordinate too, the engine speed control would lose its
      // torque. Speed control has priority: the torques move from the unfloored split towards
      // the floor's (both give the engine coordinate rhs) as far as the bound allows.
      const double bound_w = in.battery_max_discharge_w - aux;
      if (q_bound > q_wheels &&
          maps.generator_electric_power_w(w6, t_g) + maps.traction_motor_electric_power_w(w8, t_m) > bound_w) {
        const double scale = scale_to_power(maps.generator_power_curve(w6), t_g0, t_g - t_g0,
                                            maps.traction_motor_power_curve(w8), t_m0, t_m - t_m0, bound_w);
        t_g = t_g0 + scale * (t_g - t_g0);
        t_m = t_m0 + scale * (t_m - t_m0);
      }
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
  // the same point (kept in the run's machine lookup memory).
  const bool warm = split_memory.valid && split_memory.transmission_mode == tmode && split_memory.adjust == adjust &&
                    split_memory.compensate == compensate;
  // The neutral split gives the torques (no adjustment), the compensation's reference, or
  // the first passes' start; warm, adjusting and not compensating, none of them is used.
  double loss = split_memory.neutral_loss_w;
  if (!(warm && adjust && !compensate)) {
    if (!warm) loss = split(t_pedal, -aux);
    loss = split(t_pedal, -aux - loss);
  }
  const double neutral_loss = loss;
  const double p_mech_neutral = -aux - loss;
  double t_engine = t_pedal;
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
  state.memory = {true, tmode, adjust, compensate, neutral_loss, loss};
  out.engine_nm = t_engine;
  out.compensation_nm = t_engine - t_pedal;
  out.generator_nm = t_g;
  out.traction_motor_nm = t_m;
  const double achieved =
      k.per_engine[engine] * t_engine + k.per_engine[generator] * t_g + k.per_engine[traction_motor] * t_m;
  if (std::abs(achieved - u) > 1e-6) pi_.saturated(state.engine_speed, achieved);
  if (braking) {
    // Wheel torque of the machines (the engine gives none while braking), by virtual power.
    const double q_wheels = k.per_wheel[engine] * t_engine + k.per_wheel[generator] * t_g + k.per_wheel[traction_motor] * t_m;
    out.regen_wheel_nm = std::max(0.0, -q_wheels);
  }
  return out;
}

SplitTorques TorqueSplit::lockup(TorqueSplitState& state, const MachineMaps& maps, const SplitInputs& in,
                                 double t_pedal, double t_full, double p_set) const {
  SplitTorques out;
  state.memory.valid = false;
  const double aux = in.auxiliary_power_w;
  const double w_engine = std::max(in.engine_rad_s, plant_.engine_idle_rad_s);
  const double tm_standby = maps.traction_motor_electric_power_w(0.0, 0.0);
  double t_gen = maps.generator_torque_for_power_nm(in.generator_rad_s, p_set - tm_standby - aux);
  t_gen = std::clamp(t_gen, in.limits.generator_min_nm, in.limits.generator_max_nm);
  double t_engine = t_pedal;
  // Torque compensation while charging: the engine supplies the generator's torque.
  if (!in.brake.regen_possible && p_set < 0.0) t_engine = std::min(t_pedal - in.generator_rad_s * t_gen / w_engine, t_full);
  out.engine_nm = t_engine;
  out.compensation_nm = t_engine - t_pedal;
  out.generator_nm = t_gen;
  out.traction_motor_nm = 0.0;
  return out;
}

SplitTorques TorqueSplit::overlap(const SplitTorques& offgoing, int offgoing_mode, const SplitTorques& oncoming,
                                  int oncoming_mode, double blend, bool ends, bool braking, const SplitInputs& in) const {
  SplitTorques out;
  const auto& k = plant_.overlap_1_2;
  const double f = std::clamp(blend, 0.0, 1.0);
  auto ramp = [f](double from, double to) { return from + f * (to - from); };
  const double a_wheels = in.acceleration_m_s2 / plant_.wheel_radius_m;
  const double r = 1.0 / plant_.itot_shift_1_2;  // w_engine / w_wheels in the overlap
  // The generalized torque on the overlap's one coordinate (the wheels') that accelerates the
  // car as split `t` does in hybrid mode `m`: there the wheels feel their torque less the
  // reaction of the engine's acceleration through the coupled inertia (ReducedInertia); in the
  // overlap the engine moves with the wheels, its inertia and the coupling's reduced onto them.
  auto overlap_wheel_nm = [&](int m, const SplitTorques& t) {
    const auto& km = plant_.hybrid[m];
    const auto& inertia = plant_.free_engine_inertia[m];
    const double q_wheels = km.per_wheel[engine] * t.engine_nm + km.per_wheel[generator] * t.generator_nm +
                            km.per_wheel[traction_motor] * t.traction_motor_nm;
    const double q_engine = km.per_engine[engine] * t.engine_nm + km.per_engine[generator] * t.generator_nm +
                            km.per_engine[traction_motor] * t.traction_motor_nm;
    return q_wheels - inertia.wheel_reaction_nm(q_engine, a_wheels) +
           (2.0 * r * inertia.coupling_kgm2 + r * r * inertia.engine_kgm2) * a_wheels;
  };
  out.engine_nm = ramp(offgoing.engine_nm, oncoming.engine_nm);
  out.compensation_nm = ramp(offgoing.compensation_nm, oncoming.compensation_nm);
  out.traction_motor_nm = ramp(offgoing.traction_motor_nm, oncoming.traction_motor_nm);
  const double b8 = k.per_wheel[traction_motor];
  if (std::abs(b8) > 1e-9) {
    // The traction motor, the one machine that turns, gives what the engine leaves of it.
    const double q = ramp(overlap_wheel_nm(offgoing_mode, offgoing), overlap_wheel_nm(oncoming_mode, oncoming));
    out.traction_motor_nm = std::clamp((q - k.per_wheel[engine] * out.engine_nm) / b8, in.limits.traction_motor_min_nm,
                                       in.limits.traction_motor_max_nm);
  }
  out.generator_nm = !ends ? 0.0 : f >= 1.0 ? oncoming.generator_nm : offgoing.generator_nm;
  if (braking)
    out.regen_wheel_nm = std::max(0.0, -(k.per_wheel[engine] * out.engine_nm + k.per_wheel[traction_motor] * out.traction_motor_nm));
  return out;
}

double TorqueSplit::overlap_reaction_nm(int mode, double t_engine, double t_tm,
                                        const MachineMaps::TorqueLimits& limits) const {
  const auto& k = plant_.hybrid[mode];
  const double a6 = k.per_engine[generator];
  if (std::abs(a6) < 1e-12) return 0.0;
  const double t_gen = -(k.per_engine[engine] * t_engine + k.per_engine[traction_motor] * t_tm) / a6;
  return std::clamp(t_gen, limits.generator_min_nm, limits.generator_max_nm);
}

SplitTorques TorqueSplit::electric(TorqueSplitState& state, const MachineMaps& maps, const SplitInputs& in, int e,
                                   EngineState engine_state, bool engaging, double drive_wheel_nm, double regen_line_w,
                                   double battery_max_discharge_w, double dt_s) const {
  SplitTorques out;
  state.memory.valid = false;
  const bool braking = in.brake.braking;
  const double gen_min = in.limits.generator_min_nm, gen_max = in.limits.generator_max_nm;
  const double tm_min = in.limits.traction_motor_min_nm, tm_max = in.limits.traction_motor_max_nm;
  double t_gen = 0.0, t_tm = 0.0;
  const double q_drive = braking ? 0.0 : drive_wheel_nm;
  if (engaging) {
  } else if (engine_state == EngineState::off) {
    if (!braking) electric_drive(maps, in, e, q_drive, battery_max_discharge_w, t_gen, t_tm);
  } else if (engine_state == EngineState::cranking || engine_state == EngineState::stopping) {
    // The generator spins the engine up (or lets it down) while the pair keeps the traction
    // of electric drive: Q_engine = u from the PI (below the stop speed none: the engine comes
    // to rest on its own friction and the one-way clutch catches it), and Q_wheels the
    // electric drive torque plus the reaction of the engine's acceleration through the
    // coupled inertia, so that the wheels accelerate as in electric drive alone (the
    // traction the driver feels does not surge). While the driver brakes during the stop,
    // the pair also brakes the wheels regeneratively, within the regenerative line. When
    // the machines saturate, the engine start (or stop) keeps priority and the traction
    // dips (thesis 5.1.1).
    const bool stopping = engine_state == EngineState::stopping;
    const bool speed_loop = !stopping || in.engine_rad_s >= cal_.start.stop_below_rad_s;
    const auto& k = plant_.hybrid[e];
    const auto& inertia = plant_.free_engine_inertia[e];
    double u = 0.0;
    if (speed_loop) {
      const double target = stopping ? 0.0 : cal_.start.crank_target_rad_s;
      out.set_point_rad_s = target;
      u = pi_.step(state.engine_speed, target, in.engine_rad_s, dt_s);
    }
    // The engine's acceleration these torques give (with the wheels accelerating as they
    // do), from the engine coordinate's equation of motion: the machines' u and the unfuelled
    // engine's closed-throttle torque; held at rest by the one-way clutch, none backwards.
    const bool coupled = inertia.known();
    const double a_wheels = coupled ? in.acceleration_m_s2 / plant_.wheel_radius_m : 0.0;
    const double t_motoring =
        coupled ? k.per_engine[engine] * std::min(0.0, plant_.engine_motoring_nm(std::max(0.0, in.engine_rad_s))) : 0.0;
    auto coupling_nm = [&](double q_engine) {
      if (!coupled) return 0.0;
      double a_engine = inertia.engine_acceleration(q_engine + t_motoring, a_wheels);
      if (in.engine_rad_s <= 0.0) a_engine = std::max(a_engine, 0.0);
      return inertia.coupling_kgm2 * a_engine;
    };
    const double a6 = k.per_engine[generator], a8 = k.per_engine[traction_motor];
    const double b6 = k.per_wheel[generator], b8 = k.per_wheel[traction_motor];
    const double det = a6 * b8 - a8 * b6;
    const double u_pi = u;
    if (stopping && speed_loop && !braking) {
      // Under the pedal the let-down gives way to the traction: the engine coordinate gets at
      // most the torque with which both machines stay within their limits, and their power
      // within the battery's charge limit, while the wheels keep the electric drive's torque
      // (with the coupling term; all linear in it). A stop asked for at speed (the SOC margin
      // reached while the driver accelerates in hybrid mode 1 at 1 460 rpm) otherwise charged
      // 46 kW from the engine's let-down, beyond the battery's limit, whose cut at the slow
      // motor gave -3.7 kN under the pedal.
      auto machines = [&](double q_engine, double& t6u, double& t8u) {
        const double q = q_drive + coupling_nm(q_engine);
        t6u = (q_engine * b8 - a8 * q) / det;
        t8u = (a6 * q - b6 * q_engine) / det;
      };
      double g0 = 0.0, m0 = 0.0, g1 = 0.0, m1 = 0.0;
      machines(0.0, g0, m0);
      machines(1.0, g1, m1);
      double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
      auto within = [&](double f0, double f1, double f_min, double f_max) {
        const double slope = f1 - f0;
        if (std::abs(slope) < 1e-12) return;
        double x = (f_min - f0) / slope, y = (f_max - f0) / slope;
        if (x > y) std::swap(x, y);
        lo = std::max(lo, x);
        hi = std::min(hi, y);
      };
      within(g0, g1, gen_min, gen_max);
      within(m0, m1, tm_min, tm_max);
      // The shafts' power without the machines' losses (which charge less): a bound on the safe side.
      const double w6 = in.generator_rad_s, w8 = in.traction_motor_rad_s;
      within(g0 * w6 + m0 * w8, g1 * w6 + m1 * w8, in.battery_max_charge_w - in.auxiliary_power_w,
             std::numeric_limits<double>::infinity());
      if (lo <= hi && u < lo) u = std::min(lo, 0.0);
    }
    const double q_base = q_drive + coupling_nm(u);
    double t6 = (u * b8 - a8 * q_base) / det, t8 = (a6 * q_base - b6 * u) / det;
    double q_wheels = q_base;
    if (stopping && in.brake.regen_possible && in.wheel_rad_s > 0.0) {
      // Regenerative braking: at most what the driver's brake asks, and no more electric
      // power than the regenerative line allows (by virtual power the machines' shaft power is
      // Q_wheels w_wheels + Q_engine w_engine: the engine's let-down charges too).
      const double p_floor = regen_line_w - in.auxiliary_power_w;
      const double q_line = (p_floor - u * in.engine_rad_s) / in.wheel_rad_s - q_base;
      double q_regen = std::max(-in.brake.wheel_torque_nm, std::min(0.0, q_line));
      // Within the machines' limits, taken from the braking share (the let-down keeps them).
      const double d6 = -a8 * q_regen / det, d8 = a6 * q_regen / det;
      const double scale = within_limits(within_limits(1.0, t6, d6, gen_min, gen_max), t8, d8, tm_min, tm_max);
      q_regen *= scale;
      t6 += scale * d6;
      t8 += scale * d8;
      q_wheels += q_regen;
      out.regen_wheel_nm = -q_regen;
      out.battery_power_set_w = regen_line_w;
    }
    if (t6 < gen_min || t6 > gen_max) {
      t6 = std::clamp(t6, gen_min, gen_max);
      if (std::abs(a8) > 1e-9) t8 = (u - a6 * t6) / a8;
      else if (std::abs(b8) > 1e-9) t8 = (q_wheels - b6 * t6) / b8;
    }
    t8 = std::clamp(t8, tm_min, tm_max);
    if (!stopping) {
      // The battery's discharge bound while cranking: the start keeps priority (as at the
      // machines' limits), so the traction dips. The pair moves from the one that gives the
      // engine coordinate u and the wheels only the coupling term towards the one above (both
      // give the engine coordinate u) as far as the bound allows; the motor's cut below would
      // also take its torque off the engine coordinate (in mode 2) and stall the crank.
      const double bound_w = battery_max_discharge_w - in.auxiliary_power_w;
      if (maps.generator_electric_power_w(in.generator_rad_s, t6) +
              maps.traction_motor_electric_power_w(in.traction_motor_rad_s, t8) >
          bound_w) {
        const double q0 = coupling_nm(u);
        const double g0 = (u * b8 - a8 * q0) / det, m0 = (a6 * q0 - b6 * u) / det;
        if (g0 >= gen_min && g0 <= gen_max && m0 >= tm_min && m0 <= tm_max) {
          const double s = (1.0 - 1e-12) * scale_to_power(maps.generator_power_curve(in.generator_rad_s), g0, t6 - g0,
                                                          maps.traction_motor_power_curve(in.traction_motor_rad_s), m0,
                                                          t8 - m0, bound_w);
          t6 = g0 + s * (t6 - g0);
          t8 = m0 + s * (t8 - m0);
        }
      }
    }
    t_gen = t6;
    t_tm = t8;
    const double achieved = a6 * t_gen + a8 * t_tm;
    if (speed_loop && std::abs(achieved - u_pi) > 1e-6) pi_.saturated(state.engine_speed, achieved);
  }
  if (in.brake.regen_possible && engine_state == EngineState::off) {
    // Regenerative braking with the engine at rest: the generator and the motor share the
    // braking torque so that the engine coordinate feels none (Q_engine = 0) and the
    // one-way clutch stays engaged (in mode 2 the motor alone would spin the engine up).
    const auto& k = plant_.hybrid[e];
    const double a6 = k.per_engine[generator], a8 = k.per_engine[traction_motor];
    const double b6 = k.per_wheel[generator], b8 = k.per_wheel[traction_motor];
    const double det = a6 * b8 - a8 * b6;
    if (std::abs(det) > 1e-9) {
      const double q = -in.brake.wheel_torque_nm;
      const double qe = -1.0;  // a little holding torque, so that the one-way clutch stays engaged
      double t6 = (qe * b8 - a8 * q) / det, t8 = (a6 * q - b6 * qe) / det;
      // Bounded by the regen line's power and by the machines' limits (same scale on both).
      const double p_floor = regen_line_w - in.auxiliary_power_w;
      const double p_mech = t6 * in.generator_rad_s + t8 * in.traction_motor_rad_s;
      double scale = p_mech < p_floor && p_mech < 0.0 ? p_floor / p_mech : 1.0;
      scale = within_limits(within_limits(scale, 0.0, t6, gen_min, gen_max), 0.0, t8, tm_min, tm_max);
      scale = std::clamp(scale, 0.0, 1.0);
      t_gen = t6 * scale;
      t_tm = t8 * scale;
      out.regen_wheel_nm = in.brake.wheel_torque_nm * scale;
    }
    out.battery_power_set_w = regen_line_w;
  }
  // The battery's limits bound the motor's share of the bus.
  const double gen_power_now = maps.generator_electric_power_w(in.generator_rad_s, t_gen);
  const double p_max = battery_max_discharge_w - gen_power_now - in.auxiliary_power_w;
  // (The inverse only when the bound bites: it is the costly part of this branch.)
  if (maps.traction_motor_electric_power_w(in.traction_motor_rad_s, t_tm) > p_max)
    t_tm = maps.traction_motor_torque_for_power_nm(in.traction_motor_rad_s, p_max);
  t_tm = std::clamp(t_tm, tm_min, tm_max);
  // (Recorded at full pedal only, the one pedal at which the supervisor reads them.)
  state.electric_wheel_nm = 0.0;
  state.electric_short = false;
  if (in.pedal >= 0.999 && !engaging && engine_state == EngineState::off && !braking) {
    const auto& kw = plant_.electric[e].per_wheel;
    state.electric_wheel_nm = kw[generator] * t_gen + kw[traction_motor] * t_tm;
    state.electric_short = state.electric_wheel_nm < q_drive - 1e-6 * std::abs(q_drive);
  }
  out.generator_nm = t_gen;
  out.traction_motor_nm = t_tm;
  return out;
}

void TorqueSplit::electric_drive(const MachineMaps& maps, const SplitInputs& in, int e, double q, double battery_max_discharge_w,
                                 double& t6, double& t8) const {
  // Electric drive with the engine held (thesis 4.4.2, fig. 4.7: both machines drive): the
  // wheel torque q shared as x (generator) + (q - x) (motor), each machine motoring towards the
  // wheels only (no power circulating between them), within its torque limits at its speed and
  // its calibrated cap, and the one-way clutch's reaction never negative (the machines' torque on
  // the engine coordinate, Q_engine = a6 t6 + a8 t8 <= 0, less the wheels' reaction where that
  // would turn it forward (below): the engine is not turned forward); the
  // share is the one of least electric power from the machines' maps at their speeds; both are
  // then scaled down together to the battery's discharge power less the auxiliaries.
  const double b6 = plant_.electric[e].per_wheel[generator], b8 = plant_.electric[e].per_wheel[traction_motor];
  t6 = 0.0;
  t8 = q / b8;
  if (!generator_drives_[e] || q <= 0.0) return;  // the motor alone, as limited by electric()
  const double a6 = plant_.hybrid[e].per_engine[generator], a8 = plant_.hybrid[e].per_engine[traction_motor];
  const double cap6 = cal_.electric.generator_max_torque_nm, cap8 = cal_.electric.traction_motor_max_torque_nm;
  // The largest wheel torque a machine gives motoring towards the wheels.
  auto reach = [](double b, double lo, double hi, double cap) {
    return b > 0.0 ? b * std::max(0.0, std::min(hi, cap)) : b * std::min(0.0, std::max(lo, -cap));
  };
  const double x6_max = reach(b6, in.limits.generator_min_nm, in.limits.generator_max_nm, cap6);
  const double x8_max = reach(b8, in.limits.traction_motor_min_nm, in.limits.traction_motor_max_nm, cap8);
  // The machines' torque on the engine coordinate per unit of their wheel torque: c6 <= 0 (the
  // generator drives only so); a motor with c8 > 0 needs the generator's share to hold it.
  const double c6 = a6 / b6, c8 = a8 / b8;
  // The one-way clutch holds the engine only against a backward torque: the wheels' acceleration
  // reacts on the engine coordinate through the coupled inertia (plant.h ReducedInertia), and
  // where that turns the engine forward the machines' torque on it must take it back, or the
  // engine creeps forward (by steps: the share then jumps to the generator's end and back, step by
  // step). Q_engine <= q_hold.
  const auto& inertia = plant_.free_engine_inertia[e];
  const double q_hold =
      inertia.known() ? std::min(0.0, inertia.coupling_kgm2 * in.acceleration_m_s2 / plant_.wheel_radius_m) : 0.0;
  const double q_max = x6_max + (c8 > 0.0 ? std::clamp((q_hold - c6 * x6_max) / c8, 0.0, x8_max) : x8_max);
  q = std::min(q, q_max);
  double x_lo = std::max(0.0, q - x8_max), x_hi = std::min(q, x6_max);
  if (c8 - c6 > 0.0) x_lo = std::max(x_lo, (c8 * q - q_hold) / (c8 - c6));
  x_lo = std::min(x_lo, x_hi);
  // The electric power is piecewise linear in x (each machine's is in its torque at its speed,
  // its torque linear in x), so its least value on [x_lo, x_hi] lies at an end or at a knot of
  // either machine's map: all of them are compared (the maps are not convex in torque: the
  // least power need not be where the machines' marginal powers meet).
  const PowerCurve gen = maps.generator_power_curve(in.generator_rad_s);
  const PowerCurve motor = maps.traction_motor_power_curve(in.traction_motor_rad_s);
  PowerAlong p6(gen, 0.0, 1.0 / b6, x_lo), p8(motor, q / b8, -1.0 / b8, x_lo);
  double x = x_lo, least = p6.power(x_lo) + p8.power(x_lo);
  for (;;) {
    const double knot = std::min(p6.next_knot(), p8.next_knot());
    if (!(knot < x_hi)) break;
    if (p6.next_knot() == knot) p6.pass_knot();
    if (p8.next_knot() == knot) p8.pass_knot();
    const double xk = std::max(knot, x_lo), p = p6.power(xk) + p8.power(xk);
    if (p < least) {
      least = p;
      x = xk;
    }
  }
  if (const double p = p6.power(x_hi) + p8.power(x_hi); p < least) {
    least = p;
    x = x_hi;
  }
  t6 = x / b6;
  t8 = (q - x) / b8;
  // The battery's discharge power: both torques scaled by one factor, where the power (again
  // piecewise linear in it) first reaches the bound, a rounding's worth inside it (beyond it,
  // electric() would cut the motor by the map's inverse).
  const double p_max = battery_max_discharge_w - in.auxiliary_power_w;
  if (least > p_max) {
    const double scale = (1.0 - 1e-12) * scale_to_power(gen, 0.0, t6, motor, 0.0, t8, p_max);
    t6 *= scale;
    t8 *= scale;
  }
}

}  // namespace hevsim::control
