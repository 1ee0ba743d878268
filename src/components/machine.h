#pragma once
// Electric machine with its inverter (used as generator PG and traction motor TM).
//
// Inputs per step: shaft speed w [rad/s] (either sign), torque request T_req [N m].
// Outputs: MachineOutput (torque, mechanical and DC electric power, loss, limited flag).
// State: none; a run keeps its lookup memory (Machine::Lookup) with its run state.
//
// Sign convention: mechanical power out of the machine into the shaft P_m = w * T; at w > 0
// positive torque is motoring, negative generating. P_e (DC power drawn) > 0 when motoring.
//
// Losses come from a normalized measured map (ADVISOR practice) of DC input power P_map over
// (w_map >= 0, T_map), turned into a loss map L_map = P_map - w_map T_map when loading (the loss
// is smooth and defined at zero torque and zero speed, where an efficiency map is not), and
// scaled in speed by k_w and torque by k_T:
//   loss(w, T) = L_map(|w| / k_w, sign(w) T / k_T) * k_w * k_T,   sign(0) = +1,
//   P_e = w T + loss(w, T).
// Outside the map the loss extrapolates linearly.
//
// Limits (constant torque, then constant power):
//   T_max(w) = min(T_peak, P_peak / |w|),  T_min(w) = -T_max(w);
//   continuous: the same curve scaled by P_cont / P_peak (torque and power).
// With limits_lifted the torque is not limited (dimensioning runs; the losses extrapolate).
//
// evaluate() and the inverse neither allocate nor do I/O.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "numerics/table.h"

namespace hevsim::components {

struct MachineParams {
  std::string name;
  numerics::Table2D map_loss_w;  // L_map over (map speed rad/s, map torque N m), linear extrapolation
  double speed_scale = 1;        // k_w = max speed / map max speed
  double torque_scale = 1;       // k_T = peak torque / map peak torque
  double peak_torque_nm = 0;
  double peak_power_w = 0;
  double continuous_power_w = 0;
  double max_speed_rad_s = 0;
  double inertia_kg_m2 = 0;
  bool limits_lifted = false;
};

struct MachineOutput {
  double torque_nm = 0;
  double mechanical_power_w = 0;  // w * T
  double electric_power_w = 0;    // DC, > 0 drawn (motoring)
  double loss_w = 0;
  bool limited = false;  // the request was outside the peak limits
};

class Machine {
 public:
  explicit Machine(MachineParams params);

  const MachineParams& params() const { return p_; }
  bool limits_lifted() const { return limits_lifted_; }
  void set_limits_lifted(bool lifted) { limits_lifted_ = lifted; }

  // > 0 (infinite when limits are lifted)
  double max_torque_nm(double speed_rad_s) const {
    if (limits_lifted_) return std::numeric_limits<double>::infinity();
    return limit_curve(p_.peak_torque_nm, p_.peak_power_w, speed_rad_s);
  }
  double min_torque_nm(double speed_rad_s) const { return -max_torque_nm(speed_rad_s); }  // < 0
  double max_continuous_torque_nm(double speed_rad_s) const;
  double min_continuous_torque_nm(double speed_rad_s) const;

  // The loss map read at one speed, for several torques (the control's torque split iterates
  // at the measured speeds): the map's speed segment found once.
  struct AtSpeed {
    double speed_rad_s;
    numerics::Table2D::Row map_row;
  };

  // A run's memory of its lookups (run state, owned by the simulation): the loss at the last
  // speed and torque asked for (the control unit and the plant ask for the same point in the same
  // step), the map row at the last speed and the map's segments found last. The same numbers as
  // without it; the calls without a lookup use a fresh one and are safe to share between threads.
  struct Lookup {
    double speed_rad_s = std::nan(""), torque_nm = std::nan(""), loss_w = 0.0;
    AtSpeed row{std::nan(""), {0, 0.0}};
    numerics::SegmentHint speed_hint, torque_hint;
  };

