// Walls as analytic surfaces, each with its own material and motion. A wall touches a sphere at
// the closest point of its surface; the force and torque on each wall are recorded every step.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>

#include "models/dem/engine/vec3.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

enum class WallShape {
  Plane,     // infinite plane through origin, normal `axis`; spheres on the side axis points to
  Disc,      // plane disc of radius `radius` (the piston), same side rule as Plane
  Cylinder,  // cylinder of radius `radius` about the line origin + s axis, s in [0, length]
             // (length 0: unbounded); spheres inside (or outside if !inside)
  Torus,     // torus segment (pipe bend): centre origin, plane normal `axis`, bend radius
             // `radius`, tube radius `tube_radius`, starting at direction `reference` and
             // sweeping `sweep_rad` about axis (right-handed); spheres inside the tube
  Cone,      // cone frustum: bottom centre origin, axis `axis`, bottom radius `radius`, top
             // radius `top_radius` at height `length`; a thin shell touched from either side
};

struct Wall {
  std::string name;
  WallShape shape = WallShape::Plane;
  int material = 0;          // index into MaterialSet::walls
  Vec3 origin;               // m
  Vec3 axis{0, 0, 1};        // unit
  Vec3 reference{1, 0, 0};   // unit, perpendicular to axis (torus start direction)
  double radius = 0;         // m (a plane: the half-width of the square a lubricating layer divides, 0: none)
  double tube_radius = 0;    // m (torus)
  double top_radius = 0;     // m (cone)
  double length = 0;         // m (cylinder, cone height)
  double sweep_rad = 0;      // rad (torus)
  bool inside = true;        // cylinder: spheres inside
  // Rigid motion: velocity of `origin` and angular velocity about `origin`. Without a motion
  // callback the engine moves the wall with them each step.
  Vec3 velocity;             // m/s
  Vec3 angular_velocity;     // rad/s
  // Recorded each step: the total force and torque (about origin) the spheres exert on the wall.
  Vec3 force;                // N
  Vec3 torque;               // N m
};

// Geometry of one sphere-wall contact: overlap > 0 in contact (or > -range for cohesion).
struct WallContactGeometry {
  bool candidate = false;    // within the surface's extent (else no contact at all)
  double overlap = 0;        // m: radius minus distance centre-surface
  Vec3 normal;               // unit, from the wall towards the sphere centre
  Vec3 contact_point;        // m, on the wall surface
};
WallContactGeometry wall_contact_geometry(const Wall& wall, const Vec3& centre, double radius);
// The same for a wall of the given shape (inline for a plane, a disc and a cylinder, the force
// kernel's loop over a wall's candidates taking one per shape; the others call the function).
template <WallShape kShape>
inline WallContactGeometry wall_contact_geometry_shape(const Wall& w, const Vec3& c, double r) {
  WallContactGeometry g;
  const Vec3 rel = c - w.origin;
  if constexpr (kShape == WallShape::Plane || kShape == WallShape::Disc) {
    const double d = dot(rel, w.axis);
    if (d < 0) return g;  // behind the face: no contact (one-sided)
    if (kShape == WallShape::Disc && norm2(rel - w.axis * d) > w.radius * w.radius) return g;
    g.candidate = true;
    g.overlap = r - d;
    g.normal = w.axis;
    g.contact_point = c - w.axis * d;
    return g;
  } else if constexpr (kShape == WallShape::Cylinder) {
    const double s = dot(rel, w.axis);
    if (w.length > 0 && (s < 0 || s > w.length)) return g;
    const Vec3 radial = rel - w.axis * s;
    const double rho = norm(radial);
    if (rho <= 0) return g;
    const Vec3 out = radial * (1.0 / rho);
    g.candidate = true;
    if (w.inside) {
      g.overlap = r - (w.radius - rho);
      g.normal = -out;
    } else {
      g.overlap = r - (rho - w.radius);
      g.normal = out;
    }
    g.contact_point = w.origin + w.axis * s + out * w.radius;
    return g;
  } else {
    (void)rel;
    return wall_contact_geometry(w, c, r);
  }
}

