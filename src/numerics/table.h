#pragma once
// Lookup tables: linear interpolation on non-uniform, strictly increasing axes.
//
// Outside the axes a table either clamps to the edge value (Extrapolation::clamp, the
// default: measured maps say nothing beyond their edges) or continues the edge
// segment's slope (Extrapolation::linear, for curves whose physics is known to be
// smooth there, such as a drag torque against speed). Construction validates the
// data (sizes, finiteness, strictly increasing axes) and throws std::invalid_argument
// naming the table; loaders catch that and add the file and line.
//
// Evaluation is a segment search plus one (1-D) or three (2-D) lerps: no allocation, and no
// division (the tables keep each segment's inverse width). The
// search guesses the segment as if the axis were uniform and walks from there: O(1) on
// the (nearly) uniform axes of maps and 1 Hz cycles, and the very segment a binary search
// would find (so results are bit for bit those of std::upper_bound). A caller that looks up
// one table step after step passes a SegmentHint it keeps: the last segment found is tried
// first (the quantities a simulation looks up move by a fraction of a segment per step), with
// the same segment, so the same result, as the search.
#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace hevsim::numerics {

enum class Extrapolation { clamp, linear };

// The segment a lookup found last, kept by the caller (tables are read-only and may be shared:
// the memory belongs to whoever looks up). One hint per table axis; a fresh hint is segment 0.
struct SegmentHint {
  std::size_t i = 0;
};
struct Hint2D {
  SegmentHint row, column;
};

namespace detail {
inline double apply_policy(double t, Extrapolation p) {
  return p == Extrapolation::clamp ? std::clamp(t, 0.0, 1.0) : t;
}
}  // namespace detail

class Table1D {
 public:
  Table1D() = default;
  Table1D(std::vector<double> x, std::vector<double> y, Extrapolation policy = Extrapolation::clamp,
          std::string name = "table");

  double operator()(double x) const { return at(position(x)); }
  double operator()(double x, SegmentHint& hint) const { return at(position(x, hint)); }
  // The lookup in two halves, for tables on one axis: find the position once, read several.
  struct Position {
    std::size_t i;  // segment
    double t;       // fraction along it, after the extrapolation policy
  };
  Position position(double x) const;
  Position position(double x, SegmentHint& hint) const;
  double at(Position p) const { return y_[p.i] + p.t * (y_[p.i + 1] - y_[p.i]); }
  bool same_axis(const Table1D& other) const { return x_ == other.x_ && policy_ == other.policy_; }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::string& name() const { return name_; }
  bool empty() const { return x_.empty(); }
  double x_min() const { return x_.front(); }
  double x_max() const { return x_.back(); }
  double y_max() const;
  double y_min() const;

 private:
  std::vector<double> x_, y_;
  std::vector<double> x_inv_width_;  // 1 / (x[i+1] - x[i]): a multiplication per lookup, not a division
  double x_inv_step_ = 0;            // for segment_index
  Extrapolation policy_ = Extrapolation::clamp;
  std::string name_;
};

// values are row-major: value(i, j) = values[i * y.size() + j] at (x[i], y[j]).
class Table2D {
 public:
  Table2D() = default;
  Table2D(std::vector<double> x, std::vector<double> y, std::vector<double> values,
          Extrapolation policy = Extrapolation::clamp, std::string name = "table");

  double operator()(double x, double y) const { return at(row(x), y); }
  double operator()(double x, double y, Hint2D& hint) const { return at(row(x, hint.row), y, hint.column); }
  // The lookup in two halves, for several lookups at one x (a slice of the map): the row
  // segment and fraction once, then the column lookups.
  struct Row {
    std::size_t i;  // segment of the row axis
    double t;       // fraction along it, after the extrapolation policy
  };
  Row row(double x) const;
  Row row(double x, SegmentHint& hint) const;
  double at(Row r, double y) const;
  double at(Row r, double y, SegmentHint& column_hint) const;
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& values() const { return v_; }
  double value(std::size_t i, std::size_t j) const { return v_[i * y_.size() + j]; }
  Extrapolation policy() const { return policy_; }
  const std::string& name() const { return name_; }
  bool empty() const { return x_.empty(); }

 private:
  std::vector<double> x_, y_, v_;
  std::vector<double> x_inv_width_, y_inv_width_;  // as in Table1D
  double x_inv_step_ = 0, y_inv_step_ = 0;         // for segment_index
  Extrapolation policy_ = Extrapolation::clamp;
  std::string name_;
};

// Throws std::invalid_argument unless axis has >= 2 finite, strictly increasing values.
void require_strictly_increasing(std::span<const double> axis, const std::string& what);

