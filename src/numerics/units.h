#pragma once
// Unit conversions. Quantities inside hevsim are SI (m, s, kg, rad, N, W, J);
// names carry the unit where it is not SI-obvious (speed_rpm, speed_kmh, energy_kwh).
#include <numbers>

namespace hevsim::units {

inline constexpr double pi = std::numbers::pi;
inline constexpr double rpm_to_rad_s = 2.0 * pi / 60.0;
inline constexpr double rad_s_to_rpm = 60.0 / (2.0 * pi);
inline constexpr double kmh_to_m_s = 1.0 / 3.6;
inline constexpr double m_s_to_kmh = 3.6;
inline constexpr double kwh_to_j = 3.6e6;
inline constexpr double ah_to_c = 3600.0;

constexpr double rpm(double speed_rpm) { return speed_rpm * rpm_to_rad_s; }
constexpr double kmh(double speed_kmh) { return speed_kmh * kmh_to_m_s; }

}  // namespace hevsim::units
