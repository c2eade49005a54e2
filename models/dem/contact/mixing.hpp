// Pair parameters from two materials (yade's split: mixing is its own step, done once at set-up,
// apart from the force laws that use the result).
#pragma once
#include <string>

#include "models/dem/contact/normal.hpp"

namespace pumpsim::dem {

// Elastic properties of one material (a particle phase or a wall).
struct ElasticMaterial {
  std::string name;
  double density_kg_m3 = 2500;
  double youngs_modulus_Pa = 5e7;
  double poisson_ratio = 0.25;
  double shear_modulus_Pa() const { return youngs_modulus_Pa / (2 * (1 + poisson_ratio)); }
};

// Coefficients measured for one pair of materials (the paper's calibration tests, section 2.3).
struct InteractionCoefficients {
  double restitution = 0.5;              // e, normal (eq. 1 of the paper measures it)
  double static_friction = 0.5;          // mu_s, Coulomb (eq. 3)
  double rolling_friction = 0.0;         // mu_r, CDT/EPSD (eq. 2)
  double surface_energy_J_m2 = 0.0;      // gamma, JKR
  double cohesion_energy_density_J_m3 = 0.0;  // k, LIGGGHTS sjkr: F = k A
};

// What a contact law needs for one pair of materials; radii and masses enter per contact.
struct PairParameters {
  double effective_youngs_Pa = 0;   // E*
  double effective_shear_Pa = 0;    // G*
  double damping_beta = 0;          // beta = ln e / sqrt(ln^2 e + pi^2) (<= 0)
  double friction = 0;              // mu_s
  double rolling_friction = 0;      // mu_r
  double surface_energy_J_m2 = 0;   // gamma
  double cohesion_energy_density_J_m3 = 0;  // k
  double tangential_damping_ratio = 0;      // sqrt(S_t / S_n) = sqrt(4 G* / E*), to share a sqrt
  JkrConstants jkr;                         // from E* and gamma (normal.hpp), when gamma > 0
};

// E* = [(1 - nu1^2)/E1 + (1 - nu2^2)/E2]^-1 (Hertz; Johnson 1985, eq. 4.22).
double effective_youngs_modulus(const ElasticMaterial& a, const ElasticMaterial& b);
// G* = [(2 - nu1)/G1 + (2 - nu2)/G2]^-1 (Mindlin 1949; as EDEM and LIGGGHTS use it).
double effective_shear_modulus(const ElasticMaterial& a, const ElasticMaterial& b);
// beta = ln e / sqrt(ln^2 e + pi^2) (EDEM manual, Hertz-Mindlin; LIGGGHTS hertz). e in (0, 1].
double damping_ratio_from_restitution(double restitution);
// The whole mixing step. Throws std::invalid_argument naming the pair when a value is out of range.
PairParameters mix_pair(const ElasticMaterial& a, const ElasticMaterial& b,
                        const InteractionCoefficients& coefficients);

// R* = R1 R2 / (R1 + R2); a wall counts as R2 -> infinity (pass 0 for r2).
inline double effective_radius(double r1, double r2) { return r2 > 0 ? r1 * r2 / (r1 + r2) : r1; }
// m* = m1 m2 / (m1 + m2); a wall counts as infinite mass (pass 0 for m2).
inline double effective_mass(double m1, double m2) { return m2 > 0 ? m1 * m2 / (m1 + m2) : m1; }

// Rayleigh time step (Li, Xu, Thornton 2005; EDEM manual):
// dt_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766).
double rayleigh_time_step(double radius_m, const ElasticMaterial& m);

}  // namespace pumpsim::dem
