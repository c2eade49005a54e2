// Cohesion laws added to a normal law (JKR carries its own adhesion: see normal.hpp).
// sjkr (LIGGGHTS `cohesion sjkr`): F = -k A, k the cohesion energy density (J/m^3), A the area
// of the circle where the two undeformed spheres intersect:
//   pair: A = pi/4 (d - Ri - Rj)(d + Ri - Rj)(d - Ri + Rj)(d + Ri + Rj) / d^2 (with sign: > 0)
//   wall: A = pi (R^2 - d^2), d the distance from the centre to the wall.
#pragma once
#include "models/dem/contact/law_table.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

// (d + Ri - Rj)(d - Ri + Rj) = d^2 - (Ri - Rj)^2; inv_d = 1 / d (the caller has it).
inline double sjkr_sphere_area(double ri, double rj, double d, double inv_d) {
  const double diff = ri - rj;
  return -units::pi / 4 * ((d - ri - rj) * (d * d - diff * diff) * (d + ri + rj)) * (inv_d * inv_d);
}
inline double sjkr_wall_area(double r, double d) { return units::pi * (r * r - d * d); }
inline double sjkr_force(double energy_density, double area) { return energy_density * area; }

}  // namespace pumpsim::dem
