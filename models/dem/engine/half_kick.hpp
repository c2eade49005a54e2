// The first half-kick and drift of velocity Verlet over a block of free spheres, with the Verlet-skin
// check (has a sphere moved more than half the skin since the list's build?). Two versions give the
// same bits (each product and sum rounded alone: compiled without contraction into FMA): eight
// spheres at a time with AVX-512 where the CPU has it, else sphere by sphere. Spheres of a clump
// (clump >= 0) are left to the clump's own integration.
#pragma once
#include <cstddef>
#include <cstdint>

#include "models/dem/engine/vec3.hpp"

namespace pumpsim::dem {

struct HalfKickArrays {
  Vec3* position = nullptr;
  Vec3* velocity = nullptr;
  Vec3* angular_velocity = nullptr;
  const Vec3* force = nullptr;
  const Vec3* torque = nullptr;
  const double* mass = nullptr;
  const double* inertia = nullptr;
  const std::int32_t* clump = nullptr;
  const Vec3* position_at_build = nullptr;  // nullptr: no skin check
};

// For spheres [begin, end): v += F (dt/2) / m, omega += T (dt/2) / I, x += v dt; returns whether one
// of them now lies farther than sqrt(limit2) from its position at the build.
using FirstHalfKick = bool (*)(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt, double limit2);
// The AVX-512 version where this build and CPU have it (not in a sanitizer build), else the
// portable one; portable: always the portable one.
FirstHalfKick first_half_kick_function(bool portable = false);

}  // namespace pumpsim::dem
