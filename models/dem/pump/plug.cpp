#include "models/dem/pump/plug.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <random>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

namespace {

// Uniform in [0, 1) from 53 random bits (same sequence on every platform for a seed).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// A uniform cell grid over the plug's bounding box, rebuilt each sweep.
class CellGrid {
 public:
  CellGrid(double cell, double length, double radius) : cell_(cell), radius_(radius) {
    nx_ = std::max(1, static_cast<int>(std::ceil(length / cell)));
    ny_ = std::max(1, static_cast<int>(std::ceil(2 * radius / cell)));
    heads_.assign(static_cast<size_t>(nx_) * ny_ * ny_, -1);
  }
  void build(const std::vector<PlugParticle>& p) {
    std::fill(heads_.begin(), heads_.end(), -1);
    next_.assign(p.size(), -1);
    for (size_t i = 0; i < p.size(); ++i) {
      const int c = index(cx(p[i].position.x), cy(p[i].position.y), cy(p[i].position.z));
      next_[i] = heads_[c];
      heads_[c] = static_cast<int>(i);
    }
  }
  // Calls f(j) for every particle j in the cells the ball (centre, reach) touches.
  template <class F>
  void for_each_near(const Vec3& centre, double reach, F&& f) const {
    const int x0 = cx(centre.x - reach), x1 = cx(centre.x + reach);
    const int y0 = cy(centre.y - reach), y1 = cy(centre.y + reach);
    const int z0 = cy(centre.z - reach), z1 = cy(centre.z + reach);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y)
        for (int z = z0; z <= z1; ++z)
          for (int j = heads_[index(x, y, z)]; j >= 0; j = next_[j]) f(j);
  }

 private:
  int clamp(int v, int n) const { return std::min(std::max(v, 0), n - 1); }
  int cx(double x) const { return clamp(static_cast<int>(std::floor(x / cell_)), nx_); }
  int cy(double y) const { return clamp(static_cast<int>(std::floor((y + radius_) / cell_)), ny_); }
  int index(int x, int y, int z) const { return (x * ny_ + y) * ny_ + z; }
  double cell_, radius_;
  int nx_ = 1, ny_ = 1;
  std::vector<int> heads_, next_;
};

// Puts a sphere back inside the segment (radial and axial limits for its radius).
double confine(Vec3& p, double r, double pipe_radius, double length) {
  p.x = std::min(std::max(p.x, r), length - r);
  const double limit = pipe_radius - r;
  const double rho = std::hypot(p.y, p.z);
  if (rho > limit && rho > 0) {
    p.y *= limit / rho;
    p.z *= limit / rho;
    return rho - limit;
  }
  return 0.0;
}

}  // namespace

double max_pair_overlap_fraction(const std::vector<PlugParticle>& particles) {
  if (particles.empty()) return 0;
  double r_max = 0, x_max = 0, rho_max = 0;
  for (const auto& p : particles) {
    r_max = std::max(r_max, p.radius_m);
    x_max = std::max(x_max, p.position.x);
    rho_max = std::max(rho_max, std::hypot(p.position.y, p.position.z) + p.radius_m);
  }
  CellGrid grid(2 * r_max, x_max + r_max, rho_max);
  grid.build(particles);
  double worst = 0;
  for (size_t i = 0; i < particles.size(); ++i) {
    const auto& a = particles[i];
    grid.for_each_near(a.position, a.radius_m + r_max, [&](int j) {
      if (j <= static_cast<int>(i)) return;
      const auto& b = particles[j];
      const double overlap = a.radius_m + b.radius_m - norm(a.position - b.position);
      if (overlap > 0) worst = std::max(worst, overlap / std::min(a.radius_m, b.radius_m));
    });
  }
  return worst;
}

