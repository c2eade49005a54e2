#include "models/dem/slump/cone.hpp"

#include <cmath>

#include "src/core/units.hpp"

namespace pumpsim::dem {

double SlumpCone::radius_at_height(double z) const {
  return bottom_radius_m + (top_radius_m - bottom_radius_m) * z / height_m;
}

double SlumpCone::volume_m3() const { return frustum_volume(bottom_radius_m, top_radius_m, height_m); }

double SlumpCone::half_angle_rad() const { return std::atan((bottom_radius_m - top_radius_m) / height_m); }

SlumpCone SlumpCone::scaled(double factor) const {
  return {bottom_radius_m * factor, top_radius_m * factor, height_m * factor};
}

double frustum_volume(double bottom_radius, double top_radius, double height) {
  return units::pi * height / 3.0 *
         (bottom_radius * bottom_radius + bottom_radius * top_radius + top_radius * top_radius);
}

}  // namespace pumpsim::dem
