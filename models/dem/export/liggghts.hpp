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
// piston follows the pipe in three moves (move/mesh linear/variable with the start-up ramp, rotate
// about the bend centre, linear).
//
// The pipe wall's law (setup.layer): with the lubricating layer (the default of `dem pump`) the pipe
// is a wall of its own type 4 with no sliding friction (the piston, type 3, keeps it), and the
// layer acts through `fix addforce` with atom-style variables: a particle whose gap to the pipe wall
// (straight pipes and bend, from its centre's distance to the centreline) is at most e gets
//   F_i = - A_i (tau0_LL / sqrt(|u_i|^2 + u_eps^2) + eta) u_i,   capped at m_i / (2 dt),
// u_i its centre's velocity in the wall's tangent plane, A_i = f pi r_i^2 with one factor per step
//   f = 2 pi R (s_max - s_min + patch) / sum_band pi r_j^2
// (s the band particles' arc lengths along the centreline): the wetted wall area over the band's
// projected area. pumpsim shares a ring's area among its own band particles (wall_layer.hpp); the
// deck shares the whole wetted area among all band particles: the same total force when the slip
// is uniform, an approximation otherwise (docs/liggghts.md gives its expected error). The force acts
// at the centre (fix addforce has no torque), pumpsim's at the contact point.
//
// Output as it runs (flushed): post/pump.txt (fix ave/time: time, piston force, the plug's extent,
// contacts, the layer's force), the log's thermo table with a progress column; pumpsim_case.json
// (what `pumpsim import liggghts` needs to turn post/pump.txt into summary.json).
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
  // The piston's start-up speed ramp, as `pumpsim dem pump` (pump_case.hpp; 0: a step start).
  double piston_ramp_s = 0.1;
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
// `pumpsim import liggghts DIR`: reads DIR/pumpsim_case.json and DIR/post/pump.txt of an exported
// deck's run and writes pumpsim's summary.json, pressure.csv and plots into out_dir (the same
// writer as `dem pump`). Throws InputError (file:line, what was expected) on bad or truncated input.
struct LiggghtsImportResult {
  std::size_t rows = 0;
  double horizontal_mean_pressure_Pa = 0, horizontal_loss_Pa_per_m = 0, last_time_s = 0;
  std::string summary_path;
};
LiggghtsImportResult import_liggghts(const std::string& run_dir, const std::string& out_dir);

double sjkr_energy_density_matching_jkr(double surface_energy_J_m2, double r_star_m, double e_star_Pa);

}  // namespace pumpsim::dem
