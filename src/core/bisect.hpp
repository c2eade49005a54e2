// The root of a continuous increasing function by bisection: the one root finder of the project's
// formulas (cheap, monotone functions: the Excess Paste Theory's cubics, the slump's yield stress).
#pragma once
#include <algorithm>
#include <cmath>

namespace pumpsim {

// Root of f on [lo, hi] with f(lo) < 0 < f(hi), to a width of rel_tol x max(|hi|, 1e-300).
template <class F>
double bisect_increasing(F&& f, double lo, double hi, double rel_tol = 1e-13) {
  for (int i = 0; i < 200 && (hi - lo) > rel_tol * std::max(std::abs(hi), 1e-300); ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace pumpsim
