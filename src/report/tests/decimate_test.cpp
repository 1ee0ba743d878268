// The display decimation: every peak and dip of the stated size survives (checked against a
// brute-force definition on the full series), steps are drawn exactly, clouds keep their
// extent, and the point count is bounded.
#include "report/decimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace hevsim::report {
namespace {

// A sample i is a peak of size h when, going left and going right from it, the series falls
// to y[i] - h or below before it rises above y[i]; [a, b] is that window. Likewise a dip.
// Returns the extrema of the full series that the kept indices miss: those with no kept
// point of the same value inside their window.
std::vector<std::size_t> missed_extrema(const std::vector<double>& y, double h, const std::vector<std::size_t>& kept) {
  std::vector<bool> is_kept(y.size(), false);
  for (auto k : kept) is_kept[k] = true;
  std::vector<std::size_t> missed;
  for (int sign : {+1, -1}) {
    for (std::size_t i = 0; i < y.size(); ++i) {
      const double v = sign * y[i];
      std::size_t a = i, b = i;
      bool left = false, right = false;
      for (std::size_t k = i; k-- > 0;) {
        if (sign * y[k] > v) break;
        if (sign * y[k] <= v - h) { left = true, a = k; break; }
      }
      for (std::size_t k = i + 1; k < y.size(); ++k) {
        if (sign * y[k] > v) break;
        if (sign * y[k] <= v - h) { right = true, b = k; break; }
      }
      if (!left || !right) continue;
      bool found = false;
      for (std::size_t k = a; k <= b && !found; ++k) found = is_kept[k] && y[k] == y[i];
      if (!found) missed.push_back(i);
    }
  }
  return missed;
}

// A run-like signal: slow drive-cycle swings, noise, narrow spikes and dips, plateaus.
std::vector<double> signal(unsigned seed, std::size_t n) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> y(n);
  double walk = 0;
  for (std::size_t i = 0; i < n; ++i) {
    walk += noise(rng);
    const double t = static_cast<double>(i) * 0.1;
    y[i] = 30.0 * std::sin(t / 40.0) + walk + noise(rng);
    if (u(rng) < 0.004) y[i] += (u(rng) < 0.5 ? -1.0 : 1.0) * (10.0 + 30.0 * u(rng));  // one-sample spike
    if ((i / 700) % 5 == 3) y[i] = std::round(y[i] / 20.0) * 20.0;                       // plateaus (ties)
  }
  return y;
}

std::vector<double> times(std::size_t n) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 0.1 * static_cast<double>(i);
  return x;
}

double range_of(const std::vector<double>& y) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  return *hi - *lo;
}

TEST(Decimate, KeepsEveryExtremumOfTheStatedSize) {
  const std::size_t n = 6000;
  const auto x = times(n);
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    const auto y = signal(seed, n);
    const double h = display_min_swing_share * range_of(y);
    const auto kept = decimate_line(x, y, 500, h);
    EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
    EXPECT_EQ(kept.front(), 0u);
    EXPECT_EQ(kept.back(), n - 1);
    EXPECT_LT(kept.size(), n / 2) << "seed " << seed;
    EXPECT_EQ(missed_extrema(y, h, kept), std::vector<std::size_t>{}) << "seed " << seed;
    // The reports' own settings keep them too.
    EXPECT_EQ(missed_extrema(y, h, decimate_for_display(x, y)), std::vector<std::size_t>{}) << "seed " << seed;
  }
}

TEST(Decimate, LargestTriangleAloneLosesPeaksTheTurningPointsKeep) {
  // The checker can fail: without the turning points, LTTB (one point per bucket) drops one
  // of a spike and a dip that share a bucket.
  const std::size_t n = 6000;
  const auto x = times(n);
  const auto y = signal(7, n);
  const double h = display_min_swing_share * range_of(y);
  const auto lttb_only = decimate_line(x, y, 500, std::numeric_limits<double>::infinity());
  EXPECT_EQ(lttb_only.size(), 500u);
  EXPECT_FALSE(missed_extrema(y, h, lttb_only).empty());
  EXPECT_TRUE(missed_extrema(y, h, decimate_line(x, y, 500, h)).empty());
}

