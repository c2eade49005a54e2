// How a DEM case of the paper is reduced to run on a small machine. The pumping case
// (models/dem/pump) and the slump case (models/dem/slump) share these options and defaults; the
// CLI reads them with the same flags (src/cli/dem_flags.hpp). Each reduction is documented with
// its effect on the headline numbers in docs/dem-pump.md (sensitivity tables).
#pragma once
#include <cstdint>
#include <string>

namespace pumpsim::dem {

struct DemReduction {
  // Mortar particle diameter. The paper used 4 mm (section 2.3); larger spheres mean far fewer
  // particles. Gu et al.'s rule quoted by the paper: container size / mean particle size > 11.5.
  double mp_diameter_m = 0.008;
  // Factor on the glass's and steel's shear modulus (the paper's 1.97 GPa glass needs a time step
  // of a few microseconds); a softer material allows a proportionally larger step,
  // dt ~ 1/sqrt(G). Overlaps grow as the stiffness falls: the engine's overlap check guards it.
  double shear_modulus_scale = 0.01;
  // Random seed of the particle generator.
  std::uint64_t seed = 1;
  // OpenMP threads of the engine (results identical for the same seed and thread count).
  int threads = 1;
  // A fixed time step (s); 0: the case's automatic one (a safety factor times the Rayleigh time
  // step). Refused above 40 % of the Rayleigh time step (models/dem/engine/limits.hpp).
  double time_step_s = 0;

  // One line for reports: "MP 8 mm, G x 0.01, seed 1, 1 thread" (", dt 2e-05 s" when fixed).
  std::string describe() const;
};

}  // namespace pumpsim::dem
