#include "report/decimate.h"

#include <algorithm>
#include <cmath>

namespace hevsim::report {

std::vector<std::size_t> turning_points(const std::vector<double>& y, double min_swing) {
  std::vector<std::size_t> out;
  if (!(min_swing > 0.0)) return out;
  std::size_t i = 0;
  while (i < y.size() && !std::isfinite(y[i])) ++i;
  if (i == y.size()) return out;
  std::size_t hi = i, lo = i;
  int dir = 0;  // 0 not known yet, +1 following a rise (candidate maximum hi), -1 a fall (candidate minimum lo)
  for (; i < y.size(); ++i) {
    const double v = y[i];
    if (!std::isfinite(v)) continue;
    if (dir >= 0 && v > y[hi]) hi = i;
    if (dir <= 0 && v < y[lo]) lo = i;
    if (dir >= 0 && y[hi] - v >= min_swing) {
      out.push_back(hi);  // fallen far enough from it: hi was a maximum
      dir = -1;
      lo = i;
    } else if (dir <= 0 && v - y[lo] >= min_swing) {
      out.push_back(lo);
      dir = +1;
      hi = i;
    }
  }
  return out;
}

namespace {

// Largest-triangle-three-buckets: the first and the last point, and in each of max_points - 2
// buckets the point that spans the largest triangle with the point kept before it and the
// mean of the next bucket.
std::vector<std::size_t> lttb(const std::vector<double>& x, const std::vector<double>& y, std::size_t max_points) {
  const std::size_t n = x.size();
  std::vector<std::size_t> out;
  if (n <= max_points) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  const std::size_t buckets = max_points - 2;
  const double every = static_cast<double>(n - 2) / static_cast<double>(buckets);
  auto edge = [&](std::size_t b) { return std::min(n - 1, static_cast<std::size_t>(std::floor(static_cast<double>(b) * every)) + 1); };
  std::size_t a = 0;
  out.push_back(0);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = edge(b), hi = edge(b + 1);
    const std::size_t next_lo = hi, next_hi = b + 1 == buckets ? n : edge(b + 2);
    double ax = 0, ay = 0, count = 0;
    for (std::size_t j = next_lo; j < next_hi; ++j)
      if (std::isfinite(y[j])) ax += x[j], ay += y[j], count += 1;
    if (count > 0) ax /= count, ay /= count;
    else ax = x[n - 1], ay = std::isfinite(y[n - 1]) ? y[n - 1] : 0.0;
    std::size_t best = lo;
    double best_area = -1;
    for (std::size_t j = lo; j < hi; ++j) {
      if (!std::isfinite(y[j])) continue;
      const double area = std::abs((x[a] - ax) * (y[j] - y[a]) - (x[a] - x[j]) * (ay - y[a]));
      if (area > best_area) best_area = area, best = j;
    }
    out.push_back(best);
    a = best;
  }
  out.push_back(n - 1);
  return out;
}

void sort_unique(std::vector<std::size_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

std::vector<std::size_t> decimate_line(const std::vector<double>& x, const std::vector<double>& y, std::size_t max_points,
                                       double min_swing) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n <= max_points || max_points < 3) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  auto out = lttb(x, y, max_points);
  const auto turns = turning_points(y, min_swing);
  out.insert(out.end(), turns.begin(), turns.end());
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(y[i])) out.push_back(i);
  sort_unique(out);
  return out;
}

std::vector<std::size_t> decimate_for_display(const std::vector<double>& x, const std::vector<double>& y) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : y)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  const double range = hi > lo ? hi - lo : 0.0;
  return decimate_line(x, y, display_points, display_min_swing_share * range);
}

std::vector<std::size_t> decimate_steps(const std::vector<double>& y) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < y.size(); ++i)
    if (i == 0 || i + 1 == y.size() || !(y[i] == y[i - 1])) out.push_back(i);
  return out;
}

std::vector<std::size_t> decimate_cloud(const std::vector<double>& x, const std::vector<double>& y, std::size_t nx,
                                        std::size_t ny) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n <= nx + ny) {  // small already
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  std::size_t ix0 = n, ix1 = n, iy0 = n, iy1 = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    if (x[i] < x0) x0 = x[i], ix0 = i;
    if (x[i] > x1) x1 = x[i], ix1 = i;
    if (y[i] < y0) y0 = y[i], iy0 = i;
    if (y[i] > y1) y1 = y[i], iy1 = i;
  }
  std::vector<std::size_t> out;
  if (ix0 == n) return out;  // nothing finite to draw
  auto cell = [](double v, double lo, double hi, std::size_t cells) {
    if (!(hi > lo)) return std::size_t{0};
    return std::min(cells - 1, static_cast<std::size_t>((v - lo) / (hi - lo) * static_cast<double>(cells)));
  };
  std::vector<bool> used(nx * ny, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const std::size_t c = cell(x[i], x0, x1, nx) * ny + cell(y[i], y0, y1, ny);
    if (!used[c]) used[c] = true, out.push_back(i);
  }
  out.insert(out.end(), {ix0, ix1, iy0, iy1});
  sort_unique(out);
  return out;
}

std::vector<double> pick(const std::vector<double>& v, const std::vector<std::size_t>& idx) {
  std::vector<double> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(v[i]);
  return out;
}

}  // namespace hevsim::report
