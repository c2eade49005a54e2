// Tangential laws: Mindlin no-slip spring with history and a Coulomb limit (EDEM manual,
// Hertz-Mindlin (no slip); LIGGGHTS `tangential history`; Mindlin 1949).
#pragma once
#include <cmath>

#include "models/dem/contact/law_table.hpp"
#include "models/dem/engine/vec3.hpp"

namespace pumpsim::dem {

// S_t = 8 G* a (a the contact radius; a = sqrt(R* delta) for Hertz).
inline double tangential_stiffness(double g_star, double contact_radius) { return 8 * g_star * contact_radius; }

// One step of the spring with history: the spring xi (m) has already been advanced by v_t dt and
// projected on the tangent plane. F_t = -S_t xi - c_t v_t, limited to mu N (Coulomb): when the
// spring force alone exceeds the limit, the spring is shortened to carry exactly mu N and the
// damping is dropped (sliding), as LIGGGHTS does. Returns the force; updates xi.
inline Vec3 mindlin_coulomb_force(double s_t, double c_t, double mu_times_normal, const Vec3& v_t,
                                  Vec3& xi) {
  Vec3 spring = xi * (-s_t);
  const double spring_mag2 = norm2(spring);
  if (spring_mag2 > mu_times_normal * mu_times_normal) {
    const double scale = mu_times_normal / std::sqrt(spring_mag2);
    xi *= scale;
    return spring * scale;
  }
  return spring - v_t * c_t;
}

}  // namespace pumpsim::dem
