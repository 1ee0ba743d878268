#include "components/machine.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hevsim::components {

Machine::Machine(MachineParams params) : p_(std::move(params)), limits_lifted_(p_.limits_lifted) {}

namespace {
double limit_curve(double torque_nm, double power_w, double speed_rad_s) {
  const double w = std::abs(speed_rad_s);
  return w * torque_nm > power_w ? power_w / w : torque_nm;
}
}  // namespace

double Machine::max_torque_nm(double speed_rad_s) const {
  if (limits_lifted_) return std::numeric_limits<double>::infinity();
  return limit_curve(p_.peak_torque_nm, p_.peak_power_w, speed_rad_s);
}

double Machine::min_torque_nm(double speed_rad_s) const { return -max_torque_nm(speed_rad_s); }

double Machine::max_continuous_torque_nm(double speed_rad_s) const {
  if (limits_lifted_) return std::numeric_limits<double>::infinity();
  const double share = p_.continuous_power_w / p_.peak_power_w;
  return limit_curve(p_.peak_torque_nm * share, p_.continuous_power_w, speed_rad_s);
}

double Machine::min_continuous_torque_nm(double speed_rad_s) const { return -max_continuous_torque_nm(speed_rad_s); }

double Machine::loss_w(double speed_rad_s, double torque_nm) const {
  const double sign = speed_rad_s < 0 ? -1.0 : 1.0;
  const double k = p_.speed_scale * p_.torque_scale;
  return p_.map_loss_w(std::abs(speed_rad_s) / p_.speed_scale, sign * torque_nm / p_.torque_scale) * k;
}

double Machine::electric_power_w(double speed_rad_s, double torque_nm) const {
  return speed_rad_s * torque_nm + loss_w(speed_rad_s, torque_nm);
}

MachineOutput Machine::evaluate(double speed_rad_s, double torque_request_nm) const {
  MachineOutput out;
  const double t_max = max_torque_nm(speed_rad_s);
  out.torque_nm = std::clamp(torque_request_nm, -t_max, t_max);
  out.limited = out.torque_nm != torque_request_nm;
  out.mechanical_power_w = speed_rad_s * out.torque_nm;
  out.loss_w = loss_w(speed_rad_s, out.torque_nm);
  out.electric_power_w = out.mechanical_power_w + out.loss_w;
  return out;
}

double Machine::torque_for_electric_power_nm(double speed_rad_s, double electric_power_w) const {
  if (speed_rad_s == 0.0) return 0.0;
  // Bracket: the limits, or (lifted) four times the torque the power asks for at this speed.
  double hi = max_torque_nm(speed_rad_s);
  if (!std::isfinite(hi)) hi = 4.0 * std::max(p_.peak_torque_nm, std::abs(electric_power_w / speed_rad_s));
  double lo = -hi;
  // P_e rises with T for w > 0 and falls for w < 0: g(T) = dir * (P_e(T) - P) is increasing.
  const double dir = speed_rad_s > 0 ? 1.0 : -1.0;
  auto g = [&](double t) { return dir * (this->electric_power_w(speed_rad_s, t) - electric_power_w); };
  if (g(lo) >= 0.0) return lo;
  if (g(hi) <= 0.0) return hi;
  for (int k = 0; k < 100 && hi - lo > 1e-12 * (1.0 + std::abs(hi)); ++k) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace hevsim::components
