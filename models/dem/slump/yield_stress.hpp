// The yield stress a slump and a slump-flow stand for, as pure functions: each number of the test
// read through the closed form of a Bingham material that stops where its stress falls to its
// yield stress. A material with one yield stress gives the same value from both; a different value
// from each says the cone test saw two strengths (docs/dem-slump.md, "Two strengths"):
//
// - Slump (Pashias et al. 1996 for a cylinder; Schowalter & Christensen 1998 for a cone; here for
//   the frustum of GB/T 50080): at depth y below the top of the filled cone, the vertical stress is
//   sigma(y) = rho g V(y) / A(y), V the volume above and A the section. Above y0, sigma < 2 tau0
//   (the Tresca limit) and the material keeps its height; below, each slice flattens until its
//   stress is 2 tau0 (incompressible: its height times sigma(y) / (2 tau0) is kept), so the final
//   height is h = y0 + integral_{y0}^{H} 2 tau0 / sigma(y) dy and the slump H - h. For a cylinder
//   this is Pashias's s/H = 1 - 2 t (1 - ln 2 t), t = tau0 / (rho g H).
// - Slump-flow (Roussel & Coussot 2005, the spreading limit where the heap is thin against its
//   radius): tau0 = 225 rho g Omega^2 / (128 pi^2 R^5), Omega the volume, R = slump-flow / 2.
#pragma once

#include "models/dem/slump/cone.hpp"

namespace pumpsim::dem {

// The slump (m) of a Bingham material of yield stress tau0 (Pa) and density rho (kg/m3) in `cone`.
// 0 when the material holds its shape (sigma at the base <= 2 tau0); the cone's height at tau0 = 0.
double bingham_slump_m(const SlumpCone& cone, double yield_stress_Pa, double density_kg_m3);
// The yield stress (Pa) whose bingham_slump_m is `slump_m` (0 < slump < height; bisection, to 1e-12
// relative). Throws std::invalid_argument outside that range or for a density <= 0.
double yield_stress_from_slump_Pa(const SlumpCone& cone, double slump_m, double density_kg_m3);
// Roussel & Coussot (2005): tau0 = 225 rho g Omega^2 / (128 pi^2 R^5), R = spread diameter / 2.
double yield_stress_from_spread_Pa(double volume_m3, double spread_diameter_m, double density_kg_m3);

// Both readings of one test and their ratio (slump's / spread's).
struct TwoStrengths {
  double from_slump_Pa = 0;
  double from_spread_Pa = 0;
  double ratio() const { return from_spread_Pa > 0 ? from_slump_Pa / from_spread_Pa : 0.0; }
};
TwoStrengths two_strengths(const SlumpCone& cone, double slump_m, double spread_diameter_m, double density_kg_m3);

}  // namespace pumpsim::dem
