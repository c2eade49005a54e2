// Binary impact, the first verification of any contact law (MercuryDPM style: a small physical
// experiment checked against a closed form). Two identical spheres meet head-on, each at V, or
// one sphere hits a fixed wall of the same material at V; no gravity.
#pragma once
#include "models/dem/contact/mixing.hpp"
#include "models/dem/contact/normal.hpp"

namespace pumpsim::dem {

struct ImpactInput {
  double radius_m = 0.005;
  double density_kg_m3 = 2500;
  double youngs_modulus_Pa = 5e7;
  double poisson_ratio = 0.25;
  double velocity_m_s = 1.0;        // normal speed of each sphere towards the other (or the wall)
  double restitution = 1.0;
  bool wall = false;
  // Oblique impact (wall only): tangential speed and friction; spin before impact.
  double tangential_velocity_m_s = 0;
  double friction = 0;
  double initial_spin_rad_s = 0;    // about the axis that adds to tangential contact slip
  int steps_per_contact = 2000;     // time step = Hertz contact duration / this
  NormalLaw normal = NormalLaw::Hertz;  // jkr with surface_energy 0 must behave as hertz
  double surface_energy_J_m2 = 0;
};

struct ImpactResult {
  double contact_duration_s = 0;
  double max_overlap_m = 0;
  double max_force_N = 0;
  double rebound_velocity_m_s = 0;   // normal speed of a sphere after the impact
  double restitution = 0;            // rebound relative normal speed / approach speed
  double rebound_tangential_velocity_m_s = 0;  // centre, wall case
  double rebound_spin_rad_s = 0;               // wall case, same axis as initial_spin_rad_s
  double kinetic_energy_before_J = 0, kinetic_energy_after_J = 0;
  double time_step_s = 0;
  long steps = 0;
};

// Hertz theory for the elastic impact (Johnson 1985, section 11.1), v the approach speed:
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), F_max = 4/3 E* sqrt(R*) delta_max^1.5,
//   t_c = 2 (delta_max / v) * integral_0^1 dx / sqrt(1 - x^2.5) = 2.94328 delta_max / v.
struct HertzImpactTheory {
  double max_overlap_m, max_force_N, contact_duration_s;
};
HertzImpactTheory hertz_impact_theory(double e_star, double r_star, double m_star, double approach_speed);

ImpactResult run_impact(const ImpactInput& input);

}  // namespace pumpsim::dem
