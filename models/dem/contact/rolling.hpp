// Rolling resistance laws.
// CDT, constant directional torque (EDEM manual "rolling friction"; LIGGGHTS `rolling_friction
// cdt`; Ai et al. 2011, model A): M_r = -mu_r R_r N omega_rel / |omega_rel|, R_r the rolling
// radius (R* for a pair, the particle radius on a wall), N the normal load.
// EPSD, elastic-plastic spring-dashpot (Ai et al. 2011, model C; LIGGGHTS `epsd2`): a rolling
// spring k_r = 2.25 S_n mu_r^2 R_r^2 (the epsd2 stiffness), M_r += -k_r omega_rel dt, limited to
// mu_r R_r N; damping is not applied (Ai's eta_r = 0, as epsd2).
#pragma once
#include <cmath>

#include "models/dem/contact/law_table.hpp"
#include "models/dem/engine/vec3.hpp"

namespace pumpsim::dem {

inline Vec3 cdt_torque(double mu_r, double rolling_radius, double normal_load, const Vec3& omega_rel) {
  const double w = norm(omega_rel);
  if (w <= 0) return {};
  return omega_rel * (-mu_r * rolling_radius * normal_load / w);
}

inline double epsd_rolling_stiffness(double s_n, double mu_r, double rolling_radius) {
  return 2.25 * s_n * mu_r * mu_r * rolling_radius * rolling_radius;
}

// Advances the rolling spring torque m (history) by -k_r omega_rel dt and limits it.
inline Vec3 epsd_torque(double k_r, double mu_r, double rolling_radius, double normal_load,
                        const Vec3& omega_rel, double dt, Vec3& m) {
  m -= omega_rel * (k_r * dt);
  const double limit = mu_r * rolling_radius * normal_load;
  const double mag = norm(m);
  if (mag > limit && mag > 0) m *= limit / mag;
  return m;
}

}  // namespace pumpsim::dem
