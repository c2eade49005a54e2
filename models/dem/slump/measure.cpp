#include "models/dem/slump/measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "src/core/units.hpp"

namespace pumpsim::dem {

SlumpGauge gauge_for(const std::vector<double>& radii, double axis_radius_m) {
  double d_max = 0;
  for (double r : radii) d_max = std::max(d_max, 2 * r);
  SlumpGauge g;
  g.axis_radius_m = axis_radius_m;
  g.column_m = d_max;
  g.strip_half_width_m = d_max;
  g.gap_m = d_max;
  return g;
}

double top_height_m(const std::vector<Vec3>& positions, const std::vector<double>& radii, const SlumpGauge& g) {
  // Column (i, j) covers [i c, (i + 1) c) x [j c, (j + 1) c) relative to the axis.
  std::map<std::pair<long, long>, double> column_top;
  const double c = g.column_m;
  const double reach = g.axis_radius_m + c;  // a column centre within axis_radius
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const double dx = positions[k].x - g.axis_x_m, dy = positions[k].y - g.axis_y_m;
    if (std::fabs(dx) > reach || std::fabs(dy) > reach) continue;
    const auto key = std::make_pair(static_cast<long>(std::floor(dx / c)), static_cast<long>(std::floor(dy / c)));
    const double top = positions[k].z + radii[k];
    auto it = column_top.find(key);
    if (it == column_top.end()) column_top.emplace(key, top);
    else it->second = std::max(it->second, top);
  }
  std::vector<double> tops;
  for (const auto& [key, top] : column_top) {
    const double cx = (static_cast<double>(key.first) + 0.5) * c, cy = (static_cast<double>(key.second) + 0.5) * c;
    if (std::hypot(cx, cy) <= g.axis_radius_m) tops.push_back(top);
  }
  if (tops.empty()) return 0;
  std::sort(tops.begin(), tops.end());
  const std::size_t n = tops.size();
  return n % 2 ? tops[n / 2] : 0.5 * (tops[n / 2 - 1] + tops[n / 2]);
}

namespace {
// The edge of the continuous mass on one side: intervals [inner, outer] of distance from the
// axis, walked outwards from 0.
double continuous_edge(std::vector<std::pair<double, double>>& intervals, double gap) {
  std::sort(intervals.begin(), intervals.end());
  double edge = 0;
  for (const auto& [inner, outer] : intervals) {
    if (inner > edge + gap) break;
    edge = std::max(edge, outer);
  }
  return edge;
}
}  // namespace

double spread_diameter_m(const std::vector<Vec3>& positions, const std::vector<double>& radii,
                         const SlumpGauge& g, double theta_rad) {
  const double ux = std::cos(theta_rad), uy = std::sin(theta_rad);
  std::vector<std::pair<double, double>> plus, minus;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const double dx = positions[k].x - g.axis_x_m, dy = positions[k].y - g.axis_y_m;
    const double s = dx * ux + dy * uy, t = -dx * uy + dy * ux;
    if (std::fabs(t) > g.strip_half_width_m) continue;
    const double r = radii[k];
    if (s + r > 0) plus.emplace_back(std::max(0.0, s - r), s + r);
    if (s - r < 0) minus.emplace_back(std::max(0.0, -s - r), -s + r);
  }
  return continuous_edge(plus, g.gap_m) + continuous_edge(minus, g.gap_m);
}

SlumpFlow slump_flow(const std::vector<Vec3>& positions, const std::vector<double>& radii, const SlumpGauge& g) {
  SlumpFlow f;
  const int n = std::max(1, static_cast<int>(std::lround(180.0 / g.angle_step_deg)));
  for (int i = 0; i < n; ++i) {
    const double theta = units::pi * i / n;
    const double d = spread_diameter_m(positions, radii, g, theta);
    if (d > f.largest_m) {
      f.largest_m = d;
      f.largest_angle_rad = theta;
    }
  }
  f.perpendicular_m = spread_diameter_m(positions, radii, g, f.largest_angle_rad + 0.5 * units::pi);
  f.mean_m = 0.5 * (f.largest_m + f.perpendicular_m);
  return f;
}

HeightProfile height_profile(const std::vector<Vec3>& positions, const std::vector<double>& radii,
                             const SlumpGauge& g, double theta_rad, double half_length_m, double bin_m) {
  HeightProfile p;
  const long bins = std::max(1L, static_cast<long>(std::ceil(2 * half_length_m / bin_m)));
  p.s_m.resize(bins);
  p.height_m.assign(bins, std::numeric_limits<double>::quiet_NaN());
  for (long b = 0; b < bins; ++b) p.s_m[b] = -half_length_m + (static_cast<double>(b) + 0.5) * bin_m;
  const double ux = std::cos(theta_rad), uy = std::sin(theta_rad);
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const double dx = positions[k].x - g.axis_x_m, dy = positions[k].y - g.axis_y_m;
    const double s = dx * ux + dy * uy, t = -dx * uy + dy * ux;
    if (std::fabs(t) > g.strip_half_width_m) continue;
    const long b = static_cast<long>(std::floor((s + half_length_m) / bin_m));
    if (b < 0 || b >= bins) continue;
    const double top = positions[k].z + radii[k];
    if (std::isnan(p.height_m[b]) || top > p.height_m[b]) p.height_m[b] = top;
  }
  return p;
}

}  // namespace pumpsim::dem