TEST(Decimate, TurningPointsAlternateAndSwingByTheStatedSize) {
  const auto y = signal(11, 4000);
  const double h = 5.0;
  const auto tp = turning_points(y, h);
  ASSERT_GT(tp.size(), 10u);
  for (std::size_t k = 1; k < tp.size(); ++k) {
    EXPECT_LT(tp[k - 1], tp[k]);
    EXPECT_GE(std::abs(y[tp[k]] - y[tp[k - 1]]), h) << k;
    if (k >= 2) {
      EXPECT_EQ(y[tp[k]] > y[tp[k - 1]], y[tp[k - 2]] > y[tp[k - 1]]) << "maxima and minima alternate at " << k;
    }
  }
}

TEST(Decimate, ShortSeriesAndGapsStay) {
  const std::vector<double> x{0, 1, 2, 3}, y{1, 5, 2, 4};
  EXPECT_EQ(decimate_line(x, y, 10, 1.0), (std::vector<std::size_t>{0, 1, 2, 3}));
  auto big = signal(3, 3000);
  big[1234] = std::numeric_limits<double>::quiet_NaN();  // a gap in the plot stays one
  const auto kept = decimate_for_display(times(3000), big);
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), std::size_t{1234}));
}

TEST(Decimate, StepsAreDrawnExactly) {
  std::vector<double> y;
  for (int i = 0; i < 5000; ++i) y.push_back(static_cast<double>((i / 137) % 5));
  const auto kept = decimate_steps(y);
  EXPECT_LT(kept.size(), 50u);
  // Drawn as "hv": each kept value holds until the next kept point.
  std::size_t k = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    while (k + 1 < kept.size() && kept[k + 1] <= i) ++k;
    EXPECT_EQ(y[kept[k]], y[i]) << i;
  }
}

TEST(Decimate, CloudKeepsItsExtentAndOnePointPerCell) {
  std::mt19937 rng(5);
  std::normal_distribution<double> d(0.0, 1.0);
  std::vector<double> x, y;
  for (int i = 0; i < 20000; ++i) x.push_back(d(rng)), y.push_back(d(rng) * 100.0);
  const std::size_t nx = 50, ny = 40;
  const auto kept = decimate_cloud(x, y, nx, ny);
  EXPECT_LE(kept.size(), nx * ny + 4);
  const auto has = [&](std::size_t i) { return std::binary_search(kept.begin(), kept.end(), i); };
  EXPECT_TRUE(has(static_cast<std::size_t>(std::max_element(x.begin(), x.end()) - x.begin())));
  EXPECT_TRUE(has(static_cast<std::size_t>(std::min_element(x.begin(), x.end()) - x.begin())));
  EXPECT_TRUE(has(static_cast<std::size_t>(std::max_element(y.begin(), y.end()) - y.begin())));
  EXPECT_TRUE(has(static_cast<std::size_t>(std::min_element(y.begin(), y.end()) - y.begin())));
  // Every occupied cell of the grid is drawn.
  const auto [x0, x1] = std::minmax_element(x.begin(), x.end());
  const auto [y0, y1] = std::minmax_element(y.begin(), y.end());
  auto cell = [&](std::size_t i) {
    const auto cx = std::min(nx - 1, static_cast<std::size_t>((x[i] - *x0) / (*x1 - *x0) * static_cast<double>(nx)));
    const auto cy = std::min(ny - 1, static_cast<std::size_t>((y[i] - *y0) / (*y1 - *y0) * static_cast<double>(ny)));
    return cx * ny + cy;
  };
  std::vector<bool> occupied(nx * ny, false), drawn(nx * ny, false);
  for (std::size_t i = 0; i < x.size(); ++i) occupied[cell(i)] = true;
  for (auto i : kept) drawn[cell(i)] = true;
  EXPECT_EQ(occupied, drawn);
}

}  // namespace
}  // namespace hevsim::report
