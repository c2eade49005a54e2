// Measuring a slump test from particle positions, as GB/T 50080-2016 measures the concrete:
//  - slump: the standard's, the cone height minus the highest point of the slumped concrete. The
//    plan around the axis is cut into square columns one largest-particle diameter wide; each
//    column's top is its highest particle top (z + r); the highest point is the highest top of the
//    columns whose centres lie within `axis_radius` of the axis, passing over a column that
//    stands more than half a column above all its neighbours (a sphere perched alone on the heap).
//  - slump-flow: the mean of the largest spread diameter and the diameter perpendicular to it
//    (the standard's two diameters). The spread along a direction is the extent of the continuous
//    mass in a strip along that line through the axis: walking out from the axis, a particle
//    extends the edge when it starts less than `gap` beyond the edge reached so far, so an
//    aggregate that rolled away alone (which the standard's ruler ignores) is not counted.
#pragma once
#include <vector>

#include "models/dem/engine/vec3.hpp"

namespace pumpsim::dem {

struct SlumpGauge {
  double axis_x_m = 0, axis_y_m = 0;  // the cone's axis on the plate
  double axis_radius_m = 0.05;        // columns whose centres lie this close count for the top
  double column_m = 0.02;             // column width (use the largest particle diameter)
  double strip_half_width_m = 0.02;   // half-width of the strip a spread diameter is read in
  double gap_m = 0.02;                // largest gap the continuous mass may have
  double angle_step_deg = 1;          // directions scanned for the largest diameter
};

// A gauge with the widths set from the particles: column, strip half-width and gap all equal to
// the largest diameter; axis radius as given.
SlumpGauge gauge_for(const std::vector<double>& radii, double axis_radius_m);

// Height of the highest point of the concrete near the axis, m above the plate (0 when no column is
// near).
double top_height_m(const std::vector<Vec3>& positions, const std::vector<double>& radii, const SlumpGauge& g);

// Extent of the continuous mass along the line through the axis at angle theta (rad) in the
// plate's plane, from edge to edge, m.
double spread_diameter_m(const std::vector<Vec3>& positions, const std::vector<double>& radii,
                         const SlumpGauge& g, double theta_rad);

struct SlumpFlow {
  double largest_m = 0;        // the largest diameter over the directions scanned
  double largest_angle_rad = 0;
  double perpendicular_m = 0;  // the diameter at right angles to it
  double mean_m = 0;           // slump-flow = (largest + perpendicular) / 2
  // The diameter along each direction scanned, at pi * i / n for i = 0 ... n - 1 (n = 180 /
  // angle_step_deg): how round the heap is.
  std::vector<double> diameter_by_angle_m;
};
SlumpFlow slump_flow(const std::vector<Vec3>& positions, const std::vector<double>& radii, const SlumpGauge& g);

// GB/T 50080-2016: the slump-flow is the mean of the two diameters when they differ by less than
// 50 mm (else the test is not valid).
inline bool diameters_agree_gbt(double largest_m, double perpendicular_m) {
  return largest_m - perpendicular_m < 0.050 && perpendicular_m - largest_m < 0.050;
}

// The surface of the heap along a line through the axis: for bins of width `bin_m` of the signed
// distance s along the line, the highest particle top among the particles in the strip
// (NaN where the bin is empty). s_m holds the bin centres.
struct HeightProfile {
  std::vector<double> s_m, height_m;
};
HeightProfile height_profile(const std::vector<Vec3>& positions, const std::vector<double>& radii,
                             const SlumpGauge& g, double theta_rad, double half_length_m, double bin_m);

// The bulk of the heap (or of the fill in the cone), the plate at z = 0:
//  - envelope volume: the volume under the highest sphere surface above each cell of a square grid
//    `cell_m` wide (the height above the cell's centre times the cell's area, summed): the voids
//    inside the mass count, the dips between the spheres at its surface and the gaps reaching the
//    plate between spheres do not (a sphere alone on the plate: (5/3) pi r^3, as is each sphere of
//    a square monolayer);
//  - core solid fraction: the share of the points of a lattice (spacing `cell_m`) inside a sphere,
//    in the cylinder r < core_radius_m about the axis (x = y = 0) between one largest diameter above
//    the plate and one largest diameter below the envelope's surface above the point: the packing
//    away from its faces, where the fill and the heap can be compared (the fresh concrete, whose
//    paste fills the voids, keeps its volume as it slumps; a packing of spheres may compact).
struct HeapBulk {
  double solid_volume_m3 = 0;      // sum of 4/3 pi r^3
  double envelope_volume_m3 = 0;   // under the surface
  double core_solid_fraction = 0;  // 0 when the core holds no lattice point
  long core_points = 0;            // lattice points in the core
};
HeapBulk heap_bulk(const std::vector<Vec3>& positions, const std::vector<double>& radii, double cell_m,
                   double core_radius_m);

}  // namespace pumpsim::dem
