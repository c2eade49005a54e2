// Viscous damping from the restitution coefficient (EDEM manual, Hertz-Mindlin;
// LIGGGHTS `model hertz`; Tsuji et al. 1992 with the sqrt(5/6) factor):
//   F_d = -2 sqrt(5/6) beta sqrt(S m*) v_rel, beta = ln e / sqrt(ln^2 e + pi^2) <= 0,
// with S = S_n (normal) or S_t (tangential). The force is kept when it pulls at the end of a
// contact (no clamp to zero), as EDEM does: without that the rebound ratio falls below e.
#pragma once
#include <cmath>

#include "models/dem/contact/law_table.hpp"

namespace pumpsim::dem {

inline constexpr double kSqrtFiveSixths = 0.91287092917527685576;  // sqrt(5/6)

// Damping coefficient c (N s/m), so that F_d = -c v_rel. beta <= 0 gives c >= 0.
inline double viscous_damping_coefficient(double beta, double stiffness, double m_star) {
  return -2 * kSqrtFiveSixths * beta * std::sqrt(stiffness * m_star);
}

}  // namespace pumpsim::dem