// Index i of the segment [axis[i], axis[i+1]] holding v (clamped to the end segments),
// and the fraction t of v along it (outside [0, 1] when v lies beyond the axis).
struct Segment {
  std::size_t i;
  double t;
};
Segment locate(std::span<const double> axis, double v);

// The segment index of locate(), with the axis' (size - 1) / (back - front) precomputed.
inline std::size_t segment_index(std::span<const double> axis, double inv_mean_step, double v) {
  const std::size_t last = axis.size() - 2;  // the last segment's index
  const double g = (v - axis[0]) * inv_mean_step;
  // !(g > 0) also catches NaN (which then interpolates to NaN, as before).
  // (Through a signed integer: 0 <= g < last here, and double to signed is one instruction on
  // x86-64 where double to unsigned is a branchy sequence.)
  std::size_t i = !(g > 0.0) ? 0 : g >= static_cast<double>(last) ? last : static_cast<std::size_t>(static_cast<std::ptrdiff_t>(g));
  // Walk to the segment upper_bound would give: axis[i] <= v < axis[i + 1], ends clamped.
  while (i > 0 && axis[i] > v) --i;
  while (i < last && axis[i + 1] <= v) ++i;
  return i;
}

// (size - 1) / (back - front): the inv_mean_step argument of segment_index() and locate_scaled().
inline double inv_mean_step(std::span<const double> axis) {
  return static_cast<double>(axis.size() - 1) / (axis.back() - axis.front());
}

// segment_index() trying the hint's segment first; the hint keeps the segment found.
inline std::size_t segment_index(std::span<const double> axis, double inv_mean_step, double v, SegmentHint& hint) {
  const std::size_t h = hint.i;
  // Inside [axis[h], axis[h + 1]) the segment is h for the search too (ends included: a value
  // beyond either end fails the test and takes the search, which clamps).
  if (axis[h] <= v && v < axis[h + 1]) return h;
  return hint.i = segment_index(axis, inv_mean_step, v);
}

inline Segment locate_scaled(std::span<const double> axis, double inv_mean_step, double v, SegmentHint& hint) {
  const std::size_t i = segment_index(axis, inv_mean_step, v, hint);
  return {i, (v - axis[i]) / (axis[i + 1] - axis[i])};
}
// Without a hint: a fresh one (segment 0 tried first, then the search).
inline Segment locate_scaled(std::span<const double> axis, double inv_mean_step, double v) {
  SegmentHint fresh;
  return locate_scaled(axis, inv_mean_step, v, fresh);
}

// --- inline lookups (the step loop's) ------------------------------------------------------

namespace detail {
// The segment of x on an axis and the fraction along it, after the extrapolation policy.
inline Segment on_axis(const std::vector<double>& axis, double inv_mean_step, const std::vector<double>& inv_width,
                       Extrapolation policy, double x, SegmentHint& hint) {
  const std::size_t i = segment_index(axis, inv_mean_step, x, hint);
  return {i, apply_policy((x - axis[i]) * inv_width[i], policy)};
}
}  // namespace detail

// The lookups without a hint take a fresh one (segment 0 tried first, then the search).
inline Table1D::Position Table1D::position(double x, SegmentHint& hint) const {
  const auto s = detail::on_axis(x_, x_inv_step_, x_inv_width_, policy_, x, hint);
  return {s.i, s.t};
}
inline Table1D::Position Table1D::position(double x) const { SegmentHint fresh; return position(x, fresh); }
inline Table2D::Row Table2D::row(double x, SegmentHint& hint) const {
  const auto s = detail::on_axis(x_, x_inv_step_, x_inv_width_, policy_, x, hint);
  return {s.i, s.t};
}
inline Table2D::Row Table2D::row(double x) const { SegmentHint fresh; return row(x, fresh); }
inline double Table2D::at(Row r, double y, SegmentHint& column_hint) const {
  const std::size_t j = segment_index(y_, y_inv_step_, y, column_hint);
  const double tx = r.t;
  const double ty = detail::apply_policy((y - y_[j]) * y_inv_width_[j], policy_);
  const std::size_t ny = y_.size();
  const double* row0 = v_.data() + r.i * ny + j;
  const double* row1 = row0 + ny;
  const double v00 = row0[0], v01 = row0[1], v10 = row1[0], v11 = row1[1];
  const double a = v00 + ty * (v01 - v00);
  const double b = v10 + ty * (v11 - v10);
  return a + tx * (b - a);
}
inline double Table2D::at(Row r, double y) const {
  SegmentHint fresh;
  return at(r, y, fresh);
}

}  // namespace hevsim::numerics
