#include "models/dem/cases/impact.hpp"

#include <cmath>
#include <stdexcept>

#include "models/dem/engine/simulation.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

HertzImpactTheory hertz_impact_theory(double e_star, double r_star, double m_star, double v) {
  HertzImpactTheory t;
  t.max_overlap_m = std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
  t.max_force_N = hertz_force(e_star, r_star, t.max_overlap_m);
  t.contact_duration_s = 2.94328 * t.max_overlap_m / v;  // 2 * 1.47164 (the integral above)
  return t;
}

ImpactResult run_impact(const ImpactInput& in) {
  if (!(in.radius_m > 0) || !(in.velocity_m_s > 0))
    throw std::invalid_argument("impact: radius and velocity must be > 0");
  ElasticMaterial mat{"sphere", in.density_kg_m3, in.youngs_modulus_Pa, in.poisson_ratio};
  MaterialSet mats;
  mats.phases = {mat};
  mats.walls = {mat};
  InteractionCoefficients c;
  c.restitution = in.restitution;
  c.static_friction = in.friction;
  c.surface_energy_J_m2 = in.surface_energy_J_m2;
  mats.set_pair(0, 0, c);
  mats.set_wall_pair(0, 0, c);
  ContactModel model;
  model.tangential = in.friction > 0 ? TangentialLaw::MindlinHistory : TangentialLaw::None;
  model.normal = in.normal;
  SimulationConfig cfg;
  cfg.gravity_m_s2 = {0, 0, 0};
  const double r = in.radius_m;
  const double mass = in.density_kg_m3 * 4.0 / 3.0 * units::pi * r * r * r;
  const double e_star = effective_youngs_modulus(mat, mat);
  const double approach = in.wall ? in.velocity_m_s : 2 * in.velocity_m_s;
  const auto theory = in.wall ? hertz_impact_theory(e_star, r, mass, approach)
                              : hertz_impact_theory(e_star, r / 2, mass / 2, approach);
  cfg.time_step_s = theory.contact_duration_s / in.steps_per_contact;
  cfg.max_overlap_fraction = 0.5;
  Simulation sim(mats, model, cfg);
  const double gap = 0.01 * r + 5 * in.velocity_m_s * cfg.time_step_s;
  if (in.wall) {
    sim.add_wall(make_plane("wall", 0, {0, 0, 0}, {0, 0, 1}));
    sim.add_particle({0, 0, r + gap}, {in.tangential_velocity_m_s, 0, -in.velocity_m_s}, r, 0);
    sim.particles().angular_velocity[0] = {0, in.initial_spin_rad_s, 0};
  } else {
    sim.add_particle({0, 0, -(r + gap / 2)}, {0, 0, in.velocity_m_s}, r, 0);
    sim.add_particle({0, 0, r + gap / 2}, {0, 0, -in.velocity_m_s}, r, 0);
  }
  sim.initialize();
  ImpactResult res;
  res.time_step_s = sim.time_step_s();
  res.kinetic_energy_before_J = sim.kinetic_energy_J();
  const auto overlap = [&] {
    const auto& p = sim.particles();
    return in.wall ? r - p.position[0].z : 2 * r - norm(p.position[1] - p.position[0]);
  };
  double prev = overlap(), t_start = -1, t_end = -1;
  const long max_steps = 20L * in.steps_per_contact + 1000;
  for (long s = 0; s < max_steps; ++s) {
    sim.step();
    const double d = overlap();
    const double t = sim.time_s();
    if (prev <= 0 && d > 0) t_start = t - sim.time_step_s() * d / (d - prev);  // linear crossing
    if (d > 0) {
      res.max_overlap_m = std::max(res.max_overlap_m, d);
      const double f = in.wall ? std::fabs(sim.walls()[0].force.z) : std::fabs(sim.particles().force[1].z);
      res.max_force_N = std::max(res.max_force_N, f);
    }
    if (prev > 0 && d <= 0) {
      t_end = t - sim.time_step_s() * (-d) / (prev - d);
      res.steps = s + 1;
      break;
    }
    prev = d;
  }
  if (t_start < 0 || t_end < 0) throw std::runtime_error("impact: the contact did not end; check inputs");
  // One more step so that the last (attractive) damping force has acted.
  sim.step();
  const auto& p = sim.particles();
  res.contact_duration_s = t_end - t_start;
  if (in.wall) {
    res.rebound_velocity_m_s = p.velocity[0].z;
    res.restitution = p.velocity[0].z / in.velocity_m_s;
    res.rebound_tangential_velocity_m_s = p.velocity[0].x;
    res.rebound_spin_rad_s = p.angular_velocity[0].y;
  } else {
    res.rebound_velocity_m_s = p.velocity[1].z;
    res.restitution = (p.velocity[1].z - p.velocity[0].z) / approach;
  }
  res.kinetic_energy_after_J = sim.kinetic_energy_J();
  return res;
}

}  // namespace pumpsim::dem
