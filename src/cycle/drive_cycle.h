#pragma once
// Drive cycle: a speed trace (and optionally a grade trace) against time.
//
// Files are CSV with the columns time_s,speed_kmh and optionally grade_percent (100 x rise/run).
// Rules: at least 2 rows, time starts at 0 and rises strictly, speeds are >= 0 (the CSV reader
// already refuses empty cells and NaN); errors name the file and line.
// Inside, speeds are m/s and grades are fractions (rise/run).
//   speed_at(t): linear interpolation, clamped to the ends;
//   accel_at(t): slope of the segment [t_i, t_i+1) holding t (0 outside the cycle);
//   distance_m(): trapezoidal integral of the speed.
#include <filesystem>
#include <span>
#include <string_view>
#include <string>
#include <vector>

#include "numerics/table.h"

namespace hevsim::cycle {

struct DriveCycle {
  std::string name;
  std::vector<double> time_s;
  std::vector<double> speed_m_s;
  std::vector<double> grade;  // rise/run per sample; empty when the cycle is level

  double duration_s() const;
  double distance_m() const;
  double max_speed_m_s() const;
  double speed_at(double t_s) const;
  double accel_at(double t_s) const;
  double grade_at(double t_s) const;  // 0 for a level cycle
  // The cycle sampled at 0, dt, 2 dt, ... and at its end (when the duration is not a multiple of dt).
  DriveCycle resample(double dt_s) const;
};

// The step loop's view of a cycle: the same lookups as DriveCycle's (bit for bit), with the
// time axis' mean step computed once rather than per call. Views the cycle's columns: the cycle
// must outlive it and keep its samples.
class TraceLookup {
 public:
  explicit TraceLookup(const DriveCycle& cycle);
  // (Not const: each lookup remembers the segment it found, a run's times advance by a step.)
  double speed_at(double t_s);
  double accel_at(double t_s) const;
  double grade_at(double t_s);
  // speed_at, accel_at and grade_at at one time, with one search (the driver's look ahead).
  struct Point {
    double speed_m_s, accel_m_s2, grade;
  };
  Point point_at(double t_s);

 private:
  std::span<const double> time_s_, speed_m_s_, grade_;  // the cycle's columns (grade empty: level)
  double inv_step_;
  // The segments found last by each kind of lookup: a lookup belongs to one run.
  numerics::SegmentHint speed_hint_, grade_hint_, point_hint_;
};

// What a cycle file may hold: times up to 7 days (longer drives are a --repeat), speeds up to
// 400 km/h (beyond any road car), grades within +-40 % (steeper than any public road, below
// the slope where tyres hold).
inline constexpr double max_cycle_duration_s = 7.0 * 24 * 3600;
inline constexpr double max_cycle_speed_kmh = 400.0;
inline constexpr double max_cycle_grade_percent = 40.0;

DriveCycle load_cycle(const std::filesystem::path& file);
// The same from text already read (file names it in messages; the fuzz target's entry).
DriveCycle parse_cycle(std::string_view text, const std::filesystem::path& file);

}  // namespace hevsim::cycle
