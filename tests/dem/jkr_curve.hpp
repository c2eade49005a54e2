// JKR in EDEM's form written out independently of models/dem/contact/normal.hpp, for the tests that
// check the engine against it (test_jkr.cpp, test_rest_bond.cpp): F(a), delta(a) and the contact
// radius on the stable branch by bisection.
#pragma once
#include <cmath>

#include "src/core/units.hpp"

namespace pumpsim::testing {

inline double jkr_curve_force(double e, double r, double g, double a) {
  return 4 * e * a * a * a / (3 * r) - 4 * std::sqrt(units::pi * g * e) * std::pow(a, 1.5);
}
inline double jkr_curve_overlap(double e, double r, double g, double a) {
  return a * a / r - std::sqrt(4 * units::pi * g * a / e);
}
// Contact radius on the stable branch (a above the overlap minimum) by bisection.
inline double jkr_stable_radius(double e, double r, double g, double delta) {
  const double a_min = std::cbrt(units::pi * g * r * r / (4 * e));  // d delta / da = 0
  double lo = a_min, hi = 1.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (jkr_curve_overlap(e, r, g, mid) < delta ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace pumpsim::testing
