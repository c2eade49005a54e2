// Requests a DEM run cannot satisfy, refused before it starts (InfeasibleError: exit code 4),
// each message naming the number that was wrong and the limit it broke:
//   - a fixed time step above kMaxTimeStepRayleighFraction of the Rayleigh time step,
//   - a particle count whose memory (the engine's arrays, estimated below) exceeds the machine's,
//   - a particle wider than the opening it must pass (pipe, cone top).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "models/dem/engine/simulation.hpp"

namespace pumpsim::dem {

// EDEM's guidance: a time step of 10-40 % of the Rayleigh time step (Altair EDEM, "Select a Time
// Step"); the engine's default is 20 %. A fixed step above 40 % is refused.
inline constexpr double kMaxTimeStepRayleighFraction = 0.4;

// After initialize(): throws InfeasibleError when the time step (fixed, SimulationConfig::
// time_step_s > 0, or automatic, rayleigh_safety x the Rayleigh step) is above
// kMaxTimeStepRayleighFraction x the Rayleigh time step.
void check_time_step(const Simulation& sim);

// Bytes the engine holds for a run, from its arrays (engine/simulation_impl.hpp, neighbour_list.hpp):
//   per particle: Particles (5 Vec3 + 3 double + id, clump, count, phase = 161 B), the position at
//     the last neighbour build (24 B), a row start (4 B), the sphere-wall shear and rolling
//     histories (48 B per wall), per extra thread a force, torque and count (52 B), and the
//     scratch of a rebuild (cell index, order, cell starts: about 24 B);
//   per neighbour-list entry: the index and the shear and rolling histories (52 B), twice during
//     a rebuild (the old list is kept to carry the histories over).
// kNeighboursPerParticle: assumed entries of the half list per particle (a dense packing has
// about 6 contacts a sphere, 3 in a half list; with the Verlet skin and JKR's reach, assumed 8).
inline constexpr double kNeighboursPerParticle = 8;
struct MemoryEstimate {
  double per_particle_bytes = 0;
  double per_neighbour_bytes = 0;
  double total_bytes = 0;
};
MemoryEstimate estimate_memory(std::size_t particles, std::size_t walls, int threads);

// Physical memory this process may use: the smaller of MemTotal (/proc/meminfo, or sysconf) and a
// cgroup limit (memory.max) when there is one. 0 when unknown.
std::uint64_t machine_memory_bytes();

// Throws InfeasibleError when estimate_memory(...).total_bytes exceeds machine_memory_bytes();
// `what` names the request ("the plug", "the slump cone's filling"), `hint` what to change.
void check_memory(std::size_t particles, std::size_t walls, int threads, const std::string& what,
                  const std::string& hint);
// Same with a given memory (for tests).
void check_memory(std::size_t particles, std::size_t walls, int threads, const std::string& what,
                  const std::string& hint, std::uint64_t available_bytes);

// Throws InfeasibleError when a particle of diameter `particle_m` cannot pass an opening of
// diameter `opening_m` (particle >= opening); the names go into the message.
void check_fits_opening(double particle_m, const std::string& particle, double opening_m, const std::string& opening);

}  // namespace pumpsim::dem