  double loss_w(double speed_rad_s, double torque_nm, Lookup& memo) const {
    if (torque_nm == memo.torque_nm && speed_rad_s == memo.speed_rad_s) return memo.loss_w;
    return remember_loss(row_at(speed_rad_s, memo), torque_nm, memo);
  }
  double loss_w(double speed_rad_s, double torque_nm) const {
    Lookup memo;
    return loss_w(speed_rad_s, torque_nm, memo);
  }
  double electric_power_w(double speed_rad_s, double torque_nm, Lookup& memo) const {
    return speed_rad_s * torque_nm + loss_w(speed_rad_s, torque_nm, memo);
  }
  double electric_power_w(double speed_rad_s, double torque_nm) const {
    Lookup memo;
    return electric_power_w(speed_rad_s, torque_nm, memo);
  }
  // Machine loss per map loss (k_w k_T).
  double loss_scale() const { return loss_scale_; }
  AtSpeed at_speed(double speed_rad_s, Lookup& memo) const {
    return {speed_rad_s, p_.map_loss_w.row(std::abs(speed_rad_s) * inv_speed_scale_, memo.speed_hint)};
  }
  // The map row at this speed, kept in the run's memory for the step's other lookups at the same
  // speed (the same row as a fresh search).
  const AtSpeed& row_at(double speed_rad_s, Lookup& memo) const {
    if (!(speed_rad_s == memo.row.speed_rad_s)) memo.row = at_speed(speed_rad_s, memo);
    return memo.row;
  }
  double loss_w(const AtSpeed& at, double torque_nm, Lookup& memo) const {
    if (torque_nm == memo.torque_nm && at.speed_rad_s == memo.speed_rad_s) return memo.loss_w;
    return remember_loss(at, torque_nm, memo);
  }
  double electric_power_w(const AtSpeed& at, double torque_nm, Lookup& memo) const {
    return at.speed_rad_s * torque_nm + loss_w(at, torque_nm, memo);
  }
  MachineOutput evaluate(double speed_rad_s, double torque_request_nm, Lookup& memo) const {
    MachineOutput out;
    const double t_max = max_torque_nm(speed_rad_s);
    out.torque_nm = std::clamp(torque_request_nm, -t_max, t_max);
    out.limited = out.torque_nm != torque_request_nm;
    out.mechanical_power_w = speed_rad_s * out.torque_nm;
    out.loss_w = loss_w(speed_rad_s, out.torque_nm, memo);
    out.electric_power_w = out.mechanical_power_w + out.loss_w;
    return out;
  }
  MachineOutput evaluate(double speed_rad_s, double torque_request_nm) const {
    Lookup memo;
    return evaluate(speed_rad_s, torque_request_nm, memo);
  }

  // Torque (within the limits) whose DC power equals electric_power_w. P_e(T) rises with T for
  // w > 0 (falls for w < 0) wherever |w| exceeds the slope of the loss in torque, i.e. above a
  // few hundred rpm of the map; below that (generating near standstill draws power) the result
  // is a root or the nearest limit, not necessarily unique. At a fixed speed P_e is piecewise
  // linear in T (bilinear map), so a single root is found exactly on its linear piece; several
  // (near standstill) are left to a bisection. Out of reach: the nearest limit. At w = 0 no
  // torque converts power: returns 0.
  double torque_for_electric_power_nm(double speed_rad_s, double electric_power_w, Lookup& memo) const;
  double torque_for_electric_power_nm(double speed_rad_s, double electric_power_w) const {
    Lookup memo;
    return torque_for_electric_power_nm(speed_rad_s, electric_power_w, memo);
  }

 private:
  // Constant torque, then constant power.
  static double limit_curve(double torque_nm, double power_w, double speed_rad_s) {
    const double w = std::abs(speed_rad_s);
    return w * torque_nm > power_w ? power_w / w : torque_nm;
  }
  MachineParams p_;
  bool limits_lifted_;
  // The map's scaling, as factors: loss_w() runs several times a step.
  double inv_speed_scale_ = 1, inv_torque_scale_ = 1, loss_scale_ = 1;
  std::vector<double> row_max_loss_slope_;  // per map speed row: max |dL/dT| (map units)
  double remember_loss(const AtSpeed& at, double torque_nm, Lookup& memo) const {
    const double sign = at.speed_rad_s < 0 ? -1.0 : 1.0;
    memo.speed_rad_s = at.speed_rad_s;
    memo.torque_nm = torque_nm;
    memo.loss_w = p_.map_loss_w.at(at.map_row, sign * torque_nm * inv_torque_scale_, memo.torque_hint) * loss_scale_;
    return memo.loss_w;
  }
};

}  // namespace hevsim::components
