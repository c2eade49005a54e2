#include "models/dem/pump/plug.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

namespace {

// The pipe segment as a packing region: axis +x from 0 to `length`, radius `radius`.
PackingRegion pipe_region(double radius, double length) {
  PackingRegion region;
  region.lower = {0, -radius, -radius};
  region.upper = {length, radius, radius};
  region.volume_m3 = units::pi * radius * radius * length;
  region.contains = [=](const Vec3& c, double r) {
    return c.x >= r && c.x <= length - r && std::hypot(c.y, c.z) <= radius - r;
  };
  region.confine = [=](Vec3& c, double r) {
    c.x = std::min(std::max(c.x, r), length - r);
    const double limit = radius - r;
    const double rho = std::hypot(c.y, c.z);
    if (rho > limit && rho > 0) {
      c.y *= limit / rho;
      c.z *= limit / rho;
    }
  };
  // Uniform in the pipe for the full radius (area-uniform radius: sqrt of a uniform).
  region.draw = [=](const std::function<double()>& uniform01, double r) {
    const double reach = std::max(radius - r, 0.0);
    const double rho = reach * std::sqrt(uniform01());
    const double theta = 2 * units::pi * uniform01();
    return Vec3{r + (length - 2 * r) * uniform01(), rho * std::cos(theta), rho * std::sin(theta)};
  };
  return region;
}

}  // namespace

Plug generate_plug(const PlugSpec& spec) {
  if (spec.classes.size() != spec.counts.size())
    throw std::invalid_argument("generate_plug: one count per class is needed");
  for (size_t c = 0; c < spec.classes.size(); ++c) {
    const double r = 0.5 * spec.classes[c].diameter_m;
    if (spec.counts[c] > 0 && (r >= spec.pipe_radius_m || 2 * r >= spec.length_m))
      throw InfeasibleError(fmt::format("a {:.1f} mm particle does not fit a plug of {:.0f} mm x {:.0f} mm",
                                        units::m_to_mm(2 * r), units::m_to_mm(2 * spec.pipe_radius_m),
                                        units::m_to_mm(spec.length_m)));
  }
  PackingSpec packing;
  packing.region = pipe_region(spec.pipe_radius_m, spec.length_m);
  packing.classes = spec.classes;
  packing.counts = spec.counts;
  packing.seed = spec.seed;
  packing.overlap_tolerance = spec.overlap_tolerance;
  packing.initial_scale = spec.initial_scale;
  packing.max_sweeps = spec.max_sweeps;
  // Over-relaxed: measured on B1 plugs at solid fraction 0.55-0.60, 1.0 needs 5-7 times more
  // sweeps, 1.9 is near the edge, 2.3 oscillates.
  packing.relaxation = 1.8;
  packing.what = "plug packing";
  packing.remedy = "ask for a lower " + param("solid_fraction");
  Packing packed = pack_region(packing);
  Plug plug;
  plug.particles = std::move(packed.spheres);
  // Numbered along the pipe (the packing leaves them in random order): a thread's block of spheres
  // is then a slab of the plug whose pairs stay within it (small halos, rows of even length in the
  // half list), and a sphere's neighbours lie near it in memory. Measured on B1's plug to 0.2 s
  // (docs/benchmarks.md): 10 % less wall time on one thread, 28 % on two.
  std::stable_sort(plug.particles.begin(), plug.particles.end(),
                   [](const PlugParticle& a, const PlugParticle& b) { return a.position.x < b.position.x; });
  plug.max_overlap_fraction = packed.max_overlap_fraction;
  plug.solid_fraction = packed.solid_fraction;
  plug.sweeps = packed.sweeps;
  if (plug.particles.empty()) return plug;
  plug.max_wall_penetration_m = -1e300;
  for (const auto& p : plug.particles)
    plug.max_wall_penetration_m =
        std::max(plug.max_wall_penetration_m, std::hypot(p.position.y, p.position.z) + p.radius_m - spec.pipe_radius_m);
  return plug;
}

}  // namespace pumpsim::dem
