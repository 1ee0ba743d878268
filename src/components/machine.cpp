#include "components/machine.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hevsim::components {

Machine::Machine(MachineParams params)
    : p_(std::move(params)),
      limits_lifted_(p_.limits_lifted),
      inv_speed_scale_(1.0 / p_.speed_scale),
      inv_torque_scale_(1.0 / p_.torque_scale),
      loss_scale_(p_.speed_scale * p_.torque_scale) {
  // Per speed row of the map, the steepest loss slope in torque (map units): above the speed
  // k_w times that, P_e is strictly monotonic in torque (see torque_for_electric_power_nm).
  const auto& map = p_.map_loss_w;
  const auto& ys = map.y();
  row_max_loss_slope_.assign(map.x().size(), 0.0);
  for (std::size_t i = 0; i < map.x().size(); ++i)
    for (std::size_t j = 0; j + 1 < ys.size(); ++j)
      row_max_loss_slope_[i] =
          std::max(row_max_loss_slope_[i], std::abs(map.value(i, j + 1) - map.value(i, j)) / (ys[j + 1] - ys[j]));
}

double Machine::max_continuous_torque_nm(double speed_rad_s) const {
  if (limits_lifted_) return std::numeric_limits<double>::infinity();
  const double share = p_.continuous_power_w / p_.peak_power_w;
  return limit_curve(p_.peak_torque_nm * share, p_.continuous_power_w, speed_rad_s);
}

double Machine::min_continuous_torque_nm(double speed_rad_s) const { return -max_continuous_torque_nm(speed_rad_s); }

double Machine::torque_for_electric_power_nm(double speed_rad_s, double electric_power_w, Lookup& memo) const {
  if (speed_rad_s == 0.0) return 0.0;
  // Bracket: the limits, or (lifted) four times the torque the power asks for at this speed.
  double hi = max_torque_nm(speed_rad_s);
  if (!std::isfinite(hi)) hi = 4.0 * std::max(p_.peak_torque_nm, std::abs(electric_power_w / speed_rad_s));
  double lo = -hi;
  // P_e rises with T for w > 0 and falls for w < 0: g(T) = dir * (P_e(T) - P) is increasing.
  const double dir = speed_rad_s > 0 ? 1.0 : -1.0;
  const AtSpeed at = row_at(speed_rad_s, memo);
  auto g = [&](double t) { return dir * (this->electric_power_w(at, t, memo) - electric_power_w); };
  const double g_lo = g(lo), g_hi = g(hi);
  if (g_lo >= 0.0) return lo;
  if (g_hi <= 0.0) return hi;

  // Exact inverse (this runs several times a step, so no bisection when avoidable): at a fixed
  // speed the bilinear loss map is piecewise linear in torque, with knots at the map's torque
  // axis, and so is g. Walk the knots inside (lo, hi); if g changes sign exactly once, the root
  // is the zero of that linear piece (the one root the bisection below converges to, without
  // its 1e-12 tolerance). Several sign changes (generating near standstill): bisect as before.
  const auto& map = p_.map_loss_w;
  const auto& ys = map.y();
  const std::size_t ny = ys.size();
  // The speed segment and fraction loss_w() uses, so that the root is the exact inverse of it.
  const auto sx = at.map_row;
  const double tx = sx.t;
  const double sign = speed_rad_s < 0 ? -1.0 : 1.0;  // as in loss_w
  const double k = loss_scale_;
  // Knot n in increasing torque: the axis runs with T for w > 0, against it for w < 0.
  auto knot_torque = [&](std::size_t n) { return sign * p_.torque_scale * ys[sign > 0 ? n : ny - 1 - n]; };
  auto knot_g = [&](std::size_t n, double t_knot) {
    const std::size_t j = sign > 0 ? n : ny - 1 - n;
    const double a = map.value(sx.i, j), b = map.value(sx.i + 1, j);
    return dir * (speed_rad_s * t_knot + (a + tx * (b - a)) * k - electric_power_w);
  };

  // Well above the steepest loss slope of the two map rows around this speed, P_e is strictly
  // monotonic in T: a single sign change, found by bisecting the knots instead of walking them
  // all, with the very root the walk below gives (the lock-up and the battery limit ask for this
  // every step). A root on a knot, or a speed beyond the map's rows: the walk.
  if (tx >= 0.0 && tx <= 1.0 && std::abs(speed_rad_s) > 1.1 * p_.speed_scale *
                                                            std::max(row_max_loss_slope_[sx.i], row_max_loss_slope_[sx.i + 1]) +
                                                        1.0) {
    std::size_t n0 = 0, n1 = ny;  // the knots inside (lo, hi): n0 <= n < n1
    while (n0 < ny && !(knot_torque(n0) > lo)) ++n0;
    while (n1 > n0 && !(knot_torque(n1 - 1) < hi)) --n1;
    // The first knot inside with g >= 0 (g rises with the knot index).
    std::size_t first = n0, last = n1;
    while (first < last) {
      const std::size_t mid = first + (last - first) / 2;
      if (knot_g(mid, knot_torque(mid)) < 0.0) first = mid + 1;
      else last = mid;
    }
    const double t_prev = first > n0 ? knot_torque(first - 1) : lo;
    const double g_prev = first > n0 ? knot_g(first - 1, t_prev) : g_lo;
    const double t_next = first < n1 ? knot_torque(first) : hi;
    const double g_next = first < n1 ? knot_g(first, t_next) : g_hi;
    if (g_next != 0.0 && g_prev < 0.0 && !(g_next < 0.0))
      return std::clamp(t_prev + (0.0 - g_prev) * (t_next - t_prev) / (g_next - g_prev), lo, hi);
  }

  double t_prev = lo, g_prev = g_lo, t_root = 0.0;
  int crossings = 0;
  bool unique = true;
  for (std::size_t n = 0; n < ny && unique; ++n) {
    const double t_knot = knot_torque(n);
    if (!(t_knot > lo && t_knot < hi)) continue;
    const double g_knot = knot_g(n, t_knot);
    if (g_knot == 0.0) unique = false;  // a root on a knot: leave the tie-break to the bisection
    if ((g_prev < 0.0) != (g_knot < 0.0)) {
      if (++crossings > 1) unique = false;
      t_root = t_prev + (0.0 - g_prev) * (t_knot - t_prev) / (g_knot - g_prev);
    }
    t_prev = t_knot;
    g_prev = g_knot;
  }
  if (unique && (g_prev < 0.0) != (g_hi < 0.0)) {
    if (++crossings > 1) unique = false;
    t_root = t_prev + (0.0 - g_prev) * (hi - t_prev) / (g_hi - g_prev);
  }
  if (unique && crossings == 1) return std::clamp(t_root, lo, hi);

  for (int it = 0; it < 100 && hi - lo > 1e-12 * (1.0 + std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace hevsim::components
