#include "numerics/table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hevsim::numerics {

void require_strictly_increasing(std::span<const double> axis, const std::string& what) {
  if (axis.size() < 2) {
    throw std::invalid_argument(what + ": an axis needs at least 2 points, found " +
                                std::to_string(axis.size()));
  }
  for (std::size_t i = 0; i < axis.size(); ++i) {
    if (!std::isfinite(axis[i])) {
      throw std::invalid_argument(what + ": axis value " + std::to_string(i + 1) + " is not finite");
    }
    if (i > 0 && !(axis[i] > axis[i - 1])) {
      throw std::invalid_argument(what + ": axis must be strictly increasing, but value " +
                                  std::to_string(i + 1) + " (" + std::to_string(axis[i]) +
                                  ") follows " + std::to_string(axis[i - 1]));
    }
  }
}

namespace {
std::vector<double> inv_widths(std::span<const double> axis) {
  std::vector<double> w(axis.size() - 1);
  for (std::size_t i = 0; i + 1 < axis.size(); ++i) w[i] = 1.0 / (axis[i + 1] - axis[i]);
  return w;
}
}  // namespace

Segment locate(std::span<const double> axis, double v) { return locate_scaled(axis, inv_mean_step(axis), v); }

namespace {
void require_finite(std::span<const double> v, const std::string& what) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(what + ": value " + std::to_string(i + 1) + " is not finite");
    }
  }
}
double apply_policy(double t, Extrapolation p) {
  return p == Extrapolation::clamp ? std::clamp(t, 0.0, 1.0) : t;
}
}  // namespace

Table1D::Table1D(std::vector<double> x, std::vector<double> y, Extrapolation policy, std::string name)
    : x_(std::move(x)), y_(std::move(y)), policy_(policy), name_(std::move(name)) {
  require_strictly_increasing(x_, name_);
  if (y_.size() != x_.size()) {
    throw std::invalid_argument(name_ + ": " + std::to_string(x_.size()) + " axis points but " +
                                std::to_string(y_.size()) + " values");
  }
  require_finite(y_, name_);
  x_inv_step_ = inv_mean_step(x_);
  x_inv_width_ = inv_widths(x_);
}

Table1D::Position Table1D::position(double x) const {
  const std::size_t i = segment_index(x_, x_inv_step_, x);
  return {i, apply_policy((x - x_[i]) * x_inv_width_[i], policy_)};
}

double Table1D::y_max() const { return *std::max_element(y_.begin(), y_.end()); }
double Table1D::y_min() const { return *std::min_element(y_.begin(), y_.end()); }

Table2D::Table2D(std::vector<double> x, std::vector<double> y, std::vector<double> values,
                 Extrapolation policy, std::string name)
    : x_(std::move(x)), y_(std::move(y)), v_(std::move(values)), policy_(policy), name_(std::move(name)) {
  require_strictly_increasing(x_, name_ + " (row axis)");
  require_strictly_increasing(y_, name_ + " (column axis)");
  if (v_.size() != x_.size() * y_.size()) {
    throw std::invalid_argument(name_ + ": expected " + std::to_string(x_.size() * y_.size()) +
                                " values, found " + std::to_string(v_.size()));
  }
  require_finite(v_, name_);
  x_inv_step_ = inv_mean_step(x_);
  y_inv_step_ = inv_mean_step(y_);
  x_inv_width_ = inv_widths(x_);
  y_inv_width_ = inv_widths(y_);
}

Table2D::Row Table2D::row(double x) const {
  const std::size_t i = segment_index(x_, x_inv_step_, x);
  return {i, apply_policy((x - x_[i]) * x_inv_width_[i], policy_)};
}

double Table2D::at(Row r, double y) const {
  const std::size_t j = segment_index(y_, y_inv_step_, y);
  const double tx = r.t;
  const double ty = apply_policy((y - y_[j]) * y_inv_width_[j], policy_);
  const std::size_t ny = y_.size();
  const double* row0 = v_.data() + r.i * ny + j;
  const double* row1 = row0 + ny;
  const double v00 = row0[0], v01 = row0[1], v10 = row1[0], v11 = row1[1];
  const double a = v00 + ty * (v01 - v00);
  const double b = v10 + ty * (v11 - v10);
  return a + tx * (b - a);
}

}  // namespace hevsim::numerics
