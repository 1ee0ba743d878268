#include "sim/drivability.h"

#include <algorithm>
#include <cmath>

#include "numerics/units.h"

namespace hevsim::sim {

void DrivabilityMeter::observe(const DrivabilityReading& r, double h) {
  const bool first = first_;
  first_ = false;
  time_s_ += h;
  // Engine starts, stops and stalls (a stop within the minimum run time of its start).
  if (!first && r.engine_running != last_.engine_running) {
    if (r.engine_running) {
      ++starts_;
      started_at_s_ = time_s_;
    } else {
      ++stops_;
      if (time_s_ - started_at_s_ < scope_.min_run_s) ++stalls_;
    }
  }
  if (!first && r.lockup && !last_.lockup) ++lockups_;

  // Traction reversals within one interval of pressed pedal and released brake.
  if (r.pedal >= pressed_pedal && r.brake <= 0.0) {
    const int sign = r.traction_force_n > reversal_band_n ? 1 : r.traction_force_n < -reversal_band_n ? -1 : 0;
    if (sign != 0) {
      if (traction_sign_ != 0 && sign != traction_sign_) ++reversals_;
      traction_sign_ = sign;
    }
  } else {
    traction_sign_ = 0;
  }

  // Jerk while moving (this step's and the last step's mean accelerations).
  if (!first && std::abs(r.speed_m_s) > moving_m_s && std::abs(last_.speed_m_s) > moving_m_s) {
    const double jerk = std::abs(r.acceleration_m_s2 - last_.acceleration_m_s2) / h;
    moving_s_ += h;
    jerk_sq_ += jerk * jerk * h;
    jerk_max_ = std::max(jerk_max_, jerk);
    const auto bin = static_cast<std::size_t>(std::min(jerk / jerk_bin_m_s3, static_cast<double>(jerk_bins - 1)));
    jerk_time_s_[bin] += h;
  }

  if (scope_.speed_loop && r.speed_loop) {
    const double e = std::abs(r.engine_rad_s - r.engine_set_rad_s);
    loop_s_ += h;
    speed_err_sq_ += e * e * h;
    speed_err_max_ = std::max(speed_err_max_, e);
  }
  if (scope_.power_loop && r.power_loop && std::abs(r.battery_w - r.battery_set_w) > battery_band_w) outside_s_ += h;
  last_ = {r.speed_m_s, r.acceleration_m_s2, r.engine_running, r.lockup};
}

DrivabilityFigures DrivabilityMeter::figures() const {
  DrivabilityFigures f;
  f.engine_starts = starts_;
  f.traction_reversals = reversals_;
  if (moving_s_ > 0.0) {
    f.jerk_rms_m_s3 = std::sqrt(jerk_sq_ / moving_s_);
    f.jerk_max_m_s3 = jerk_max_;
    double cum = 0.0;
    for (int b = 0; b < jerk_bins; ++b) {
      cum += jerk_time_s_[static_cast<std::size_t>(b)];
      if (cum >= 0.99 * moving_s_) {
        f.jerk_p99_m_s3 = b == jerk_bins - 1 ? jerk_max_ : std::min((b + 1) * jerk_bin_m_s3, jerk_max_);
        break;
      }
    }
  }
  if (scope_.engine_stops) {
    f.engine_stops = stops_;
    f.stalls = stalls_;
  }
  if (scope_.lockup) f.lockup_engagements = lockups_;
  if (scope_.speed_loop) {
    f.engine_speed_error_rms_rpm = loop_s_ > 0.0 ? std::sqrt(speed_err_sq_ / loop_s_) * units::rad_s_to_rpm : 0.0;
    f.engine_speed_error_max_rpm = speed_err_max_ * units::rad_s_to_rpm;
  }
  if (scope_.power_loop) f.battery_outside_band_s = outside_s_;
  return f;
}

nlohmann::json DrivabilityFigures::to_json() const {
  auto opt = [](const auto& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"engine_starts", engine_starts},
          {"engine_stops", opt(engine_stops)},
          {"stalls", opt(stalls)},
          {"traction_reversals_under_pedal", traction_reversals},
          {"jerk_rms_m_s3", jerk_rms_m_s3},
          {"jerk_p99_m_s3", jerk_p99_m_s3},
          {"jerk_max_m_s3", jerk_max_m_s3},
          {"lockup_engagements", opt(lockup_engagements)},
          {"engine_speed_error_rms_rpm", opt(engine_speed_error_rms_rpm)},
          {"engine_speed_error_max_rpm", opt(engine_speed_error_max_rpm)},
          {"battery_outside_set_point_s", opt(battery_outside_band_s)},
          {"battery_set_point_band_w", battery_outside_band_s ? nlohmann::json(battery_band_w) : nlohmann::json(nullptr)}};
}

}  // namespace hevsim::sim
