#include "driver/driver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/toml_reader.h"

namespace hevsim::driver {

DriverParams load_driver(const std::filesystem::path& file) {
  auto t = io::TomlReader::open(file);
  DriverParams p;
  p.look_ahead_s = t.number("look_ahead_s", io::between(0.0, 10.0));
  // Plausibility ranges: gains and feels of a driver of any road vehicle (the default's are
  // 8 000 N per m/s, 2 000 N per m, 6 kN, 90 kW); beyond them the driver model is unstable or inert.
  p.kp_n_per_m_s = t.number("kp_n_per_m_s", io::between(0, 1e6));
  p.ki_n_per_m = t.number("ki_n_per_m", io::between(0, 1e6));
  p.full_pedal_force_n = t.number("full_pedal_force_n", io::Range{0, 1e6, true, false});
  p.full_pedal_power_w = t.number("full_pedal_power_kw", io::Range{0, 5000, true, false}) * 1000.0;
  p.coast_force_n = t.number("coast_force_n", io::Range{-1e5, 0.0});
  p.standstill_brake = t.number("standstill_brake", io::fraction);
  p.pedal_rate_per_s = t.number("pedal_rate_per_s", io::Range{0, 1000, true, false});
  p.takeoff_feel_speed_m_s = t.number("takeoff_feel_speed_kmh", io::between(0.0, 400.0)) / 3.6;
  p.linear_feel_speed_m_s = t.number("linear_feel_speed_kmh", io::Range{0, 400, true, false}) / 3.6;
  if (!(p.linear_feel_speed_m_s > p.takeoff_feel_speed_m_s))
    t.fail("linear_feel_speed_kmh", "must be above takeoff_feel_speed_kmh");
  t.finish();
  return p;
}

DriverVehicleFeel feel_for(double mass_kg, double r, double wheel_inertia_kg_m2, double rolling_coefficient,
                           double gravity_m_s2, double air_density_kg_m3, double cd_a_m2, double brake_max_torque_nm) {
  DriverVehicleFeel f;
  f.effective_mass_kg = mass_kg + wheel_inertia_kg_m2 / (r * r);
  f.road_load_a_n = rolling_coefficient * mass_kg * gravity_m_s2;
  f.road_load_c_n_s2_m2 = 0.5 * air_density_kg_m3 * cd_a_m2;
  f.brake_max_force_n = brake_max_torque_nm / r;
  return f;
}

void set_progression(DriverVehicleFeel& feel, std::vector<double> pedal, std::vector<double> force_n) {
  for (std::size_t i = 1; i < force_n.size(); ++i) force_n[i] = std::max(force_n[i], force_n[i - 1]);
  feel.progression_pedal = std::move(pedal);
  feel.progression_force_n = std::move(force_n);
}

Driver::Driver(DriverParams params, DriverVehicleFeel feel) : p_(params), feel_(std::move(feel)) {
  if (!feel_.progression_pedal.empty() && !(p_.linear_feel_speed_m_s > p_.takeoff_feel_speed_m_s))
    throw std::invalid_argument("driver feel: the linear feel's speed must be above the take-off feel's");
  const auto& x = feel_.progression_pedal;
  const auto& f = feel_.progression_force_n;
  if (x.size() != f.size()) throw std::invalid_argument("driver feel: progression pedals and forces differ in length");
  if (x.empty()) return;
  if (x.size() < 2 || x.front() != 0.0 || x.back() != 1.0)
    throw std::invalid_argument("driver feel: the progression's pedals must run from 0 to 1");
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) throw std::invalid_argument("driver feel: the progression's pedals must rise");
    if (!(f[i] >= f[i - 1])) throw std::invalid_argument("driver feel: the progression's forces must not fall");
  }
  if (!(f.front() >= 0.0) || !(f.back() > 0.0))
    throw std::invalid_argument("driver feel: the progression's forces must be >= 0 and end positive");
}