Plug generate_plug(const PlugSpec& spec) {
  if (spec.classes.size() != spec.counts.size())
    throw std::invalid_argument("generate_plug: one count per class is needed");
  std::mt19937_64 rng(spec.seed);
  Plug plug;
  double r_max = 0, r_min = 1e300, volume = 0;
  for (size_t c = 0; c < spec.classes.size(); ++c) {
    const double r = 0.5 * spec.classes[c].diameter_m;
    if (spec.counts[c] <= 0) continue;
    if (r >= spec.pipe_radius_m || 2 * r >= spec.length_m)
      throw InfeasibleError(fmt::format("a {:.1f} mm particle does not fit a plug of {:.0f} mm x {:.0f} mm",
                                        units::m_to_mm(2 * r), units::m_to_mm(2 * spec.pipe_radius_m),
                                        units::m_to_mm(spec.length_m)));
    r_max = std::max(r_max, r);
    r_min = std::min(r_min, r);
    for (long k = 0; k < spec.counts[c]; ++k) {
      PlugParticle p;
      p.radius_m = r;
      p.class_index = static_cast<int>(c);
      p.kind = spec.classes[c].kind;
      plug.particles.push_back(p);
      volume += 4.0 / 3.0 * units::pi * r * r * r;
    }
  }
  auto& ps = plug.particles;
  const double segment = units::pi * spec.pipe_radius_m * spec.pipe_radius_m * spec.length_m;
  plug.solid_fraction = volume / segment;
  if (ps.empty()) return plug;
  if (plug.solid_fraction > 0.64)
    throw InfeasibleError(fmt::format("a solid fraction of {:.3f} is above random close packing; "
                                      "ask for fewer particles",
                                      plug.solid_fraction));
  // Random order of classes in memory, so that no class is favoured by the Gauss-Seidel sweep.
  for (size_t i = ps.size() - 1; i > 0; --i) {
    const size_t j = static_cast<size_t>(uniform01(rng) * static_cast<double>(i + 1));
    std::swap(ps[i], ps[std::min(j, i)]);
  }
  // Uniform centres in the pipe (area-uniform radius: sqrt of a uniform).
  for (auto& p : ps) {
    const double reach = std::max(spec.pipe_radius_m - p.radius_m, 0.0);
    const double rho = reach * std::sqrt(uniform01(rng));
    const double theta = 2 * units::pi * uniform01(rng);
    p.position = {p.radius_m + (spec.length_m - 2 * p.radius_m) * uniform01(rng), rho * std::cos(theta),
                  rho * std::sin(theta)};
  }
  // Cell size about the smallest diameter, searching as far as r_i + r_max: small spheres look at
  // few cells, large ones at more.
  const double cell = std::max(2 * r_min, 0.5 * r_max);
  CellGrid grid(cell, spec.length_m, spec.pipe_radius_m);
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
            "the plug packing did not converge: after {} sweeps the radii reached {:.3f} of full "
            "size with overlaps up to {:.3f} of a radius (solid fraction {:.3f} asked); ask for a "
            "lower --solid-fraction",
            spec.max_sweeps, scale, worst, plug.solid_fraction));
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
          const double va = a.radius_m * a.radius_m * a.radius_m;
          const double vb = b.radius_m * b.radius_m * b.radius_m;
          // Over-relaxed (1.8 x the overlap): measured on B1 plugs at solid fraction 0.55-0.60,
          // 1.0 needs 5-7 times more sweeps, 1.9 is near the edge, 2.3 oscillates.
          const double push = 1.8 * overlap;
          a.position += n * (push * vb / (va + vb));
          b.position -= n * (push * va / (va + vb));
        });
      }
      for (auto& p : ps) confine(p.position, p.radius_m, spec.pipe_radius_m, spec.length_m);
    } while (worst > stage_tolerance ||
             (scale >= 1.0 && max_pair_overlap_fraction(ps) > spec.overlap_tolerance));
    if (scale >= 1.0) break;
    scale = std::min(1.0, scale + 0.01);
  }
  plug.sweeps = sweeps;
  plug.max_overlap_fraction = max_pair_overlap_fraction(ps);
  plug.max_wall_penetration_m = -1e300;
  for (const auto& p : ps)
    plug.max_wall_penetration_m =
        std::max(plug.max_wall_penetration_m, std::hypot(p.position.y, p.position.z) + p.radius_m - spec.pipe_radius_m);
  return plug;
}

}  // namespace pumpsim::dem
