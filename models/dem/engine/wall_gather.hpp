// The force kernel's sphere-wall candidates, a chunk of a wall's listed spheres at a time: which may
// touch the wall within the laws' range (wall_may_touch_shape), their flags in the wall's list and,
// for those that left it, their histories zeroed; then each candidate's geometry (the wall's shape)
// and kinematics: into a WallBatch (engine/contact_batch.hpp) for the vectorised laws, or one by
// one for the scalar ones (wall_candidate_geometry). Two versions of the batch's gather write the
// same batches, flags and histories to the bit (each product and sum rounded alone: no fused
// multiply-adds; the square root and the division are exact in both): for a cylinder eight
// spheres at a time with AVX-512 where the CPU has it (each Vec3 one masked load, transposed in
// registers, the candidates compressed in registers and stored whole), else sphere by sphere.
#pragma once
#include <cstdint>

#include "models/dem/contact/cohesion.hpp"
#include "models/dem/contact/contact_kernel.hpp"
#include "models/dem/engine/contact_batch.hpp"
#include "models/dem/engine/walls.hpp"

namespace pumpsim::dem {

struct WallGatherSources {
  const Vec3* position = nullptr;      // per sphere
  const Vec3* velocity = nullptr;
  const Vec3* spin = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  const double* cbrt_radius = nullptr;  // r^(1/3) (JKR)
  const std::int32_t* phase = nullptr;  // per sphere (NeighbourList::phase32)
  // The histories with the walls and whether each may be non-zero (index sphere x walls + wall:
  // Simulation::Impl's wall_shear, wall_rolling, wall_listed); a history the laws do not keep: nullptr.
  Vec3* shear = nullptr;
  Vec3* rolling = nullptr;
  std::uint8_t* listed = nullptr;
  std::int32_t walls = 1, wall = 0;    // how many walls, and which this is
  std::int32_t wall_materials = 1;      // a contact's parameters: phase x wall_materials + the wall's material
  double range = 0;                     // the laws' range beyond touching
  bool sjkr = false, jkr = false;       // fill the batch's sjkr_area and cbrt_radius (else 0)
};

// Sphere i's index in the histories with the walls and their flags.
inline std::size_t wall_slot(const WallGatherSources& s, std::int32_t i) {
  return static_cast<std::size_t>(i) * static_cast<std::size_t>(s.walls) + static_cast<std::size_t>(s.wall);
}
// Sphere i's histories with the wall zeroed (those the laws keep).
inline void zero_wall_histories(const WallGatherSources& s, std::int32_t i) {
  const std::size_t slot = wall_slot(s, i);
  if (s.shear != nullptr) s.shear[slot] = {};
  if (s.rolling != nullptr) s.rolling[slot] = {};
}
// Whether sphere i may touch the wall within s.range: its flag in the wall's list set to that, and
// its histories zeroed if it was flagged and is not now (it left the wall: rare, so predicted).
inline void set_wall_flag(const WallGatherSources& s, std::int32_t i, bool may) {
  const std::size_t slot = wall_slot(s, i);
  if (s.listed[slot] > static_cast<std::uint8_t>(may)) zero_wall_histories(s, i);
  s.listed[slot] = may ? 1 : 0;
}
template <WallShape kShape>
inline bool list_wall_sphere(const Wall& wall, const WallGatherSources& s, std::int32_t i) {
  const bool may = wall_may_touch_shape<kShape>(wall, s.position[i], s.radius[i], s.range);
  set_wall_flag(s, i, may);
  return may;
}

// The spheres index[0, count) that may touch the wall within s.range, in order, into `listed`
// (their number returned), each sphere's flag set (list_wall_sphere).
template <WallShape kShape>
inline int list_wall_chunk_shape(const Wall& wall, const WallGatherSources& s, const std::int32_t* index, int count,
                                 std::int32_t* listed) {
  int n = 0;
  for (int e = 0; e < count; ++e) {
    listed[n] = index[e];
    n += list_wall_sphere<kShape>(wall, s, index[e]) ? 1 : 0;
  }
  return n;
}
inline int list_wall_chunk(const Wall& wall, const WallGatherSources& s, const std::int32_t* index, int count,
                           std::int32_t* listed) {
  return with_wall_shape(wall.shape, [&](auto shape) {
    return list_wall_chunk_shape<decltype(shape)::value>(wall, s, index, count, listed);
  });
}

// A candidate's contact geometry for the laws (wg from wall_contact_geometry, with the sphere's
// velocity v, spin w, radius r and mass m): the wall as a partner of infinite mass and radius,
// the relative velocity that of the sphere's surface point at the contact minus the wall's there.
inline ContactGeometry wall_candidate_geometry(const Wall& wall, const WallContactGeometry& wg, const Vec3& v,
                                               const Vec3& w, double r, double m, bool sjkr, double cbrt_r) {
  ContactGeometry g;
  g.overlap = wg.overlap;
  g.normal = wg.normal;
  const double arm = r - wg.overlap;
  g.relative_velocity = v - cross(w, g.normal) * arm - wall_point_velocity(wall, wg.contact_point);
  g.relative_angular_velocity = w - wall.angular_velocity;
  g.r_star = r;
  g.m_star = m;
  g.rolling_radius = r;
  g.sjkr_area = sjkr ? sjkr_wall_area(r, r - wg.overlap) : 0.0;
  g.cbrt_r_star = cbrt_r;
  return g;
}

// The chunk's spheres index[0, count) against the wall: listed (list_wall_chunk), and the
// candidates within range appended to b from row 0, in order (the others' histories zeroed); returns
// their number (b.size is left to the caller). count <= kContactBatchSize.
using WallGather = int (*)(WallBatch& b, const Wall& wall, const WallGatherSources& s, const std::int32_t* index,
                           int count);
// The AVX-512 gather for cylinders where this build and CPU have it (x86-64-v4; not in a sanitizer
// build), sphere by sphere for the other shapes; portable: sphere by sphere for all.
WallGather wall_gather_function(bool portable = false);

}  // namespace pumpsim::dem
