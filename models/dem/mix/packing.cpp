#include "models/dem/mix/packing.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <random>
#include <stdexcept>

#include "src/core/errors.hpp"
#include "src/core/geometry.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

namespace {

// Uniform in [0, 1) from 53 random bits (the same sequence on every platform for a seed).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// A uniform cell grid over a bounding box (indices clamped, so points outside still land in the
// border cells), rebuilt each sweep.
class CellGrid {
 public:
  CellGrid(double cell, const Vec3& lower, const Vec3& upper) : cell_(cell), lower_(lower) {
    n_[0] = cells(upper.x - lower.x);
    n_[1] = cells(upper.y - lower.y);
    n_[2] = cells(upper.z - lower.z);
    heads_.assign(static_cast<size_t>(n_[0]) * n_[1] * n_[2], -1);
  }
  void build(const std::vector<PackedSphere>& s) {
    std::fill(heads_.begin(), heads_.end(), -1);
    next_.assign(s.size(), -1);
    for (size_t i = 0; i < s.size(); ++i) {
      const Vec3& p = s[i].position;
      const int c = index(coord(p.x, 0), coord(p.y, 1), coord(p.z, 2));
      next_[i] = heads_[c];
      heads_[c] = static_cast<int>(i);
    }
  }
  // Calls f(j) for every sphere j in the cells the ball (centre, reach) touches.
  template <class F>
  void for_each_near(const Vec3& centre, double reach, F&& f) const {
    const int x0 = coord(centre.x - reach, 0), x1 = coord(centre.x + reach, 0);
    const int y0 = coord(centre.y - reach, 1), y1 = coord(centre.y + reach, 1);
    const int z0 = coord(centre.z - reach, 2), z1 = coord(centre.z + reach, 2);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y)
        for (int z = z0; z <= z1; ++z)
          for (int j = heads_[index(x, y, z)]; j >= 0; j = next_[j]) f(j);
  }

 private:
  int cells(double extent) const { return std::max(1, static_cast<int>(std::ceil(extent / cell_))); }
  int coord(double v, int axis) const {
    const double origin = axis == 0 ? lower_.x : axis == 1 ? lower_.y : lower_.z;
    const int c = static_cast<int>(std::floor((v - origin) / cell_));
    return std::min(std::max(c, 0), n_[axis] - 1);
  }
  int index(int x, int y, int z) const { return (x * n_[1] + y) * n_[2] + z; }
  double cell_;
  Vec3 lower_;
  int n_[3] = {1, 1, 1};
  std::vector<int> heads_, next_;
};

}  // namespace

PackingRegion frustum_region(double bottom_radius, double top_radius, double height) {
  if (!(bottom_radius > 0 && top_radius > 0 && height > 0))
    throw std::invalid_argument("frustum_region: radii and height must be > 0");
  PackingRegion region;
  const double r_max = std::max(bottom_radius, top_radius);
  region.lower = {-r_max, -r_max, 0};
  region.upper = {r_max, r_max, height};
  region.volume_m3 = units::pi * height / 3.0 *
                     (bottom_radius * bottom_radius + bottom_radius * top_radius + top_radius * top_radius);
  // cos a of the half-angle a, tan a = (R_b - R_t) / h
  const double cos_a = height / std::hypot(height, bottom_radius - top_radius);
  auto radius_at = [=](double z) { return bottom_radius + (top_radius - bottom_radius) * z / height; };
  region.contains = [=](const Vec3& c, double r) {
    if (c.z < r || c.z > height - r) return false;
    return (radius_at(c.z) - std::hypot(c.x, c.y)) * cos_a >= r;
  };
  region.confine = [=](Vec3& c, double r) {
    c.z = std::min(std::max(c.z, r), std::max(r, height - r));
    const double limit = std::max(0.0, radius_at(c.z) - r / cos_a);
    const double rho = std::hypot(c.x, c.y);
    if (rho > limit && rho > 0) {
      c.x *= limit / rho;
      c.y *= limit / rho;
    }
  };
  return region;
}

double max_overlap_fraction(const std::vector<PackedSphere>& spheres) {
  if (spheres.empty()) return 0;
  double r_max = 0;
  Vec3 lo = spheres[0].position, hi = spheres[0].position;
  for (const auto& s : spheres) {
    r_max = std::max(r_max, s.radius_m);
    lo = {std::min(lo.x, s.position.x), std::min(lo.y, s.position.y), std::min(lo.z, s.position.z)};
    hi = {std::max(hi.x, s.position.x), std::max(hi.y, s.position.y), std::max(hi.z, s.position.z)};
  }
  CellGrid grid(2 * r_max, lo, hi);
  grid.build(spheres);
  double worst = 0;
  for (size_t i = 0; i < spheres.size(); ++i) {
    const auto& a = spheres[i];
    grid.for_each_near(a.position, a.radius_m + r_max, [&](int j) {
      if (j <= static_cast<int>(i)) return;
      const auto& b = spheres[j];
      const double overlap = a.radius_m + b.radius_m - norm(a.position - b.position);
      if (overlap > 0) worst = std::max(worst, overlap / std::min(a.radius_m, b.radius_m));
    });
  }
  return worst;
}

