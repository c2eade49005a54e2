// `pumpsim export liggghts-slump`: the DEM slump test (Hao et al. 2021, sections 3.4.1 and 4.1) as a
// LIGGGHTS 3.8 input deck, at full scale by default (4 mm mortar particles, the glass's real
// modulus), so that the slump calibration can be repeated on a cluster (`mpirun -np N liggghts -in
// in.slump`); `pumpsim import liggghts-slump DIR` measures the run's last dump with pumpsim's own
// gauge (measure.hpp).
//
// Written to the output folder: in.slump (the deck), fill.data (the cone's filling from pumpsim's
// seeded generator, make_slump_filling: the same particles as `pumpsim dem slump` with the same
// mix, reduction and seed; atom_style granular: id type diameter density x y z; types 1 CAP, 2 MP,
// 3 the steel of the cone and the plate), cone.stl (the frustum's inner surface from the plate to
// the collar's top, open at both ends: as run_slump's cone wall), plate.stl (the 1500 mm steel
// plate, two triangles), README.txt, pumpsim_case.json (what the import needs).
//
// The deck: the pump deck's materials and contacts (deck_parts.hpp: Hertz-Mindlin, sjkr matched to
// JKR, cdt rolling friction; data/contact_parameters.csv); then the procedure of run_slump:
//  1. settle with the cone fixed, by pumpsim's rule: sampled every sample interval (0.01 s), it
//     stops once the rms speed sqrt(2 (E_trans + E_rot) / M) stayed below the settle speed for the
//     hold time, not before settle_min_s, at the latest at settle_max_s (a loop of short runs);
//  2. strike-off: the particles whose centre is above the rim deleted (region + delete_atoms);
//  3. lift at 0.06 m/s for a fixed time (cone height + largest particle diameter) / speed: the
//     upper bound of pumpsim's clearance rule (the cone's rim above the concrete's top plus one
//     diameter, the top never above the rim plus a radius); then the cone stops (pumpsim's keeps
//     rising, clear of the concrete);
//  4. flow until pumpsim's stop rule (rms speed below the stop speed for the hold time), at the
//     latest max_flow_time_s after the lift started.
// Dumps (post/): settled.txt (end of settling), lift_start.txt (after the strike-off), dump*.txt
// and cone*.stl at intervals, final.txt at the end.
#pragma once
#include <cstdint>
#include <string>

#include "models/dem/slump/slump_case.hpp"

namespace pumpsim::dem {

struct LiggghtsSlumpExportSpec {
  SlumpSpec slump;             // reduction.mp_diameter_m = 0.004 and shear_modulus_scale = 1 by default here
  double dump_interval_s = 0.25;   // dump*.txt and cone*.stl (as `dem slump`'s VTK snapshots)
  int cone_facets_around = 64;     // the cone mesh's facets around the axis (assumed: faces within 0.12 %
                                   // of the radius, 1 - cos(pi / 64))
  std::string out_dir;
};

LiggghtsSlumpExportSpec default_liggghts_slump_export();  // full scale

struct LiggghtsSlumpExportResult {
  std::size_t particles = 0;          // generated (before the strike-off)
  double time_step_s = 0;
  double lift_time_s = 0;             // the fixed lift
  std::int64_t sample_steps = 0;      // the stop rules' sampling interval, in steps
  std::int64_t max_steps = 0;         // settle_max_s + max_flow_time_s
  std::string deck_path;
};

// Writes the folder (files atomically; the folder is created). Throws like make_slump_filling.
LiggghtsSlumpExportResult export_liggghts_slump(const LiggghtsSlumpExportSpec& spec);

// `pumpsim import liggghts-slump DIR`: reads DIR/pumpsim_case.json, DIR/post/lift_start.txt (the fill
// height at the axis, as run_slump measures it after the strike-off) and the run's last dump
// (post/final.txt, or the highest-step post/dump*.txt of a run still going), measures the slump and
// the slump-flow with run_slump's gauge, and writes out_dir/slump_summary.json. Throws InputError
// (file:line, what was expected) on bad or truncated input, writing nothing.
struct LiggghtsSlumpImportResult {
  double slump_m = 0, slump_flow_m = 0, time_s = 0;
  std::size_t particles = 0;
  bool finished = false;  // the last dump is final.txt
  std::string dump_path, summary_path;
};
LiggghtsSlumpImportResult import_liggghts_slump(const std::string& run_dir, const std::string& out_dir,
                                                const DemTables& tables);

}  // namespace pumpsim::dem