// A cheap test (no square root but for the torus) that a sphere cannot touch the wall within
// `range` beyond contact; false means "skip", true means "compute wall_contact_geometry". Besides
// the distance to the surface it takes the shape's cheap limits, each widened by `range` (so that
// wall_may_touch_within can widen them by its margin): a plane's or disc's back (and a disc's rim),
// a pipe's ends, a bend's start.
template <WallShape kShape>
inline bool wall_may_touch_shape(const Wall& w, const Vec3& c, double r, double range) {
  const Vec3 rel = c - w.origin;
  if constexpr (kShape == WallShape::Plane) {
    const double d = dot(rel, w.axis);
    return d < r + range && d > -range;
  } else if constexpr (kShape == WallShape::Disc) {
    const double d = dot(rel, w.axis);
    const double rim = w.radius + range;
    return d < r + range && d > -range && norm2(rel) - d * d <= rim * rim;
  } else if constexpr (kShape == WallShape::Cylinder) {
    const double s = dot(rel, w.axis);
    if (w.length > 0 && (s < -range || s > w.length + range)) return false;
    const double rho2 = norm2(rel) - s * s;
    if (w.inside) {
      const double free = w.radius - r - range;  // the sphere touches when rho > free
      return free <= 0 || rho2 > free * free;
    }
    const double reach = w.radius + r + range;
    return rho2 < reach * reach;
  } else if constexpr (kShape == WallShape::Torus) {  // spheres well inside the tube (all along the ring) cannot touch
    if (w.sweep_rad <= units::pi && dot(rel, cross(w.axis, w.reference)) < -range) return false;  // before the start
    const double z = dot(rel, w.axis);
    const double rho = std::sqrt(std::max(0.0, norm2(rel) - z * z));
    const double free = w.tube_radius - r - range;
    return free <= 0 || (rho - w.radius) * (rho - w.radius) + z * z > free * free;
  } else {
    return true;
  }
}

// f(shape) with the wall's shape as a constant of its type (std::integral_constant<WallShape, ...>),
// so that f can call a function templated on the shape.
template <typename F>
decltype(auto) with_wall_shape(WallShape shape, F&& f) {
  switch (shape) {
    case WallShape::Plane: return f(std::integral_constant<WallShape, WallShape::Plane>{});
    case WallShape::Disc: return f(std::integral_constant<WallShape, WallShape::Disc>{});
    case WallShape::Cylinder: return f(std::integral_constant<WallShape, WallShape::Cylinder>{});
    case WallShape::Torus: return f(std::integral_constant<WallShape, WallShape::Torus>{});
    default: return f(std::integral_constant<WallShape, WallShape::Cone>{});
  }
}

// The shape's test for one sphere.
inline bool wall_may_touch(const Wall& w, const Vec3& c, double r, double range) {
  return with_wall_shape(w.shape, [&](auto shape) { return wall_may_touch_shape<decltype(shape)::value>(w, c, r, range); });
}

// Whether a sphere (centre c, radius r) may come within `range` of contact with the wall (a
// candidate of wall_contact_geometry with overlap > -range) once the sphere and the wall have moved
// apart by up to `margin` (the engine's wall lists: the spheres it tests against a wall between two
// listings). Conservative: false only where no such motion brings a contact; the quick test at
// range + margin, and the limits it leaves out (a bend's end, of a sweep of at most half a turn; a
// cone's height and slant) widened by the margin.
bool wall_may_touch_within(const Wall& w, const Vec3& c, double r, double range, double margin);

// How far (m) the wall's surface may have moved between two poses (`before` and `now`), for the
// spheres that may touch it, those within `reach` of its surface: the shift of its origin plus
// what the turn of its axis and reference vector moves a point at its largest distance from the
// origin (a bound; infinite for a change of shape, size or material, or a turn of an unbounded wall).
double wall_pose_change(const Wall& before, const Wall& now, double reach);

// Velocity of the wall's material point at p.
inline Vec3 wall_point_velocity(const Wall& w, const Vec3& p) {
  return w.velocity + cross(w.angular_velocity, p - w.origin);
}

// Sets a wall's pose and velocity at time t (called by the engine once per step, before the
// forces are computed, for each wall that has one). Used by the piston, which follows the pipe.
using WallMotion = std::function<void(double time_s, Wall& wall)>;

// Convenience constructors.
Wall make_plane(std::string name, int material, Vec3 point, Vec3 normal);
Wall make_disc(std::string name, int material, Vec3 centre, Vec3 normal, double radius);
Wall make_cylinder(std::string name, int material, Vec3 start, Vec3 axis, double radius,
                   double length, bool inside = true);
Wall make_torus(std::string name, int material, Vec3 centre, Vec3 plane_normal, Vec3 start_direction,
                double bend_radius, double tube_radius, double sweep_rad);
Wall make_cone(std::string name, int material, Vec3 bottom_centre, Vec3 axis, double bottom_radius,
               double top_radius, double height);

}  // namespace pumpsim::dem
