#include "models/dem/contact/mixing.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "src/core/units.hpp"

namespace pumpsim::dem {

double effective_youngs_modulus(const ElasticMaterial& a, const ElasticMaterial& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
}

double effective_shear_modulus(const ElasticMaterial& a, const ElasticMaterial& b) {
  return 1.0 / ((2 - a.poisson_ratio) / a.shear_modulus_Pa() + (2 - b.poisson_ratio) / b.shear_modulus_Pa());
}

double damping_ratio_from_restitution(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + units::pi * units::pi);
}

static void check_material(const ElasticMaterial& m) {
  if (!(m.youngs_modulus_Pa > 0) || !(m.density_kg_m3 > 0) || !(m.poisson_ratio > -1 && m.poisson_ratio < 0.5))
    throw std::invalid_argument(fmt::format(
        "material '{}': expected Young's modulus > 0 Pa, density > 0 kg/m3 and Poisson ratio in "
        "(-1, 0.5); got E = {} Pa, rho = {}, nu = {}",
        m.name, m.youngs_modulus_Pa, m.density_kg_m3, m.poisson_ratio));
}

PairParameters mix_pair(const ElasticMaterial& a, const ElasticMaterial& b, const InteractionCoefficients& c) {
  check_material(a);
  check_material(b);
  const auto bad = [&](const char* what, double v, const char* expected) {
    return std::invalid_argument(
        fmt::format("pair {}-{}: {} = {} is out of range (expected {})", a.name, b.name, what, v, expected));
  };
  if (!(c.restitution > 0 && c.restitution <= 1)) throw bad("restitution", c.restitution, "0 < e <= 1");
  if (!(c.static_friction >= 0)) throw bad("static friction", c.static_friction, ">= 0");
  if (!(c.rolling_friction >= 0)) throw bad("rolling friction", c.rolling_friction, ">= 0");
  if (!(c.surface_energy_J_m2 >= 0)) throw bad("surface energy", c.surface_energy_J_m2, ">= 0 J/m2");
  if (!(c.cohesion_energy_density_J_m3 >= 0))
    throw bad("cohesion energy density", c.cohesion_energy_density_J_m3, ">= 0 J/m3");
  PairParameters p;
  p.effective_youngs_Pa = effective_youngs_modulus(a, b);
  p.effective_shear_Pa = effective_shear_modulus(a, b);
  p.damping_beta = damping_ratio_from_restitution(c.restitution);
  p.friction = c.static_friction;
  p.rolling_friction = c.rolling_friction;
  p.surface_energy_J_m2 = c.surface_energy_J_m2;
  p.cohesion_energy_density_J_m3 = c.cohesion_energy_density_J_m3;
  p.tangential_damping_ratio = std::sqrt(4 * p.effective_shear_Pa / p.effective_youngs_Pa);
  if (p.surface_energy_J_m2 > 0) p.jkr = jkr_constants(p.effective_youngs_Pa, p.surface_energy_J_m2);
  return p;
}

double rayleigh_time_step(double radius_m, const ElasticMaterial& m) {
  return units::pi * radius_m * std::sqrt(m.density_kg_m3 / m.shear_modulus_Pa()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

}  // namespace pumpsim::dem
