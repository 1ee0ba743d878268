#pragma once
// Drivability figures of a run (issue 18), measured step by step in the run loop from what the
// car shows each step (its drivability_reading()):
//   - engine starts and stops (fuel off -> on, on -> off), and stalls: a stop within the
//     calibration's minimum run time of the start before it;
//   - traction reversals under pedal: the powertrain's traction force changes sign (beyond
//     +-reversal_band_n) while the accelerator is pressed (pedal >= pressed_pedal) and the brake
//     released, within one such interval;
//   - longitudinal jerk while moving: RMS and 99th percentile of |da/dt| (a fixed-size
//     histogram of jerk_bin_m_s3 bins: the percentile is a bin's upper edge);
//   - lock-up engagements;
//   - the engine-speed loop's tracking error (engine speed against its set point, in hybrid
//     modes 1 and 2): RMS and maximum;
//   - time outside the battery-power set point by more than +-battery_band_w, engine running
//     and brake released.
// Figures a car does not have (a conventional car: stops, stalls, lock-up, the speed and power
// loops) are absent (null in the summary). The meter allocates nothing.
#include <array>
#include <optional>

#include <nlohmann/json.hpp>

namespace hevsim::sim {

inline constexpr double reversal_band_n = 100.0;   // about 0.07 m/s2 on the reference car
inline constexpr double pressed_pedal = 0.02;      // below this the driver's pedal counts as released
inline constexpr double jerk_bin_m_s3 = 0.05;
inline constexpr int jerk_bins = 2000;             // up to 100 m/s3; beyond it the maximum is kept
inline constexpr double battery_band_w = 1000.0;
inline constexpr double moving_m_s = 0.1;          // the control unit's standstill threshold

// One step as the meter sees it.
struct DrivabilityReading {
  double speed_m_s = 0, acceleration_m_s2 = 0, traction_force_n = 0;
  double pedal = 0, brake = 0;
  bool engine_running = false;  // fuelled
  bool lockup = false;
  // The engine-speed loop is active (hybrid modes 1, 2), its speed and set point.
  bool speed_loop = false;
  double engine_rad_s = 0, engine_set_rad_s = 0;
  // The battery-power loop is active (engine running, brake released), its power and set point.
  bool power_loop = false;
  double battery_w = 0, battery_set_w = 0;
};

// What a car's meter measures beside starts, reversals and jerk.
struct DrivabilityScope {
  bool engine_stops = false;  // the engine is stopped and started by the control unit
  bool lockup = false;
  bool speed_loop = false, power_loop = false;
  double min_run_s = 0;  // a stop sooner than this after the start is a stall
};

struct DrivabilityFigures {
  int engine_starts = 0, traction_reversals = 0;
  double jerk_rms_m_s3 = 0, jerk_p99_m_s3 = 0, jerk_max_m_s3 = 0;
  std::optional<int> engine_stops, stalls, lockup_engagements;
  std::optional<double> engine_speed_error_rms_rpm, engine_speed_error_max_rpm;
  std::optional<double> battery_outside_band_s;
  nlohmann::json to_json() const;
};

class DrivabilityMeter {
 public:
  explicit DrivabilityMeter(const DrivabilityScope& scope) : scope_(scope) {}
  void observe(const DrivabilityReading& r, double h_s);
  DrivabilityFigures figures() const;

 private:
  DrivabilityScope scope_;
  bool first_ = true;
  // What the next step compares of this one.
  struct Last {
    double speed_m_s = 0, acceleration_m_s2 = 0;
    bool engine_running = false, lockup = false;
  } last_;
  double time_s_ = 0, started_at_s_ = -1e300;
  int starts_ = 0, stops_ = 0, stalls_ = 0, reversals_ = 0, lockups_ = 0;
  int traction_sign_ = 0;  // under pedal: the last sign beyond the band (0: none yet)
  double moving_s_ = 0, jerk_sq_ = 0, jerk_max_ = 0;
  std::array<double, jerk_bins> jerk_time_s_{};
  double loop_s_ = 0, speed_err_sq_ = 0, speed_err_max_ = 0, outside_s_ = 0;
};

}  // namespace hevsim::sim
