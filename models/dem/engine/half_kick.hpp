// The half-kicks of velocity Verlet over a block of free spheres: the first with the drift and the
// Verlet-skin check (has a sphere moved more than half the skin since the list's build?), the second
// after the forces (gravity added first). Two versions of each give the same bits (each product and
// sum rounded alone: compiled without contraction into FMA): eight spheres at a time with AVX-512
// where the CPU has it, else sphere by sphere. Spheres of a clump (clump >= 0) are left to the
// clump's own integration.
#pragma once
#include <cstddef>
#include <cstdint>

#include "models/dem/engine/pair_gather.hpp"
#include "models/dem/engine/particles.hpp"

namespace pumpsim::dem {

struct HalfKickArrays {
  Vec3* position = nullptr;
  Vec3* velocity = nullptr;
  Vec3* angular_velocity = nullptr;
  Vec3* force = nullptr;  // the second half-kick adds gravity to it, the step kick zeroes it
  Vec3* torque = nullptr;  // the step kick zeroes it
  const double* mass = nullptr;
  const double* inertia = nullptr;
  const std::int32_t* clump = nullptr;
  const Vec3* position_at_build = nullptr;  // nullptr: no skin check
  // The first half-kick also writes each free sphere's row of position and radius for the pair
  // gather (engine/pair_gather.hpp) when given.
  SphereRow* rows = nullptr;
  const double* radius = nullptr;
};

// The particles' arrays; x0: the positions at the list's build (nullptr: no skin check); rows: the
// gather's rows to write (nullptr: none).
inline HalfKickArrays half_kick_arrays(Particles& p, const Vec3* x0, SphereRow* rows = nullptr) {
  return {p.position.data(), p.velocity.data(), p.angular_velocity.data(), p.force.data(), p.torque.data(),
          p.mass.data(),     p.inertia.data(),  p.clump.data(),            x0,
          rows,              p.radius.data()};
}

// For spheres [begin, end): v += F (dt/2) / m, omega += T (dt/2) / I, x += v dt (and the rows); returns
// whether one of them now lies farther than sqrt(limit2) from its position at the build.
using FirstHalfKick = bool (*)(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt, double limit2);
// The AVX-512 version where this build and CPU have it (not in a sanitizer build), else the
// portable one; portable: always the portable one.
FirstHalfKick first_half_kick_function(bool portable = false);

// For spheres [begin, end): F += m g when gravity is given, then with `kick` v += F (dt/2) / m and
// omega += T (dt/2) / I (the skin check's position is not read).
using SecondHalfKick = void (*)(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt,
                                const Vec3* gravity, bool kick);
SecondHalfKick second_half_kick_function(bool portable = false);

// The second half-kick of one step and the first of the next in one pass, for spheres [begin, end)
// that are all free (no clump): F += m g when gravity is given; v += F (dt/2) / m and omega += T (dt/2) / I twice, each
// addition rounded as in the two kicks one after the other (so the same bits); x += v dt, the rows
// and the skin check as the first half-kick (returns whether a sphere moved beyond it); then F and
// T zeroed, for the next force evaluation's sums.
using StepKick = bool (*)(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt, const Vec3* gravity,
                          double limit2);
StepKick step_kick_function(bool portable = false);

}  // namespace pumpsim::dem
