#include "models/dem/pump/pipe_path.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

double PipePath::bend_length_m() const { return 0.5 * units::pi * bend_radius_m; }
double PipePath::total_length_m() const { return horizontal_length_m + bend_length_m() + vertical_length_m; }
Vec3 PipePath::bend_centre() const { return {horizontal_length_m, 0, bend_radius_m}; }
Vec3 PipePath::vertical_start() const { return {horizontal_length_m + bend_radius_m, 0, bend_radius_m}; }

Vec3 PipePath::point(double s) const {
  s = std::clamp(s, 0.0, total_length_m());
  if (s <= horizontal_length_m) return {s, 0, 0};
  if (s <= horizontal_length_m + bend_length_m()) {
    const double angle = (s - horizontal_length_m) / bend_radius_m;
    return bend_centre() + Vec3{bend_radius_m * std::sin(angle), 0, -bend_radius_m * std::cos(angle)};
  }
  return vertical_start() + Vec3{0, 0, s - horizontal_length_m - bend_length_m()};
}

Vec3 PipePath::tangent(double s) const {
  s = std::clamp(s, 0.0, total_length_m());
  if (s <= horizontal_length_m) return {1, 0, 0};
  if (s <= horizontal_length_m + bend_length_m()) {
    const double angle = (s - horizontal_length_m) / bend_radius_m;
    return {std::cos(angle), 0, std::sin(angle)};
  }
  return {0, 0, 1};
}

double PipePath::arc_length_of(const Vec3& p) const {
  // Nearest of the three pieces' nearest points.
  const double s_h = std::clamp(p.x, 0.0, horizontal_length_m);
  const double d_h = norm(p - Vec3{s_h, 0, 0});
  const Vec3 rel = p - bend_centre();
  double angle = std::atan2(rel.x, -rel.z);  // 0 at the bend's start, pi/2 at its end
  angle = std::clamp(angle, 0.0, 0.5 * units::pi);
  const double s_b = horizontal_length_m + bend_radius_m * angle;
  const double d_b = norm(p - point(s_b));
  const double z_v = std::clamp(p.z - bend_radius_m, 0.0, vertical_length_m);
  const double s_v = horizontal_length_m + bend_length_m() + z_v;
  const double d_v = norm(p - point(s_v));
  if (d_h <= d_b && d_h <= d_v) return s_h;
  return d_b <= d_v ? s_b : s_v;
}

int PipePath::stage_of(double s) const {
  if (s < horizontal_length_m) return 0;
  if (s < horizontal_length_m + bend_length_m()) return 1;
  return 2;
}

PipePath pipe_path_from_circuit(const Circuit& c, const std::string& file) {
  const auto bad = [&](const std::string& what) {
    return InputError(file, 0, 0,
                      fmt::format("the DEM pumping pipe must be straight (rise 0), 90 deg bend rising, "
                                  "straight (rising its length), one diameter: {}",
                                  what));
  };
  if (c.sections.size() != 3) throw bad(fmt::format("{} sections found", c.sections.size()));
  const auto& h = c.sections[0];
  const auto& b = c.sections[1];
  const auto& v = c.sections[2];
  if (h.is_bend() || std::abs(h.rise_m) > 1e-9) throw bad("section 1 is not a horizontal straight");
  if (!b.is_bend() || std::abs(b.bend_angle_rad - 0.5 * units::pi) > 1e-3 || b.rise_m <= 0)
    throw bad("section 2 is not a 90 deg bend turning upward");
  if (v.is_bend() || std::abs(v.rise_m - v.length_m) > 1e-9) throw bad("section 3 is not vertical");
  if (std::abs(h.diameter_m - b.diameter_m) > 1e-12 || std::abs(h.diameter_m - v.diameter_m) > 1e-12)
    throw bad("the diameters differ");
  PipePath p;
  p.horizontal_length_m = h.length_m;
  p.bend_radius_m = b.bend_radius_m;
  p.vertical_length_m = v.length_m;
  p.diameter_m = h.diameter_m;
  return p;
}

}  // namespace pumpsim::dem
