// Normal contact laws, as pure functions. delta is the overlap (> 0 in contact), R*, E* mixed.
#pragma once
#include <cmath>

#include "models/dem/contact/law_table.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

// Hertz (Johnson 1985, eq. 4.23): F = 4/3 E* sqrt(R*) delta^1.5 = 4/3 E* a delta, contact radius
// a = sqrt(R* delta). The kernel has a (for the stiffnesses) and calls the second form.
inline double hertz_contact_radius(double r_star, double delta) { return std::sqrt(r_star * delta); }
inline double hertz_force_at_contact_radius(double e_star, double contact_radius, double delta) {
  return 4.0 / 3.0 * e_star * contact_radius * delta;
}
inline double hertz_force(double e_star, double r_star, double delta) {
  return hertz_force_at_contact_radius(e_star, hertz_contact_radius(r_star, delta), delta);
}
// Normal contact stiffness S_n = dF/ddelta = 2 E* a (EDEM manual, Hertz-Mindlin).
inline double normal_stiffness(double e_star, double contact_radius) { return 2 * e_star * contact_radius; }

// JKR in EDEM's form (Johnson, Kendall, Roberts 1971; EDEM manual "Hertz-Mindlin with JKR"):
//   F(a)     = 4 E* a^3 / (3 R*) - 4 sqrt(pi gamma E*) a^1.5
//   delta(a) = a^2 / R* - sqrt(4 pi gamma a / E*)
// on the same curve loading and unloading, acting down to delta_c = delta(a_c),
//   a_c = [9 pi gamma R*^2 / (2 E*) (3/4 - 1/sqrt 2)]^(1/3), zero beyond.
// On this curve the largest pull is 3 pi gamma R*; F(a_c) = -1.5 pi gamma R* (EDEM's "pull-off").
inline double jkr_overlap_from_contact_radius(double e_star, double r_star, double gamma, double a) {
  return a * a / r_star - std::sqrt(4 * units::pi * gamma * a / e_star);
}
inline double jkr_critical_contact_radius(double e_star, double r_star, double gamma) {
  return std::cbrt(9 * units::pi * gamma * r_star * r_star / (2 * e_star) * (0.75 - 1 / std::sqrt(2.0)));
}
// delta_c (<= 0): the most negative overlap at which the JKR force still acts.
inline double jkr_critical_overlap(double e_star, double r_star, double gamma) {
  return jkr_overlap_from_contact_radius(e_star, r_star, gamma,
                                         jkr_critical_contact_radius(e_star, r_star, gamma));
}
// 3 pi gamma R*: the largest pull on the curve (the pull-off load under force control).
inline double jkr_max_pull(double r_star, double gamma) { return 3 * units::pi * gamma * r_star; }
// 1.5 pi gamma R*: F(a_c), where EDEM breaks the contact (its manual's "pull-off force").
inline double jkr_edem_pull_off(double r_star, double gamma) { return 1.5 * units::pi * gamma * r_star; }

// The JKR constants of one pair of materials, computed once (mix_pair), so that a contact needs
// only R*^(1/3), which the engine keeps per pair of its neighbour list (radii do not change):
//   c = sqrt(4 pi gamma / E*), adhesion = 4 sqrt(pi gamma E*) (the a^1.5 coefficient of F(a)),
//   delta_c = R*^(1/3) (K^2 - c sqrt(K)) with a_c = K R*^(2/3), K = [9 pi gamma / (2 E*) (3/4 - 1/sqrt 2)]^(1/3).
struct JkrConstants {
  double c = 0;                            // m^0.5
  double cbrt_c = 0;                       // c^(1/3)
  double adhesion = 0;                     // N m^-1.5
  double critical_overlap_per_cbrt_r = 0;  // delta_c / R*^(1/3) (<= 0), m^(2/3)
};
inline JkrConstants jkr_constants(double e_star, double gamma) {
  JkrConstants k;
  k.c = std::sqrt(4 * units::pi * gamma / e_star);
  k.cbrt_c = std::cbrt(k.c);
  k.adhesion = 4 * std::sqrt(units::pi * gamma * e_star);
  const double K = std::cbrt(9 * units::pi * gamma / (2 * e_star) * (0.75 - 1 / std::sqrt(2.0)));
  k.critical_overlap_per_cbrt_r = K * K - k.c * std::sqrt(K);
  return k;
}
// F(a) above, from the constants.
inline double jkr_force(double e_star, double r_star, const JkrConstants& k, double a) {
  return 4 * e_star * a * a * a / (3 * r_star) - k.adhesion * a * std::sqrt(a);
}
inline double jkr_force_from_contact_radius(double e_star, double r_star, double gamma, double a) {
  return jkr_force(e_star, r_star, jkr_constants(e_star, gamma), a);
}

// The contact radius on the stable (large-a) branch for a given overlap: the root of
// f(s) = s^4 - R* c s - R* delta = 0 with s = sqrt(a), c = sqrt(4 pi gamma / E*). In units of
// v = (R* c)^(1/3), sigma = s / v solves sigma^4 - sigma - t = 0 with t = R* delta / (R* c)^(4/3)
// (t = 0: zero load, sigma = 1; the stable branch ends at t = -0.4725, sigma = 4^(-1/3)). f is
// convex, and Halley's method (cubic convergence) starts from the right of the root, at the
// smaller of two upper bounds:
//   1 + t / 3 (the tangent at t = 0: f(1 + t/3) = t^2 (2/3 + 4t/27 + t^2/81) >= 0), and for t > 0
//   t^(1/4) + t^(-1/2) / 4 (first order in 1/t; f = e (1/2 + 4 t^(1/4) e^2 + e^3) > 0, e = t^(-1/2) / 4):
// 2-4 steps to round-off for t >= -0.4, up to 6 down to EDEM's break point (t = -0.4708; the
// branch ends at t = -0.4725). cbrt_r_star = R*^(1/3), so that v = R*^(1/3) c^(1/3) needs no cube
// root here. kLanes (the batched kernel, one contact per vector lane): no early exit, a lane that
// has converged keeps its value through kJkrLaneSteps steps, so the result is the same bits.
inline constexpr int kJkrLaneSteps = 8;
template <bool kLanes = false>
inline double jkr_contact_radius(const JkrConstants& k, double r_star, double cbrt_r_star, double delta) {
  const double rc = r_star * k.c, rd = r_star * delta;
  const double v = cbrt_r_star * k.cbrt_c;
  const double t = rd / (rc * v);
  double sigma = 1 + t / 3;
  if (t > 0) {
    const double root_t = std::sqrt(t);
    const double bound = std::sqrt(root_t) + 0.25 / root_t;
    sigma = bound < sigma ? bound : sigma;  // fmin, as a select (vectorises)
  }
  int converged = 0;  // an int: one-bit arithmetic does not vectorise
#pragma GCC unroll 8
  for (int it = 0; it < (kLanes ? kJkrLaneSteps : 30); ++it) {
    const double s2 = sigma * sigma, s3 = s2 * sigma;
    const double f = s3 * sigma - sigma - t, df = 4 * s3 - 1, d2f = 12 * s2;
    const double step = 2 * f * df / (2 * df * df - f * d2f);
    if (!converged) {
      sigma -= step;
      converged = std::fabs(step) <= 1e-13 * sigma;
    }
    if constexpr (!kLanes)
      if (converged) break;
  }
  const double s = sigma * v;
  return s * s;
}
inline double jkr_contact_radius(double e_star, double r_star, double gamma, double delta) {
  return jkr_contact_radius(jkr_constants(e_star, gamma), r_star, std::cbrt(r_star), delta);
}

}  // namespace pumpsim::dem