Packing pack_region(const PackingSpec& spec) {
  if (spec.classes.size() != spec.counts.size())
    throw std::invalid_argument("pack_region: one count per class is needed");
  const PackingRegion& region = spec.region;
  if (!region.contains || !region.confine || !(region.volume_m3 > 0))
    throw std::invalid_argument("pack_region: the region needs contains, confine and a volume");
  std::mt19937_64 rng(spec.seed);
  Packing packing;
  double r_max = 0, r_min = 1e300, volume = 0;
  const Vec3 centre = 0.5 * (region.lower + region.upper);
  for (size_t c = 0; c < spec.classes.size(); ++c) {
    if (spec.counts[c] <= 0) continue;
    const double r = 0.5 * spec.classes[c].diameter_m;
    Vec3 probe = centre;
    region.confine(probe, r);
    if (!region.contains(probe, r))
      throw InfeasibleError(fmt::format("a {:.1f} mm particle does not fit the region to fill",
                                        units::m_to_mm(2 * r)));
    r_max = std::max(r_max, r);
    r_min = std::min(r_min, r);
    for (long k = 0; k < spec.counts[c]; ++k) {
      PackedSphere s;
      s.radius_m = r;
      s.class_index = static_cast<int>(c);
      s.kind = spec.classes[c].kind;
      packing.spheres.push_back(s);
      volume += sphere_volume_of_radius(r);
    }
  }
  auto& ps = packing.spheres;
  packing.solid_fraction = volume / region.volume_m3;
  if (ps.empty()) return packing;
  if (packing.solid_fraction > 0.64)
    throw InfeasibleError(fmt::format("a solid fraction of {:.3f} is above random close packing; "
                                      "ask for fewer particles",
                                      packing.solid_fraction));
  // Random order in memory, so that no class is favoured by the Gauss-Seidel sweep.
  for (size_t i = ps.size() - 1; i > 0; --i) {
    const size_t j = static_cast<size_t>(uniform01(rng) * static_cast<double>(i + 1));
    std::swap(ps[i], ps[std::min(j, i)]);
  }
  // Uniform centres: the region's draw, or rejection in the bounding box for the starting (scaled)
  // radius.
  const Vec3 span = region.upper - region.lower;
  const std::function<double()> uniform = [&rng] { return uniform01(rng); };
  for (auto& s : ps) {
    if (region.draw) {
      s.position = region.draw(uniform, s.radius_m);
      continue;
    }
    const double r0 = s.radius_m * spec.initial_scale;
    Vec3 p;
    int tries = 0;
    do {
      p = {region.lower.x + span.x * uniform01(rng), region.lower.y + span.y * uniform01(rng),
           region.lower.z + span.z * uniform01(rng)};
    } while (!region.contains(p, r0) && ++tries < 10000);
    region.confine(p, r0);
    s.position = p;
  }
  const double cell = std::max(2 * r_min, 0.5 * r_max);
  CellGrid grid(cell, region.lower, region.upper);
  std::vector<double> full_radius(ps.size());
  for (size_t i = 0; i < ps.size(); ++i) full_radius[i] = ps[i].radius_m;

  double scale = spec.initial_scale;
  int sweeps = 0;
  double worst = 0;
  while (true) {
    for (size_t i = 0; i < ps.size(); ++i) ps[i].radius_m = full_radius[i] * scale;
    const double stage_tolerance = scale < 1.0 ? 4 * spec.overlap_tolerance : spec.overlap_tolerance;
    do {
      if (++sweeps > spec.max_sweeps)
        throw InfeasibleError(fmt::format(
            "the {} did not converge: after {} sweeps the radii reached {:.3f} of full size with "
            "overlaps up to {:.3f} of a radius (solid fraction {:.3f} asked); {}",
            spec.what, spec.max_sweeps, scale, worst, packing.solid_fraction, spec.remedy));
      grid.build(ps);
      worst = 0;
      for (size_t i = 0; i < ps.size(); ++i) {
        auto& a = ps[i];
        grid.for_each_near(a.position, a.radius_m + r_max * scale, [&](int j) {
          if (j <= static_cast<int>(i)) return;
          auto& b = ps[j];
          const Vec3 d = a.position - b.position;
          const double dist = norm(d);
          const double overlap = a.radius_m + b.radius_m - dist;
          if (overlap <= 0) return;
          worst = std::max(worst, overlap / std::min(a.radius_m, b.radius_m));
          const Vec3 n = dist > 0 ? d * (1.0 / dist) : Vec3{1, 0, 0};
          const double va = a.radius_m * a.radius_m * a.radius_m;  // volumes: 4 pi / 3 cancels
          const double vb = b.radius_m * b.radius_m * b.radius_m;
          const double push = spec.relaxation * overlap;
          a.position += n * (push * vb / (va + vb));
          b.position -= n * (push * va / (va + vb));
        });
      }
      for (auto& s : ps) region.confine(s.position, s.radius_m);
    } while (worst > stage_tolerance ||
             (scale >= 1.0 && max_overlap_fraction(ps) > spec.overlap_tolerance));
    if (scale >= 1.0) break;
    scale = std::min(1.0, scale + 0.01);
  }
  packing.sweeps = sweeps;
  packing.max_overlap_fraction = max_overlap_fraction(ps);
  return packing;
}

}  // namespace pumpsim::dem
