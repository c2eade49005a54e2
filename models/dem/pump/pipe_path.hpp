// The pipe of the DEM pumping model (section 3.4.2, data/circuits/dem_pipe.csv) as a centreline
// in space: a horizontal straight along +x from the origin, a bend turning upward (+z) about a
// centre one bend radius above its start, a vertical straight along +z. The piston follows the
// centreline (the paper's "pumping direction"), so its travel s maps to a pose on this path.
#pragma once
#include <string>

#include "models/dem/engine/vec3.hpp"
#include "src/core/circuit.hpp"

namespace pumpsim::dem {

struct PipePath {
  double horizontal_length_m = 3.2;
  double bend_radius_m = 0.35;
  double vertical_length_m = 1.2;
  double diameter_m = 0.1;

  double bend_length_m() const;  // pi/2 R_b
  double total_length_m() const;
  Vec3 bend_centre() const;      // (L_h, 0, R_b)
  Vec3 vertical_start() const;   // (L_h + R_b, 0, R_b)
  // Point and unit tangent of the centreline at arc length s (clamped to [0, total]).
  Vec3 point(double s) const;
  Vec3 tangent(double s) const;
  // Arc length of the centreline point nearest to p (for stage detection).
  double arc_length_of(const Vec3& p) const;
  // 0 horizontal, 1 bend, 2 vertical: where arc length s lies.
  int stage_of(double s) const;
};

// From a circuit of three sections: straight (horizontal), 90 deg bend rising, straight
// (vertical), one diameter; throws InputError naming the file otherwise.
// The paper's pipe is data/circuits/dem_pipe.csv (DemTables::pipe).
PipePath pipe_path_from_circuit(const Circuit& circuit, const std::string& file);

}  // namespace pumpsim::dem
