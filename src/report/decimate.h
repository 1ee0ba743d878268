#pragma once
// Fewer points for display, with the shape kept: a report draws a 12 000-sample run in about
// a thousand points per trace, while the CSV, JSON and .mat exports keep every sample.
//
// - A time-series line: largest-triangle-three-buckets (LTTB, Steinarsson 2013) down to
//   `max_points`, plus every turning point whose swing to the neighbouring turning points is
//   at least `min_swing` (so no peak or dip of that size is lost), plus the first and the
//   last point and any non-finite value (a gap stays a gap).
// - A step line (Plotly's line shape "hv": modes, states): the points where the value
//   changes, which draws exactly the same steps.
// - A cloud of operating points: one point per cell of a grid over the cloud's extent, plus
//   the points at its extremes (the envelope of the cloud is what a reader checks).
#include <cstddef>
#include <vector>

namespace hevsim::report {

// The reports' settings: a time series keeps every turning point that swings by 1 % of the
// trace's range (max - min) or more.
inline constexpr std::size_t display_points = 1000;
inline constexpr double display_min_swing_share = 0.01;
inline constexpr std::size_t cloud_grid_x = 240, cloud_grid_y = 120;

// Turning points of y that swing by at least min_swing (a zig-zag filter): alternating maxima
// and minima, each min_swing or more above (below) the neighbouring minima (maxima).
std::vector<std::size_t> turning_points(const std::vector<double>& y, double min_swing);

// Indices to draw of a line (x rising), sorted and unique. max_points >= 3.
std::vector<std::size_t> decimate_line(const std::vector<double>& x, const std::vector<double>& y, std::size_t max_points,
                                       double min_swing);
// decimate_line with the reports' settings (min_swing from the trace's range).
std::vector<std::size_t> decimate_for_display(const std::vector<double>& x, const std::vector<double>& y);

// Indices of a step line where the value changes (with the first and the last).
std::vector<std::size_t> decimate_steps(const std::vector<double>& y);

// Indices of a cloud, one per occupied cell of an nx x ny grid over its extent, with the
// points of smallest and largest x and y; sorted.
std::vector<std::size_t> decimate_cloud(const std::vector<double>& x, const std::vector<double>& y, std::size_t nx,
                                        std::size_t ny);

// The values at the indices.
std::vector<double> pick(const std::vector<double>& v, const std::vector<std::size_t>& idx);

}  // namespace hevsim::report
