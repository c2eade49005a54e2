// Binary impact, the first verification of any contact law (MercuryDPM style: a small physical
// experiment checked against a closed form). Two identical spheres meet head-on, each at V, or
// one sphere hits a fixed wall of the same material at V; no gravity. The oblique sphere-on-wall
// impact (Chung & Ooi 2011's oblique tests) is swept over the incidence angle in Maw, Barber &
// Fawcett's (1976) normalisation, against closed forms and a reference solution of the law.
#pragma once
#include <vector>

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
  double initial_spin_rad_s = 0;    // about +y: > 0 rolls forward, lowering the slip v_x - R w_y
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
  // Wall case with friction: steps in contact, and those where the tangential force stayed below
  // the Coulomb limit mu N (sticking); 0 sticking steps means gross sliding throughout.
  long contact_steps = 0, sticking_steps = 0;
};

// Hertz theory for the elastic impact (Johnson 1985, section 11.1), v the approach speed:
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), F_max = 4/3 E* sqrt(R*) delta_max^1.5,
//   t_c = 2 (delta_max / v) * integral_0^1 dx / sqrt(1 - x^2.5) = 2.94328 delta_max / v.
struct HertzImpactTheory {
  double max_overlap_m, max_force_N, contact_duration_s;
};
HertzImpactTheory hertz_impact_theory(double e_star, double r_star, double m_star, double approach_speed);

ImpactResult run_impact(const ImpactInput& input);

// ---- Oblique impact of a sphere on a wall (Maw, Barber & Fawcett 1976, Wear 38:101) ----------
// chi = (1 - nu) / (2 - nu) (1 + R^2 / k^2), k the radius of gyration (R^2/k^2 = 5/2, solid
// sphere): the one parameter of the problem. With kappa = 2 (1 - nu) / (2 - nu) the ratio of the
// Mindlin to the Hertz stiffness (S_t / S_n = 8 G* a / (2 E* a) = 4 G*/E*, for like materials),
// the normalised angle of the contact point's slip V_s = v_x - R w_y is
//   Psi = kappa V_s / (mu V_n1)   (Psi1 before, Psi2 after; V_n1 the normal approach speed).
double maw_chi(double poisson_ratio);
double maw_normalised_angle(double poisson_ratio, double friction, double slip_velocity, double approach_speed);
// Gross sliding throughout, e = 1: the Coulomb impulse 2 mu m V_n1 lowers the slip by
// 2 mu V_n1 (1 + R^2/k^2), so Psi2 = Psi1 - 4 chi (Maw et al.; rigid-body Coulomb friction).
inline double gross_sliding_recoil(double chi, double psi1) { return psi1 - 4 * chi; }
// Where gross sliding throughout begins, e = 1. Sliding goes on while the slip outruns the
// growth of the spring at the Coulomb limit. Mindlin's incremental law (dF_t = S_t dxi, Maw et
// al.) needs V_s >= mu d(delta)/dt / kappa: Psi1 >= 4 chi - 1. The total-spring law of EDEM,
// LIGGGHTS and pumpsim (F_t = -S_t(a) xi) has F_n / S_t = delta / (1.5 kappa), so it needs
// V_s >= mu d(delta)/dt / (1.5 kappa); at the end of the contact d(delta)/dt = -V_n1 and the slip
// has lost 4 chi: Psi1 >= 4 chi - 2/3 (derivation in docs/dem-engine.md, oblique impact).
inline double maw_gross_sliding_threshold(double chi) { return 4 * chi - 1; }
inline double total_spring_gross_sliding_threshold(double chi) { return 4 * chi - 2.0 / 3.0; }

// The reference solution of this law (Hertz normal, total Mindlin spring with the Coulomb cut,
// no damping), independent of the engine, in dimensionless form: overlap y = delta / delta_max,
// time tau = t V_n1 / delta_max, spring s = kappa xi / (mu delta_max), slip p = Psi:
//   y'' = -5/4 y^1.5 (Hertz; y' = 1 at y = 0 gives y_max = 1),
//   s' = p, cut to |s| <= y / 1.5 (mu F_n = S_t xi at the limit),  p' = -15/4 chi sqrt(y) s,
// integrated with steps of 1e-5 (the contact lasts tau = 2.94). For chi = 1.5 (nu = 1/4) it has
// the closed form s = Psi1 y y' while Psi1 <= 2/3 (sticking throughout): Psi2 = Psi1.
struct ObliqueReference {
  double recoil = 0;           // Psi2
  bool slid_throughout = false;
};
ObliqueReference oblique_reference(double chi, double psi1);

// One incidence angle of the sweep (sphere at speed V, angle theta from the wall normal, no spin).
struct ObliquePoint {
  double incidence_rad = 0;
  double psi1 = 0, psi2 = 0;     // engine
  double psi2_reference = 0;     // oblique_reference at psi1
  double rebound_tangential_velocity_m_s = 0, rebound_spin_rad_s = 0;
  bool slid_throughout = false;  // engine: no sticking step
};
// base: wall, friction > 0, restitution 1; base.velocity_m_s is the speed V (normal part V cos).
ObliquePoint run_oblique_impact(const ImpactInput& base, double incidence_rad);
// The incidence (as Psi1) where the engine starts to slide throughout, by bisection between
// Psi1 = 1 and 4 chi (to 1e-4 relative).
double engine_gross_sliding_threshold(const ImpactInput& base);

}  // namespace pumpsim::dem
