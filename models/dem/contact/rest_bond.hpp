// Rest bonds: the structural build-up of fresh concrete at rest (thixotropy; Roussel 2006, "A
// thixotropy model for fresh fluid concretes", Cem. Concr. Res. 36), as a contact law with a memory.
// The sphere-sphere contacts that touch at a given instant (Simulation::bond_touching_pairs: in the
// slump case, the fill that has stood in the cone, as the cone starts to rise) are bonded. A bonded
// contact follows the JKR curve of scale x its pair's surface energy gamma (normal.hpp: its
// adhesion, and so its tensile force at any overlap, grow with the scale), with
//   - the break point of the unbonded contact: it breaks where an unbonded pair of the same R*
//     would, at EDEM's delta_c of gamma (the bond adds strength, not reach: the neighbour list's
//     reach is the unbonded one);
//   - the friction and rolling limits of the unbonded contact (their load measured from the
//     unbonded break point, 1.5 pi gamma R*).
// A bond that breaks is lost for good: the pair, touching again, is an ordinary contact. Contacts
// made after the instant of bonding are never bonded. Sphere-wall contacts are not bonded.
// Closed form (tests/dem/test_rest_bond.cpp): at zero overlap a JKR contact pulls with
// (8/3) pi gamma R* (a^3 = 4 pi gamma R*^2 / E* at delta = 0), a bonded one with (8/3) pi scale gamma R*.
#pragma once
#include "models/dem/contact/mixing.hpp"
#include "models/dem/contact/normal.hpp"

namespace pumpsim::dem {

// The pair parameters of a bonded contact from its pair's (scale >= 1; under JKR with gamma > 0).
inline PairParameters rest_bond_parameters(const PairParameters& p, double scale) {
  PairParameters b = p;
  if (p.surface_energy_J_m2 <= 0 || p.effective_youngs_Pa <= 0) return b;
  b.jkr = jkr_constants(p.effective_youngs_Pa, scale * p.surface_energy_J_m2);
  b.jkr.critical_overlap_per_cbrt_r = p.jkr.critical_overlap_per_cbrt_r;  // the unbonded break point
  return b;
}

}  // namespace pumpsim::dem
