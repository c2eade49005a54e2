#include "models/dem/engine/walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/core/units.hpp"

namespace pumpsim::dem {

WallContactGeometry wall_contact_geometry(const Wall& w, const Vec3& c, double r) {
  WallContactGeometry g;
  const Vec3 rel = c - w.origin;
  switch (w.shape) {
    case WallShape::Plane: return wall_contact_geometry_shape<WallShape::Plane>(w, c, r);
    case WallShape::Disc: return wall_contact_geometry_shape<WallShape::Disc>(w, c, r);
    case WallShape::Cylinder: return wall_contact_geometry_shape<WallShape::Cylinder>(w, c, r);
    case WallShape::Torus: {
      const Vec3 in_plane = rel - w.axis * dot(rel, w.axis);
      const double rho = norm(in_plane);
      if (rho <= 0) return g;
      const Vec3 side = cross(w.axis, w.reference);
      const double across = dot(in_plane, side);
      if (across < 0 && w.sweep_rad <= units::pi) return g;  // before the start: no atan2
      double phi = std::atan2(across, dot(in_plane, w.reference));
      if (phi < 0) phi += 2 * units::pi;
      if (phi > w.sweep_rad) return g;
      const Vec3 tube_centre = w.origin + in_plane * (w.radius / rho);
      const Vec3 off = c - tube_centre;
      const double d = norm(off);
      if (d <= 0) return g;
      const Vec3 out = off * (1.0 / d);
      g.candidate = true;
      g.overlap = r - (w.tube_radius - d);
      g.normal = -out;
      g.contact_point = tube_centre + out * w.tube_radius;
      return g;
    }
    case WallShape::Cone: {
      const double z = dot(rel, w.axis);
      const Vec3 radial = rel - w.axis * z;
      const double rho = norm(radial);
      const Vec3 out = rho > 0 ? radial * (1.0 / rho) : w.reference;
      // Closest point of the generatrix segment (z, rho) from (0, r0) to (h, r1).
      const double dz = w.length, dr = w.top_radius - w.radius;
      const double len2 = dz * dz + dr * dr;
      const double t = std::clamp(((z - 0) * dz + (rho - w.radius) * dr) / len2, 0.0, 1.0);
      const double zc = t * dz, rc = w.radius + t * dr;
      if (z < -r || z > w.length + r) return g;
      const double ez = z - zc, er = rho - rc;
      const double d = std::sqrt(ez * ez + er * er);
      // A thin shell touched from either side (the slump cone lifts away from spheres that have
      // flowed out below its rim, so those must not be pushed back inside).
      if (d <= 0) return g;
      g.candidate = true;
      g.overlap = r - d;
      g.normal = (w.axis * ez + out * er) * (1.0 / d);  // from the surface to the centre
      g.contact_point = w.origin + w.axis * zc + out * rc;
      return g;
    }
  }
  return g;
}

bool wall_may_touch_within(const Wall& w, const Vec3& c, double r, double range, double margin) {
  // The quick test at range + margin (every distance and limit it takes moves by no more than
  // the sphere's centre, and is widened by its range), then the limits it leaves out.
  if (!wall_may_touch(w, c, r, range + margin)) return false;
  const Vec3 rel = c - w.origin;
  switch (w.shape) {
    case WallShape::Plane:
    case WallShape::Disc:
    case WallShape::Cylinder: return true;
    case WallShape::Torus: {
      if (w.sweep_rad > units::pi) return true;  // the sector is then no intersection of two half-planes
      // The sector [0, sweep] about the axis: the quick test took the half-plane past its start;
      // here the one before its end, within the margin.
      const Vec3 side = cross(w.axis, w.reference);
      const Vec3 in_plane = rel - w.axis * dot(rel, w.axis);
      const double beyond_end = dot(in_plane, side * std::cos(w.sweep_rad) - w.reference * std::sin(w.sweep_rad));
      return beyond_end <= margin;
    }
    case WallShape::Cone: {
      const double z = dot(rel, w.axis);
      if (z < -r - margin || z > w.length + r + margin) return false;
      const double rho = std::sqrt(std::max(0.0, norm2(rel) - z * z));
      const double dz = w.length, dr = w.top_radius - w.radius;
      const double t = std::clamp((z * dz + (rho - w.radius) * dr) / (dz * dz + dr * dr), 0.0, 1.0);
      const double ez = z - t * dz, er = rho - (w.radius + t * dr);
      const double reach = r + range + margin;  // the distance to the generatrix, as in wall_contact_geometry
      return ez * ez + er * er < reach * reach;
    }
  }
  return true;
}

double wall_pose_change(const Wall& before, const Wall& now, double reach) {
  constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  if (before.shape != now.shape || before.material != now.material || before.inside != now.inside ||
      before.radius != now.radius || before.tube_radius != now.tube_radius || before.top_radius != now.top_radius ||
      before.length != now.length || before.sweep_rad != now.sweep_rad)
    return kUnbounded;
  const double shift = norm(now.origin - before.origin);
  const double turn = norm(now.axis - before.axis) + norm(now.reference - before.reference);
  if (turn == 0) return shift;
  // The largest distance from the origin of a centre that may touch: a point's coordinates along
  // the axis, the reference and their cross product each move by at most its distance times the
  // turn of their vector (the cross product's by the sum of both), in all by less than 2 x distance
  // x (|d axis| + |d reference|).
  double extent = kUnbounded;
  switch (now.shape) {
    case WallShape::Plane: break;
    case WallShape::Disc: extent = now.radius + reach; break;
    case WallShape::Cylinder:
      if (now.length > 0) extent = now.radius + now.length + 2 * reach;
      break;
    case WallShape::Torus: extent = now.radius + now.tube_radius + reach; break;
    case WallShape::Cone: extent = std::max(now.radius, now.top_radius) + now.length + 2 * reach; break;
  }
  return shift + 2 * extent * turn;
}

Wall make_plane(std::string name, int material, Vec3 point, Vec3 normal) {
  Wall w;
  w.name = std::move(name);
  w.shape = WallShape::Plane;
  w.material = material;
  w.origin = point;
  w.axis = normalized(normal);
  return w;
}

Wall make_disc(std::string name, int material, Vec3 centre, Vec3 normal, double radius) {
  Wall w = make_plane(std::move(name), material, centre, normal);
  w.shape = WallShape::Disc;
  w.radius = radius;
  return w;
}

Wall make_cylinder(std::string name, int material, Vec3 start, Vec3 axis, double radius, double length,
                   bool inside) {
  Wall w;
  w.name = std::move(name);
  w.shape = WallShape::Cylinder;
  w.material = material;
  w.origin = start;
  w.axis = normalized(axis);
  w.radius = radius;
  w.length = length;
  w.inside = inside;
  return w;
}

Wall make_torus(std::string name, int material, Vec3 centre, Vec3 plane_normal, Vec3 start_direction,
                double bend_radius, double tube_radius, double sweep_rad) {
  Wall w;
  w.name = std::move(name);
  w.shape = WallShape::Torus;
  w.material = material;
  w.origin = centre;
  w.axis = normalized(plane_normal);
  w.reference = normalized(start_direction - w.axis * dot(start_direction, w.axis));
  w.radius = bend_radius;
  w.tube_radius = tube_radius;
  w.sweep_rad = sweep_rad;
  return w;
}

Wall make_cone(std::string name, int material, Vec3 bottom_centre, Vec3 axis, double bottom_radius,
               double top_radius, double height) {
  Wall w;
  w.name = std::move(name);
  w.shape = WallShape::Cone;
  w.material = material;
  w.origin = bottom_centre;
  w.axis = normalized(axis);
  const Vec3 trial = std::fabs(w.axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  w.reference = normalized(trial - w.axis * dot(trial, w.axis));
  w.radius = bottom_radius;
  w.top_radius = top_radius;
  w.length = height;
  return w;
}

}  // namespace pumpsim::dem
