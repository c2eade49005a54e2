// `pumpsim export liggghts`: the pump case as a LIGGGHTS 3.8 input deck, at full scale by default
// (4 mm mortar particles, the glass's real modulus), for a cluster (`mpirun -np N liggghts -in
// in.pump`). The same plug generator, pipe and contact coefficients as `pumpsim dem pump`.
//
// Written to the output folder: in.pump (the deck), plug.data (read_data, atom_style granular:
// id type diameter density x y z; type 1 CAP, 2 MP, 3 the steel of the walls), pipe.stl and
// piston.stl (meshes), README.txt (how to run, what it costs, what was assumed).
//
// Differences from the paper's EDEM model, labelled: LIGGGHTS 3.8 has no JKR; the deck uses
// Hertz-Mindlin with sjkr cohesion, its energy density k chosen per pair so that sjkr's force at
// the JKR zero-load contact radius a0 = (9 pi gamma R*^2 / E*)^(1/3) equals EDEM's pull-off
// 1.5 pi gamma R*: k = 1.5 gamma R* / a0^2 (R* of representative radii: mean CAP, MP, wall). The
// piston follows the pipe in three moves (move/mesh linear, rotate about the bend centre, linear).
#pragma once
#include <cstdint>
#include <string>

#include "models/dem/pump/pump_setup.hpp"

namespace pumpsim::dem {

struct LiggghtsExportSpec {
  PumpSetupSpec setup;  // reduction.mp_diameter_m = 0.004 and shear_modulus_scale = 1 by default here
  double end_time_s = 0;          // 0: until the plug's front reaches the top of the vertical pipe
  double rayleigh_fraction = 0.2; // time step = this x the smallest particle's Rayleigh step
  std::int64_t thermo_interval_steps = 0;  // 0: about every 1 ms of simulated time
  std::int64_t dump_interval_steps = 0;    // 0: about every 50 ms
  std::string out_dir;
};

LiggghtsExportSpec default_liggghts_export();  // full scale

struct LiggghtsExportResult {
  std::size_t particles = 0;
  double time_step_s = 0;
  std::int64_t total_steps = 0;
  double end_time_s = 0;
  std::string deck_path;
};

// Writes the folder (files atomically; the folder is created). Throws like make_pump_setup.
LiggghtsExportResult export_liggghts(const LiggghtsExportSpec& spec);

// sjkr energy density matching EDEM's JKR pull-off at the zero-load contact radius (see above).
double sjkr_energy_density_matching_jkr(double surface_energy_J_m2, double r_star_m, double e_star_Pa);

}  // namespace pumpsim::dem
