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
// would find (so results are bit for bit those of std::upper_bound).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace hevsim::numerics {

enum class Extrapolation { clamp, linear };

class Table1D {
 public:
  Table1D() = default;
  Table1D(std::vector<double> x, std::vector<double> y, Extrapolation policy = Extrapolation::clamp,
          std::string name = "table");

  double operator()(double x) const { return at(position(x)); }
  // The lookup in two halves, for tables on one axis: find the position once, read several.
  struct Position {
    std::size_t i;  // segment
    double t;       // fraction along it, after the extrapolation policy
  };
  Position position(double x) const;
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
  // The lookup in two halves, for several lookups at one x (a slice of the map): the row
  // segment and fraction once, then the column lookups.
  struct Row {
    std::size_t i;  // segment of the row axis
    double t;       // fraction along it, after the extrapolation policy
  };
  Row row(double x) const;
  double at(Row r, double y) const;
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

inline Segment locate_scaled(std::span<const double> axis, double inv_mean_step, double v) {
  const std::size_t i = segment_index(axis, inv_mean_step, v);
  return {i, (v - axis[i]) / (axis[i + 1] - axis[i])};
}

}  // namespace hevsim::numerics
