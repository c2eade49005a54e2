// Normal contact laws, as pure functions. delta is the overlap (> 0 in contact), R*, E* mixed.
#pragma once
#include <cmath>

#include "src/core/units.hpp"

namespace pumpsim::dem {

enum class NormalLaw { Hertz, Jkr };

// Hertz (Johnson 1985, eq. 4.23): F = 4/3 E* sqrt(R*) delta^1.5, contact radius a = sqrt(R* delta).
inline double hertz_force(double e_star, double r_star, double delta) {
  return 4.0 / 3.0 * e_star * std::sqrt(r_star) * delta * std::sqrt(delta);
}
// Normal contact stiffness S_n = dF/ddelta = 2 E* a (EDEM manual, Hertz-Mindlin).
inline double normal_stiffness(double e_star, double contact_radius) { return 2 * e_star * contact_radius; }

// JKR in EDEM's form (Johnson, Kendall, Roberts 1971; EDEM manual "Hertz-Mindlin with JKR"):
//   F(a)     = 4 E* a^3 / (3 R*) - 4 sqrt(pi gamma E*) a^1.5
//   delta(a) = a^2 / R* - sqrt(4 pi gamma a / E*)
// on the same curve loading and unloading, acting down to delta_c = delta(a_c),
//   a_c = [9 pi gamma R*^2 / (2 E*) (3/4 - 1/sqrt 2)]^(1/3), zero beyond.
// On this curve the largest pull is 3 pi gamma R*; F(a_c) = -1.5 pi gamma R* (EDEM's "pull-off").
inline double jkr_force_from_contact_radius(double e_star, double r_star, double gamma, double a) {
  return 4 * e_star * a * a * a / (3 * r_star) - 4 * std::sqrt(units::pi * gamma * e_star) * a * std::sqrt(a);
}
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

// The contact radius on the stable (large-a) branch for a given overlap: the root of
// s^4 - R* c s - R* delta = 0 with s = sqrt(a), c = sqrt(4 pi gamma / E*). f is convex in s,
// so Newton from a start on the right of the root converges monotonically (8 steps: 1e-15).
inline double jkr_contact_radius(double e_star, double r_star, double gamma, double delta) {
  const double c = std::sqrt(4 * units::pi * gamma / e_star);
  const double rc = r_star * c, rd = r_star * delta;
  double s = std::fmax(std::sqrt(std::sqrt(2 * std::fabs(rd))), std::cbrt(2 * rc));
  for (int it = 0; it < 30; ++it) {
    const double s3 = s * s * s;
    const double f = s3 * s - rc * s - rd;
    const double step = f / (4 * s3 - rc);
    s -= step;
    if (std::fabs(step) <= 1e-14 * s) break;
  }
  return s * s;
}

}  // namespace pumpsim::dem
