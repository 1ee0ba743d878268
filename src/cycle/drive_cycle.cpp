#include "cycle/drive_cycle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/csv.h"
#include "io/error.h"
#include "numerics/table.h"
#include "numerics/units.h"

namespace hevsim::cycle {

double DriveCycle::duration_s() const { return time_s.back() - time_s.front(); }

double DriveCycle::distance_m() const {
  double d = 0;
  for (std::size_t i = 1; i < time_s.size(); ++i) d += 0.5 * (speed_m_s[i] + speed_m_s[i - 1]) * (time_s[i] - time_s[i - 1]);
  return d;
}

double DriveCycle::max_speed_m_s() const { return *std::max_element(speed_m_s.begin(), speed_m_s.end()); }

namespace {
double interpolate(std::span<const double> t, std::span<const double> y, double inv_step, double at,
                   numerics::SegmentHint& hint) {
  if (at <= t.front()) return y.front();
  if (at >= t.back()) return y.back();
  const auto s = numerics::locate_scaled(t, inv_step, at, hint);
  return y[s.i] + s.t * (y[s.i + 1] - y[s.i]);
}
double interpolate(std::span<const double> t, std::span<const double> y, double inv_step, double at) {
  numerics::SegmentHint fresh;
  return interpolate(t, y, inv_step, at, fresh);
}
double slope(std::span<const double> t, std::span<const double> y, double inv_step, double at) {
  if (at < t.front() || at >= t.back()) return 0.0;
  const auto i = numerics::segment_index(t, inv_step, at);
  return (y[i + 1] - y[i]) / (t[i + 1] - t[i]);
}
}  // namespace

double DriveCycle::speed_at(double t_s) const {
  return interpolate(time_s, speed_m_s, numerics::inv_mean_step(time_s), t_s);
}

double DriveCycle::grade_at(double t_s) const {
  return grade.empty() ? 0.0 : interpolate(time_s, grade, numerics::inv_mean_step(time_s), t_s);
}

double DriveCycle::accel_at(double t_s) const { return slope(time_s, speed_m_s, numerics::inv_mean_step(time_s), t_s); }

TraceLookup::TraceLookup(const DriveCycle& cycle)
    : time_s_(cycle.time_s), speed_m_s_(cycle.speed_m_s), grade_(cycle.grade), inv_step_(numerics::inv_mean_step(cycle.time_s)) {}

double TraceLookup::speed_at(double t_s) { return interpolate(time_s_, speed_m_s_, inv_step_, t_s, speed_hint_); }

double TraceLookup::grade_at(double t_s) {
  return grade_.empty() ? 0.0 : interpolate(time_s_, grade_, inv_step_, t_s, grade_hint_);
}

double TraceLookup::accel_at(double t_s) const { return slope(time_s_, speed_m_s_, inv_step_, t_s); }

TraceLookup::Point TraceLookup::point_at(double t_s) {
  const auto t = time_s_;
  const auto v = speed_m_s_;
  const auto g = grade_;
  // The edges as interpolate() and slope() treat them.
  if (t_s < t.front() || t_s >= t.back()) {
    const bool before = t_s <= t.front();
    return {before ? v.front() : v.back(), 0.0, g.empty() ? 0.0 : before ? g.front() : g.back()};
  }
  const auto s = numerics::locate_scaled(t, inv_step_, t_s, point_hint_);
  const std::size_t i = s.i;
  Point p{t_s <= t.front() ? v.front() : v[i] + s.t * (v[i + 1] - v[i]), (v[i + 1] - v[i]) / (t[i + 1] - t[i]), 0.0};
  if (!g.empty()) p.grade = t_s <= t.front() ? g.front() : g[i] + s.t * (g[i + 1] - g[i]);
  return p;
}

DriveCycle DriveCycle::resample(double dt_s) const {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) throw std::invalid_argument("resample: expected a positive step, found " + std::to_string(dt_s));
  DriveCycle out{name, {}, {}, {}};
  const double end = time_s.back();
  const auto n = static_cast<std::size_t>(std::floor(end / dt_s + 1e-9));
  for (std::size_t k = 0; k <= n; ++k) out.time_s.push_back(static_cast<double>(k) * dt_s);
  if (end - out.time_s.back() > 1e-9 * std::max(1.0, end)) out.time_s.push_back(end);
  for (double t : out.time_s) {
    out.speed_m_s.push_back(speed_at(t));
    if (!grade.empty()) out.grade.push_back(grade_at(t));
  }
  return out;
}

// A cycle from its CSV table (the checks of load_cycle).
DriveCycle cycle_from_csv(const io::CsvTable& csv);

DriveCycle load_cycle(const std::filesystem::path& file) { return cycle_from_csv(io::read_csv(file)); }

DriveCycle parse_cycle(std::string_view text, const std::filesystem::path& file) {
  return cycle_from_csv(io::parse_csv(text, file));
}

DriveCycle cycle_from_csv(const io::CsvTable& csv) {
  const std::filesystem::path& file = csv.file;
  DriveCycle c;
  c.name = file.stem().string();
  c.time_s = csv.column("time_s");
  const auto speed_kmh = csv.column("speed_kmh");
  const bool has_grade = csv.has_column("grade_percent");
  for (const auto& h : csv.header)
    if (h != "time_s" && h != "speed_kmh" && h != "grade_percent")
      io::fail(file, csv.header_line, h, "unknown column (expected time_s, speed_kmh and optionally grade_percent)");
  if (c.time_s.size() < 2) io::fail(file, csv.lines[0], "", "expected at least 2 rows, found 1");
  if (c.time_s[0] != 0.0)
    io::fail(file, csv.lines[0], "time_s", "expected the cycle to start at 0 s, found " + std::to_string(c.time_s[0]));
  for (std::size_t i = 0; i < c.time_s.size(); ++i) {
    if (i > 0 && !(c.time_s[i] > c.time_s[i - 1]))
      io::fail(file, csv.lines[i], "time_s",
               "expected strictly increasing times, found " + std::to_string(c.time_s[i]) + " after " +
                   std::to_string(c.time_s[i - 1]));
    if (c.time_s[i] > max_cycle_duration_s)
      io::fail(file, csv.lines[i], "time_s",
               "expected times up to " + std::to_string(static_cast<long>(max_cycle_duration_s)) +
                   " s (7 days; a longer drive is a --repeat of a cycle), found " + std::to_string(c.time_s[i]));
    if (speed_kmh[i] < 0)
      io::fail(file, csv.lines[i], "speed_kmh", "expected a speed >= 0, found " + std::to_string(speed_kmh[i]));
    if (speed_kmh[i] > max_cycle_speed_kmh)
      io::fail(file, csv.lines[i], "speed_kmh",
               "expected a speed <= " + std::to_string(static_cast<int>(max_cycle_speed_kmh)) + " km/h, found " +
                   std::to_string(speed_kmh[i]));
    c.speed_m_s.push_back(speed_kmh[i] * units::kmh_to_m_s);
  }
  if (has_grade) {
    const auto grade = csv.column("grade_percent");
    for (std::size_t i = 0; i < grade.size(); ++i) {
      if (std::abs(grade[i]) > max_cycle_grade_percent)
        io::fail(file, csv.lines[i], "grade_percent",
                 "expected a grade within +-" + std::to_string(static_cast<int>(max_cycle_grade_percent)) +
                     " % (the steepest public roads), found " + std::to_string(grade[i]));
      c.grade.push_back(grade[i] / 100.0);
    }
  }
  return c;
}

}  // namespace hevsim::cycle
