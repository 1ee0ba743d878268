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

}  // namespace hevsim::numerics
