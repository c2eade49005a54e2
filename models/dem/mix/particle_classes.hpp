// The DEM particles of a mix: CAP (coarse aggregate plus its excess-paste layer, Table 2 grading)
// and MP (mortar as uniform spheres, section 2.3), and how many of each fill a given volume.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "models/dem/mix/excess_paste.hpp"

namespace pumpsim::dem {

// Share of the plug's volume the generated particles fill (assumed: a dense random packing of
// the CAP/MP mixture that the plug generator reaches without overlaps; see models/dem/pump).
inline constexpr double kDefaultPlugSolidFraction = 0.58;

enum class ParticleKind { CAP, MP };
const char* to_string(ParticleKind k);

// The engine's phases of the pump and slump cases (the paper's separate single-phase element mode,
// section 3.1): indices into MaterialSet::phases, CAP first.
enum Phase : std::uint8_t { kPhaseCap = 0, kPhaseMp = 1 };
inline Phase phase_of(ParticleKind k) { return k == ParticleKind::CAP ? kPhaseCap : kPhaseMp; }

struct ParticleClass {
  ParticleKind kind = ParticleKind::CAP;
  double diameter_m = 0;       // DEM sphere (CAP: aggregate + 2 delta_pex)
  double core_diameter_m = 0;  // the aggregate inside (MP: same as diameter)
  double density_kg_m3 = 0;
  double solid_volume_fraction = 0;  // share of the particles' total volume
};

// All classes (CAP classes first, in grading order, then the one MP class). Volume shares follow
// V_c : V_m of eqs. (11)-(12); within the CAP phase each class holds N_i pi/6 D_i^3.
std::vector<ParticleClass> particle_classes(const ExcessPasteResult& ept, double mp_diameter_m);

// Particles of each class whose volumes sum (up to rounding to whole particles) to
// solid_volume_m3: the concrete's volume times the solid fraction the packing reaches.
std::vector<long> particle_counts(const std::vector<ParticleClass>& classes, double solid_volume_m3);

// Number-mean diameter of a particle set (Gu et al.'s ratio uses it: pipe / mean > 11.5).
double number_mean_diameter_m(const std::vector<ParticleClass>& classes,
                              const std::vector<long>& counts);

}  // namespace pumpsim::dem
