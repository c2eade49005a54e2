#include "models/dem/slump/measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

#include "src/core/geometry.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

HeapBulk heap_bulk(const std::vector<Vec3>& positions, const std::vector<double>& radii, double cell_m,
                   double core_radius_m) {
  HeapBulk b;
  if (positions.empty() || !(cell_m > 0)) return b;
  using Key = std::pair<long, long>;
  const auto cell_of = [&](double v) { return static_cast<long>(std::floor(v / cell_m)); };
  std::map<Key, double> top;  // cell -> highest surface above its centre
  double d_max = 0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const Vec3& x = positions[k];
    const double r = radii[k];
    d_max = std::max(d_max, 2 * r);
    b.solid_volume_m3 += sphere_volume_of_radius(r);
    for (long i = cell_of(x.x - r); i <= cell_of(x.x + r); ++i)
      for (long j = cell_of(x.y - r); j <= cell_of(x.y + r); ++j) {
        const double dx = (static_cast<double>(i) + 0.5) * cell_m - x.x, dy = (static_cast<double>(j) + 0.5) * cell_m - x.y;
        const double rho2 = dx * dx + dy * dy;
        if (rho2 >= r * r) continue;
        const double h = x.z + std::sqrt(r * r - rho2);
        auto [it, fresh] = top.emplace(Key{i, j}, h);
        if (!fresh) it->second = std::max(it->second, h);
      }
  }
  for (const auto& [cell, h] : top) b.envelope_volume_m3 += std::max(h, 0.0) * cell_m * cell_m;
  // The core: spheres hashed in cubes one largest diameter wide; each lattice point (the cells'
  // centres, then every cell_m upwards) tested against the spheres of its cube's neighbours.
  std::map<std::tuple<long, long, long>, std::vector<std::size_t>> cubes;
  const auto cube_of = [&](double v) { return static_cast<long>(std::floor(v / d_max)); };
  for (std::size_t k = 0; k < positions.size(); ++k)
    cubes[{cube_of(positions[k].x), cube_of(positions[k].y), cube_of(positions[k].z)}].push_back(k);
  // Every column of the core, covered by a sphere's footprint or not, up to the highest surface
  // within half a largest diameter (the local surface where a gap between spheres lies below it).
  long inside = 0;
  const long reach = static_cast<long>(std::ceil(0.5 * d_max / cell_m));
  const long span = static_cast<long>(std::ceil(core_radius_m / cell_m));
  for (long ic = -span; ic <= span; ++ic)
    for (long jc = -span; jc <= span; ++jc) {
      const double px = (static_cast<double>(ic) + 0.5) * cell_m, py = (static_cast<double>(jc) + 0.5) * cell_m;
      if (std::hypot(px, py) >= core_radius_m) continue;
      double h = 0;
      for (long i = ic - reach; i <= ic + reach; ++i)
        for (long j = jc - reach; j <= jc + reach; ++j) {
          const auto it = top.find(Key{i, j});
          if (it != top.end()) h = std::max(h, it->second);
        }
      for (double pz = d_max + 0.5 * cell_m; pz < h - d_max; pz += cell_m) {
        ++b.core_points;
        bool hit = false;
        const long ci = cube_of(px), cj = cube_of(py), ck = cube_of(pz);
        for (long a = ci - 1; a <= ci + 1 && !hit; ++a)
          for (long bb = cj - 1; bb <= cj + 1 && !hit; ++bb)
            for (long c = ck - 1; c <= ck + 1 && !hit; ++c) {
              const auto it = cubes.find({a, bb, c});
              if (it == cubes.end()) continue;
              for (std::size_t k : it->second) {
                const Vec3 d = positions[k] - Vec3{px, py, pz};
                if (dot(d, d) < radii[k] * radii[k]) {
                  hit = true;
                  break;
                }
              }
            }
        inside += hit;
      }
    }
  b.core_solid_fraction = b.core_points > 0 ? static_cast<double>(inside) / static_cast<double>(b.core_points) : 0;
  return b;
}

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
  // The highest point: the highest column top near the axis that stands at most half a column
  // above the highest of its eight neighbours (a sphere perched alone on the heap stands a whole
  // diameter above them and is passed over, as a ruler laid on the concrete would pass it).
  double highest = 0;
  for (const auto& [key, top] : column_top) {
    const double cx = (static_cast<double>(key.first) + 0.5) * c, cy = (static_cast<double>(key.second) + 0.5) * c;
    if (std::hypot(cx, cy) > g.axis_radius_m || top <= highest) continue;
    double neighbours = -1;  // none occupied: nothing it could be perched on
    for (long di = -1; di <= 1; ++di)
      for (long dj = -1; dj <= 1; ++dj) {
        if (di == 0 && dj == 0) continue;
        const auto it = column_top.find({key.first + di, key.second + dj});
        if (it != column_top.end()) neighbours = std::max(neighbours, it->second);
      }
    if (neighbours < 0 || top <= neighbours + 0.5 * c) highest = top;
  }
  return highest;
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
  f.diameter_by_angle_m.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double theta = units::pi * i / n;
    const double d = spread_diameter_m(positions, radii, g, theta);
    f.diameter_by_angle_m.push_back(d);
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
