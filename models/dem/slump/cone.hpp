// The slump cone of GB/T 50080-2016 as Hao et al. (2021) used it (sections 2.2.1, 3.4.1): a
// frustum 100 mm across at the top, 200 mm at the base and 300 mm high, standing on a steel plate
// and lifted at 0.06 m/s.
#pragma once

namespace pumpsim::dem {

struct SlumpCone {
  double bottom_radius_m = 0.100;
  double top_radius_m = 0.050;
  double height_m = 0.300;

  // Radius of the inner surface at height z above the plate (linear, extrapolated beyond [0, h]).
  double radius_at_height(double z) const;
  double volume_m3() const;
  // Half-angle of the cone's surface against its axis: tan a = (R_bottom - R_top) / h.
  double half_angle_rad() const;
  // The same cone, every length times `factor` (quick runs and tests).
  SlumpCone scaled(double factor) const;
};

// Volume of a frustum of a cone: V = pi h / 3 (R^2 + R r + r^2).
double frustum_volume(double bottom_radius, double top_radius, double height);

}  // namespace pumpsim::dem
