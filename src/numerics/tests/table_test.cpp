#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "numerics/table.h"

using hevsim::numerics::Extrapolation;
using hevsim::numerics::Table1D;
using hevsim::numerics::Table2D;

TEST(Table1D, ReproducesNodesAndInterpolatesLinearlyOnNonUniformAxis) {
  const Table1D t({0.0, 1.0, 4.0}, {10.0, 20.0, 50.0});
  EXPECT_DOUBLE_EQ(t(0.0), 10.0);
  EXPECT_DOUBLE_EQ(t(1.0), 20.0);
  EXPECT_DOUBLE_EQ(t(4.0), 50.0);
  EXPECT_DOUBLE_EQ(t(0.25), 12.5);
  EXPECT_DOUBLE_EQ(t(2.5), 35.0);  // (2.5-1)/3 of the way from 20 to 50
}

TEST(Table1D, ClampsOrExtrapolatesOutsideTheAxisAsStated) {
  const Table1D clamp({0.0, 1.0, 4.0}, {10.0, 20.0, 50.0});
  EXPECT_DOUBLE_EQ(clamp(-3.0), 10.0);
  EXPECT_DOUBLE_EQ(clamp(9.0), 50.0);
  const Table1D lin({0.0, 1.0, 4.0}, {10.0, 20.0, 50.0}, Extrapolation::linear);
  EXPECT_DOUBLE_EQ(lin(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(lin(5.0), 60.0);
}

TEST(Table1D, RefusesBadAxes) {
  EXPECT_THROW(Table1D({0.0, 0.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(Table1D({1.0, 0.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(Table1D({0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(Table1D({0.0, 1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(Table1D({0.0, 1.0}, {1.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(Table1D({0.0, std::numeric_limits<double>::infinity()}, {1.0, 2.0}), std::invalid_argument);
}

TEST(Table2D, BilinearAgainstHandCalculation) {
  // f(x, y) = 1 + 2x + 3y + 4xy is reproduced exactly by bilinear interpolation.
  const std::vector<double> x{0.0, 2.0, 5.0}, y{-1.0, 1.0, 10.0};
  std::vector<double> v;
  for (double xi : x)
    for (double yj : y) v.push_back(1 + 2 * xi + 3 * yj + 4 * xi * yj);
  const Table2D t(x, y, v);
  for (double xq : {0.0, 0.7, 2.0, 3.9, 5.0})
    for (double yq : {-1.0, 0.0, 4.5, 10.0}) {
      // Exact inside one cell in each direction: bilinear in each cell of a bilinear function.
      EXPECT_NEAR(t(xq, yq), 1 + 2 * xq + 3 * yq + 4 * xq * yq, 1e-12) << xq << "," << yq;
    }
  EXPECT_DOUBLE_EQ(t(-10.0, -10.0), v[0]);  // clamped corner
}

TEST(Table2D, RefusesWrongValueCount) {
  EXPECT_THROW(Table2D({0.0, 1.0}, {0.0, 1.0}, {1.0, 2.0, 3.0}), std::invalid_argument);
}

// The guessed-then-walked search must find the very segment a binary search finds, on
// uniform and strongly non-uniform axes, at the knots, between them and outside.
TEST(Locate, SameSegmentAsUpperBound) {
  const std::vector<std::vector<double>> axes = {
      {0, 1, 2, 3, 4}, {0, 0.001, 0.002, 5, 100, 100.5, 1000}, {-176.4, -19.6, 0, 19.6, 235.2, 274.4}};
  for (const auto& a : axes) {
    for (double v = a.front() - 50; v <= a.back() + 50; v += (a.back() - a.front()) / 997.0) {
      for (double x : {v, a[static_cast<std::size_t>(std::abs(v)) % a.size()]}) {
        auto it = std::upper_bound(a.begin(), a.end(), x);
        std::size_t i = it == a.begin() ? 0 : static_cast<std::size_t>(it - a.begin()) - 1;
        i = std::min(i, a.size() - 2);
        const auto s = hevsim::numerics::locate(a, x);
        ASSERT_EQ(s.i, i) << x;
        ASSERT_EQ(s.t, (x - a[i]) / (a[i + 1] - a[i])) << x;
      }
    }
  }
  EXPECT_TRUE(std::isnan(hevsim::numerics::locate(axes[1], std::numeric_limits<double>::quiet_NaN()).t));
}

// A lookup through a hint (the last segment tried first) must give the search's segment and
// value wherever the hint stands: walked along the axis, jumped back and forth, beyond both
// ends, on the knots and at NaN.
TEST(SegmentHint, SameSegmentAndValueAsTheSearch) {
  using hevsim::numerics::Hint2D;
  using hevsim::numerics::SegmentHint;
  const std::vector<double> a = {-176.4, -19.6, 0, 19.6, 39.2, 78.4, 235.2, 274.4};
  const Table1D t(a, {5, -1, 0, 2, 3, 8, 20, 21}, Extrapolation::linear);
  std::vector<double> map_values;
  for (int i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < a.size(); ++j) map_values.push_back(7.0 * i + static_cast<double>(j * j) - 0.5 * a[j]);
  const Table2D m({0, 500, 1000, 3000}, a, map_values, Extrapolation::linear);
  std::vector<double> values;
  for (double v = -300; v <= 300; v += 0.37) values.push_back(v);
  for (double k : a) values.push_back(k);  // exactly on the knots, after a walk ...
  for (std::size_t i = 0; i < a.size(); ++i) values.push_back(a[(i * 5) % a.size()]);  // ... and jumping
  values.push_back(std::numeric_limits<double>::quiet_NaN());
  values.push_back(1e300);
  values.push_back(-1e300);
  values.push_back(0.0);
  SegmentHint hint;
  Hint2D hint2;
  for (double x : values) {
    const auto searched = t.position(x);
    const auto hinted = t.position(x, hint);
    if (!std::isnan(x)) {  // the segment std::upper_bound gives, ends clamped
      auto it = std::upper_bound(a.begin(), a.end(), x);
      const std::size_t i = std::min(it == a.begin() ? 0 : static_cast<std::size_t>(it - a.begin()) - 1, a.size() - 2);
      ASSERT_EQ(hinted.i, i) << x;
    }
    ASSERT_EQ(hinted.i, searched.i) << x;
    ASSERT_EQ(hint.i, searched.i) << x;
    if (std::isnan(x)) {
      EXPECT_TRUE(std::isnan(t(x, hint)));
      continue;
    }
    ASSERT_EQ(hinted.t, searched.t) << x;
    ASSERT_EQ(t(x, hint), t(x)) << x;
    const double w = std::abs(x) * 10.0;
    ASSERT_EQ(m(w, x, hint2), m(w, x)) << x;
    ASSERT_EQ(m.at(m.row(w, hint2.row), x, hint2.column), m.at(m.row(w), x)) << x;
  }
}
