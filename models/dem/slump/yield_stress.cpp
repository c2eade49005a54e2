#include "models/dem/slump/yield_stress.hpp"

#include <cmath>
#include <stdexcept>

#include "src/core/bisect.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

namespace {
constexpr double kG = units::gravity_m_s2;

// The filled cone seen from its top: radius r(y) = r_top + k y at depth y, V(y) = pi (r_top^2 y +
// r_top k y^2 + k^2 y^3 / 3), sigma(y) = rho g V(y) / (pi r(y)^2).
struct Frustum {
  double r_top, k, height;
  double stress(double y, double rho) const {
    const double r = r_top + k * y;
    const double volume = units::pi * (r_top * r_top * y + r_top * k * y * y + k * k * y * y * y / 3);
    return rho * kG * volume / (units::pi * r * r);
  }
};
Frustum frustum_of(const SlumpCone& cone) {
  return {cone.top_radius_m, (cone.bottom_radius_m - cone.top_radius_m) / cone.height_m, cone.height_m};
}
}  // namespace

double bingham_slump_m(const SlumpCone& cone, double yield_stress_Pa, double density_kg_m3) {
  if (!(density_kg_m3 > 0) || !(yield_stress_Pa >= 0) || !(cone.height_m > 0) || !(cone.top_radius_m > 0))
    throw std::invalid_argument("bingham_slump_m: the density and the cone must be > 0, the yield stress >= 0");
  const Frustum f = frustum_of(cone);
  const double limit = 2 * yield_stress_Pa;  // Tresca: the slice yields where sigma > 2 tau0
  if (yield_stress_Pa == 0) return cone.height_m;
  if (f.stress(f.height, density_kg_m3) <= limit) return 0.0;
  // y0, where sigma(y0) = 2 tau0 (sigma grows with depth).
  const double y0 = bisect_increasing([&](double y) { return f.stress(y, density_kg_m3) - limit; }, 0.0, f.height);
  // integral_{y0}^{H} 2 tau0 / sigma(y) dy: Gauss-Legendre on the variable u = ln y (sigma ~ y
  // near a thin top, the integrand ~ 1/y), 64 panels of 4 points.
  const double a = std::log(y0), b = std::log(f.height);
  constexpr int kPanels = 64;
  const double nodes[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  const double weights[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  double integral = 0;
  const double h = (b - a) / kPanels;
  for (int p = 0; p < kPanels; ++p) {
    const double mid = a + (p + 0.5) * h;
    for (int q = 0; q < 4; ++q) {
      const double y = std::exp(mid + 0.5 * h * nodes[q]);
      integral += weights[q] * 0.5 * h * y * limit / f.stress(y, density_kg_m3);
    }
  }
  return f.height - (y0 + integral);
}

double yield_stress_from_slump_Pa(const SlumpCone& cone, double slump_m, double density_kg_m3) {
  if (!(slump_m > 0) || !(slump_m < cone.height_m) || !(density_kg_m3 > 0))
    throw std::invalid_argument("yield_stress_from_slump_Pa: the slump must lie between 0 and the cone's height, the "
                                "density be > 0");
  // The slump falls as tau0 grows; it is 0 from sigma(H) / 2 on.
  const Frustum f = frustum_of(cone);
  return bisect_increasing([&](double tau) { return slump_m - bingham_slump_m(cone, tau, density_kg_m3); }, 0.0,
                           0.5 * f.stress(f.height, density_kg_m3), 1e-12);
}

double yield_stress_from_spread_Pa(double volume_m3, double spread_diameter_m, double density_kg_m3) {
  if (!(volume_m3 > 0) || !(spread_diameter_m > 0) || !(density_kg_m3 > 0))
    throw std::invalid_argument("yield_stress_from_spread_Pa: the volume, the spread and the density must be > 0");
  const double r = 0.5 * spread_diameter_m;
  return 225 * density_kg_m3 * kG * volume_m3 * volume_m3 / (128 * units::pi * units::pi * std::pow(r, 5));
}

TwoStrengths two_strengths(const SlumpCone& cone, double slump_m, double spread_diameter_m, double density_kg_m3) {
  return {yield_stress_from_slump_Pa(cone, slump_m, density_kg_m3),
          yield_stress_from_spread_Pa(cone.volume_m3(), spread_diameter_m, density_kg_m3)};
}

}  // namespace pumpsim::dem
