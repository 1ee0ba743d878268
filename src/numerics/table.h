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
// Evaluation is a binary search plus one (1-D) or three (2-D) lerps: no allocation.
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

  double operator()(double x) const;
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
  Extrapolation policy_ = Extrapolation::clamp;
  std::string name_;
};

// values are row-major: value(i, j) = values[i * y.size() + j] at (x[i], y[j]).
class Table2D {
 public:
  Table2D() = default;
  Table2D(std::vector<double> x, std::vector<double> y, std::vector<double> values,
          Extrapolation policy = Extrapolation::clamp, std::string name = "table");

  double operator()(double x, double y) const;
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& values() const { return v_; }
  double value(std::size_t i, std::size_t j) const { return v_[i * y_.size() + j]; }
  const std::string& name() const { return name_; }
  bool empty() const { return x_.empty(); }

 private:
  std::vector<double> x_, y_, v_;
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

}  // namespace hevsim::numerics
