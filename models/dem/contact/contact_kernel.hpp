// The contact composer (LAMMPS granular style): the geometry of a contact is computed once by the
// caller, then the sub-models act in a fixed order: normal, damping, cohesion, tangential,
// rolling, each calling its law's formulas (normal.hpp, damping.hpp, ...). The laws are template
// arguments, chosen once per run from the law table (law_table.hpp; select_kernel in
// engine/force_kernel.cpp), so the inner loop has no virtual call and no allocation, and does no
// work for a law that is off.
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

// The geometry of a sphere-sphere contact from the centres' offset d = x_i - x_j (|d|^2 = dist2),
// radii, masses, vi - vj and the spins; arm_i, arm_j: the lever arms to the contact point.
[[gnu::always_inline]] inline ContactGeometry sphere_contact_geometry(const Vec3& d, double dist2, double ri, double rj,
                                                                   double mi, double mj, const Vec3& dv,
                                                                   const Vec3& wi, const Vec3& wj, double& arm_i,
                                                                   double& arm_j) {
  const double rsum = ri + rj, dist = std::sqrt(dist2), inv_dist = 1.0 / dist;
  ContactGeometry g;
  g.overlap = rsum - dist;
  g.normal = d * inv_dist;
  arm_i = ri - 0.5 * g.overlap;
  arm_j = rj - 0.5 * g.overlap;
  g.relative_velocity = dv - cross(wi * arm_i + wj * arm_j, g.normal);
  g.relative_angular_velocity = wi - wj;
  const double q = 1.0 / (rsum * (mi + mj));  // one division for R* and m*
  g.r_star = ri * rj * (mi + mj) * q;
  g.m_star = mi * mj * rsum * q;
  g.rolling_radius = g.r_star;
  g.sjkr_area = sjkr_sphere_area(ri, rj, dist, inv_dist);
  g.cbrt_r_star = 0;
  return g;
}

// Largest negative overlap at which the model still acts (JKR's delta_c), as a positive range.
inline double contact_range(NormalLaw normal, const PairParameters& p, double r_star) {
  if (normal != NormalLaw::Jkr || p.surface_energy_J_m2 <= 0) return 0.0;
  return -jkr_critical_overlap(p.effective_youngs_Pa, r_star, p.surface_energy_J_m2);
}

// A contact that ends forgets its springs; a spring exists only under a law that keeps one
// (law_table.hpp: mindlin, epsd); the other laws never read it, so it stays zero and is not written.
template <TangentialLaw kTangential, RollingLaw kRolling>
inline void clear_histories(Vec3& shear, Vec3& rolling_spring) {
  if constexpr (law_keeps_spring(kTangential)) shear = {};
  else (void)shear;
  if constexpr (law_keeps_spring(kRolling)) rolling_spring = {};
  else (void)rolling_spring;
}

// Returns false (and clears the histories) when the bodies do not interact.
// kLanes: called for one contact per vector lane (engine/contact_batch.hpp): no early return and no
// loop that exits early; a lane out of contact computes a zero-overlap contact, then drops it (its
// histories cleared, false returned), so a lane in contact gets the same bits as the scalar call.
template <NormalLaw kNormal, DampingLaw kDamping, TangentialLaw kTangential, RollingLaw kRolling,
          CohesionLaw kCohesion, bool kLanes = false>
[[gnu::always_inline]] inline bool compose_contact(const PairParameters& p, const ContactGeometry& g, double dt,
                                                   Vec3& shear, Vec3& rolling_spring, ContactResult& out) {
  const double delta = g.overlap;
  double contact_radius = 0, elastic = 0, load_offset = 0;
  // Flags as int, not bool: one-bit arithmetic does not vectorise.
  int touching = 0;
  const int jkr = kNormal == NormalLaw::Jkr && p.surface_energy_J_m2 > 0;
  // Lanes compute both normal laws (no masked loads) and keep the one that applies.
  if (kLanes || !jkr) {  // Hertz (and JKR without surface energy)
    const int hertz_touching = delta > 0;
    if constexpr (!kLanes)
      if (!hertz_touching) {
        clear_histories<kTangential, kRolling>(shear, rolling_spring);
        return false;
      }
    const double d = hertz_touching ? delta : 0;
    const double a = hertz_contact_radius(g.r_star, d);
    const double f = hertz_force_at_contact_radius(p.effective_youngs_Pa, a, d);
    if (!jkr) touching = hertz_touching, contact_radius = a, elastic = f;
  }
  if constexpr (kNormal == NormalLaw::Jkr) {
    if (kLanes || jkr) {
      const int jkr_touching = !(delta < 0 && delta < p.jkr.critical_overlap_per_cbrt_r * g.cbrt_r_star);
      if constexpr (!kLanes)
        if (!jkr_touching) {
          clear_histories<kTangential, kRolling>(shear, rolling_spring);
          return false;
        }
      const double d = jkr_touching ? delta : 0;
      const double a = jkr_contact_radius<kLanes>(p.jkr, g.r_star, g.cbrt_r_star, d);
      const double f = jkr_force(p.effective_youngs_Pa, g.r_star, p.jkr, a);
      // Friction and rolling limits use the load measured from EDEM's break point, N + 1.5 pi
      // gamma R*, which is zero where the contact breaks (an assumption of pumpsim, docs/dem-engine.md).
      const double offset = jkr_edem_pull_off(g.r_star, p.surface_energy_J_m2);
      if (jkr) touching = jkr_touching, contact_radius = a, elastic = f, load_offset = offset;
    }
  }
  const Vec3& n = g.normal;
  const double vn = dot(g.relative_velocity, n);  // > 0: separating
  const double s_n = normal_stiffness(p.effective_youngs_Pa, contact_radius);
  double damping_n = 0;
  if constexpr (kDamping == DampingLaw::Viscous) damping_n = viscous_damping_coefficient(p.damping_beta, s_n, g.m_star);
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
  if constexpr (kLanes)
    if (!touching) clear_histories<kTangential, kRolling>(shear, rolling_spring);
  return touching != 0;
}

}  // namespace pumpsim::dem
