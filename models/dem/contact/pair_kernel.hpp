// The contact composer (LAMMPS granular style): the geometry of a contact is computed once by the
// caller, then the sub-models act in a fixed order: normal, damping, cohesion, tangential,
// rolling. The laws are template arguments, chosen once per run (see select_kernel in
// simulation.cpp), so the inner loop has no virtual call and no allocation.
#pragma once
#include <cmath>

#include "models/dem/contact/cohesion.hpp"
#include "models/dem/contact/damping.hpp"
#include "models/dem/contact/mixing.hpp"
#include "models/dem/contact/normal.hpp"
#include "models/dem/contact/rolling.hpp"
#include "models/dem/contact/tangential.hpp"

namespace pumpsim::dem {

// One contact between body i and body j (a particle or a wall), seen from i.
struct ContactGeometry {
  double overlap;        // m (> 0 in contact)
  Vec3 normal;           // unit, from j towards i
  Vec3 relative_velocity;          // of i's contact point minus j's, m/s
  Vec3 relative_angular_velocity;  // omega_i - omega_j, rad/s
  double r_star;         // m
  double m_star;         // kg
  double rolling_radius; // m (R* for a pair, R_i on a wall)
  double sjkr_area;      // m^2, area of the intersection circle (sjkr only)
  double cbrt_r_star;    // R*^(1/3) (JKR only; the engine keeps it per pair)
};

struct ContactResult {
  Vec3 force;            // on i, N (j receives -force)
  Vec3 rolling_torque;   // on i, N m (j receives -rolling_torque)
  double normal_force;   // N, signed (> 0 repulsive)
};

// Largest negative overlap at which the model still acts (JKR's delta_c), as a positive range.
inline double contact_range(NormalLaw normal, const PairParameters& p, double r_star) {
  if (normal != NormalLaw::Jkr || p.surface_energy_J_m2 <= 0) return 0.0;
  return -jkr_critical_overlap(p.effective_youngs_Pa, r_star, p.surface_energy_J_m2);
}

// A contact that ends forgets its springs; the rolling spring exists only under EPSD (the other
// rolling laws never read it, so it stays zero and is not written).
template <RollingLaw kRolling>
inline void clear_histories(Vec3& shear, Vec3& rolling_spring) {
  shear = {};
  if constexpr (kRolling == RollingLaw::Epsd) rolling_spring = {};
  else (void)rolling_spring;
}

// Returns false (and clears the histories) when the bodies do not interact.
template <NormalLaw kNormal, DampingLaw kDamping, TangentialLaw kTangential, RollingLaw kRolling,
          CohesionLaw kCohesion>
inline bool compose_contact(const PairParameters& p, const ContactGeometry& g, double dt, Vec3& shear,
                            Vec3& rolling_spring, ContactResult& out) {
  const double delta = g.overlap;
  double contact_radius, elastic, load_offset = 0;
  if constexpr (kNormal == NormalLaw::Hertz) {
    if (delta <= 0) {
      clear_histories<kRolling>(shear, rolling_spring);
      return false;
    }
    contact_radius = std::sqrt(g.r_star * delta);
    elastic = 4.0 / 3.0 * p.effective_youngs_Pa * contact_radius * delta;  // Hertz, normal.hpp
  } else {
    const double gamma = p.surface_energy_J_m2;
    if (gamma <= 0) {
      if (delta <= 0) {
        clear_histories<kRolling>(shear, rolling_spring);
        return false;
      }
      contact_radius = std::sqrt(g.r_star * delta);
      elastic = 4.0 / 3.0 * p.effective_youngs_Pa * contact_radius * delta;
    } else {
      if (delta < 0 && delta < p.jkr.critical_overlap_per_cbrt_r * g.cbrt_r_star) {
        clear_histories<kRolling>(shear, rolling_spring);
        return false;
      }
      contact_radius = jkr_contact_radius(p.jkr, g.r_star, g.cbrt_r_star, delta);
      elastic = jkr_force(p.effective_youngs_Pa, g.r_star, p.jkr, contact_radius);
      // Friction and rolling limits use the load measured from EDEM's break point, N + 1.5 pi
      // gamma R*, which is zero where the contact breaks (an assumption of pumpsim, README).
      load_offset = jkr_edem_pull_off(g.r_star, gamma);
    }
  }
  const Vec3& n = g.normal;
  const double vn = dot(g.relative_velocity, n);  // > 0: separating
  const double s_n = normal_stiffness(p.effective_youngs_Pa, contact_radius);
  double damping_n = 0;
  if constexpr (kDamping == DampingLaw::Viscous) {
    const double sqrt_sn_m = std::sqrt(s_n * g.m_star);
    damping_n = -2 * kSqrtFiveSixths * p.damping_beta * sqrt_sn_m;  // damping.hpp
  }
  const double normal_contact = elastic - damping_n * vn;  // damping kept when it pulls (EDEM)
  double fn = normal_contact;
  if constexpr (kCohesion == CohesionLaw::Sjkr) fn -= sjkr_force(p.cohesion_energy_density_J_m3, g.sjkr_area);
  const double load = std::fabs(normal_contact + load_offset);
  out.force = n * fn;
  out.normal_force = fn;
  if constexpr (kTangential == TangentialLaw::MindlinHistory) {
    const Vec3 vt = g.relative_velocity - n * vn;
    // Keep the spring in the current tangent plane, with its length (LIGGGHTS shear history);
    // the length correction is tiny (the normal turns little in a step), so its first order
    // sqrt(old/new) = 1 + (old - new) / (2 new) is exact to round-off.
    const double old_len2 = norm2(shear);
    shear -= n * dot(shear, n);
    const double new_len2 = norm2(shear);
    if (new_len2 > 0) shear *= 1.0 + 0.5 * (old_len2 - new_len2) / new_len2;
    shear += vt * dt;
    const double s_t = tangential_stiffness(p.effective_shear_Pa, contact_radius);
    double damping_t = 0;
    if constexpr (kDamping == DampingLaw::Viscous)
      damping_t = damping_n * p.tangential_damping_ratio;  // sqrt(S_t m*) = sqrt(S_n m*) sqrt(S_t/S_n)
    out.force += mindlin_coulomb_force(s_t, damping_t, p.friction * load, vt, shear);
  }
  if constexpr (kRolling == RollingLaw::Cdt) {
    out.rolling_torque = cdt_torque(p.rolling_friction, g.rolling_radius, load, g.relative_angular_velocity);
  } else if constexpr (kRolling == RollingLaw::Epsd) {
    const double k_r = epsd_rolling_stiffness(s_n, p.rolling_friction, g.rolling_radius);
    out.rolling_torque = epsd_torque(k_r, p.rolling_friction, g.rolling_radius, load,
                                     g.relative_angular_velocity, dt, rolling_spring);
  } else {
    out.rolling_torque = {};
  }
  return true;
}

}  // namespace pumpsim::dem
