// Volumes of the shapes the models are built of (SI: metres in, cubic metres out).
#pragma once

#include "src/core/units.hpp"

namespace pumpsim {

inline double sphere_volume_of_diameter(double d_m) { return units::pi / 6.0 * d_m * d_m * d_m; }
inline double sphere_volume_of_radius(double r_m) { return 4.0 / 3.0 * units::pi * r_m * r_m * r_m; }

}  // namespace pumpsim