double Driver::takeoff_full_force_n() const {
  return feel_.progression_force_n.empty() ? p_.full_pedal_force_n : feel_.progression_force_n.back();
}

double Driver::pedal_for_takeoff_force(double force) const {
  const auto& x = feel_.progression_pedal;
  const auto& f = feel_.progression_force_n;
  if (x.empty()) return std::clamp(force / p_.full_pedal_force_n, 0.0, 1.0);
  if (force <= f.front()) return 0.0;
  for (std::size_t i = 1; i < x.size(); ++i)
    if (force <= f[i]) return x[i - 1] + (x[i] - x[i - 1]) * (force - f[i - 1]) / (f[i] - f[i - 1]);
  return 1.0;
}

DriverCommand Driver::step(double target_now, double target_ahead, double accel_ahead, double v, double grade_ahead,
                           double dt) {
  DriverCommand c;
  const double rest = 0.05;  // m/s: below this the car counts as standing
  if (target_ahead < rest && target_now < rest && v < 0.5) {
    // Stopping or standing: brake to hold, forget the integral.
    integral_ = 0.0;
    c.pedal = 0.0;
    c.brake = std::max(p_.standstill_brake, brake_);
    if (v < rest) c.brake = p_.standstill_brake;
  } else {
    // The weight of the linear feel (1 from linear_feel_speed_m_s, 0 up to takeoff_feel_speed_m_s).
    const double w = feel_.progression_pedal.empty() || engine_running_
                         ? 1.0
                         : std::clamp((v - p_.takeoff_feel_speed_m_s) / (p_.linear_feel_speed_m_s - p_.takeoff_feel_speed_m_s),
                                      0.0, 1.0);
    const double mass = w >= 1.0 || feel_.takeoff_effective_mass_kg <= 0.0
                            ? feel_.effective_mass_kg
                            : w * feel_.effective_mass_kg + (1.0 - w) * feel_.takeoff_effective_mass_kg;
    const double road = feel_.road_load_a_n + feel_.road_load_c_n_s2_m2 * target_ahead * target_ahead +
                        mass * 9.81 * grade_ahead;
    const double error = target_now - v;
    const double ff = mass * accel_ahead + road;
    double force = ff + p_.kp_n_per_m_s * error + p_.ki_n_per_m * integral_;
    const double power_full = p_.full_pedal_power_w / std::max(v, 1.0);
    double pedal = 0.0, brake = 0.0;
    if (force >= 0.0) {
      const double linear = force / std::min(p_.full_pedal_force_n, power_full);
      if (w >= 1.0) {
        pedal = linear;
      } else {
        const double takeoff_full = takeoff_full_force_n();
        const double full = std::min(takeoff_full, power_full);
        const double progressive = force >= full ? force / full : pedal_for_takeoff_force(force * takeoff_full / full);
        pedal = w * linear + (1.0 - w) * progressive;
      }
    }
    else if (force < p_.coast_force_n) brake = (p_.coast_force_n - force) / feel_.brake_max_force_n;
    const bool saturated = (pedal >= 1.0 && error > 0.0) || (brake >= 1.0 && error < 0.0);
    if (!saturated) integral_ += error * dt;
    c.pedal = std::clamp(pedal, 0.0, 1.0);
    c.brake = std::clamp(brake, 0.0, 1.0);
    c.force_demand_n = force;
  }
  if (override_) {
    c.pedal = *override_;
    c.brake = 0.0;
  }
  // Feet move at a finite rate.
  const double max_step = p_.pedal_rate_per_s * dt;
  c.pedal = std::clamp(c.pedal, pedal_ - max_step, pedal_ + max_step);
  c.brake = std::clamp(c.brake, brake_ - max_step, brake_ + max_step);
  if (c.brake > 0.0 && c.pedal > 0.0 && !override_) c.pedal = std::max(0.0, pedal_ - max_step);
  pedal_ = c.pedal;
  brake_ = c.brake;
  return c;
}

}  // namespace hevsim::driver
