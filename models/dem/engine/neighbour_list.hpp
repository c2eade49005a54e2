// The neighbour list (LAMMPS's Neighbor): a half list (pairs j > i) in compressed rows over
// linked cells with a Verlet skin, with the contact histories of its pairs; rebuilt by the engine
// when a sphere has moved more than half the skin since the last build, carrying the histories
// of the pairs that stay listed.
#pragma once
#include <cstdint>
#include <vector>

#include "models/dem/engine/particles.hpp"

namespace pumpsim::dem {

struct NeighbourList {
  // Row i holds the listed j > i, sorted: neighbours[row_start[i] .. row_start[i + 1]).
  std::vector<std::int32_t> row_start, neighbours;
  // The contact histories per listed pair: tangential spring and rolling spring.
  std::vector<Vec3> shear, rolling;
  // Rest bonds (contact/rest_bond.hpp): with `bonds`, a flag per listed pair (1: bonded), carried
  // with the histories; empty otherwise.
  bool bonds = false;
  std::vector<std::uint8_t> bonded;
  // Under JKR, R*^(1/3) of each listed pair and R^(1/3) of each sphere (its R* on a wall), filled
  // with the list: the radii do not change, so the kernel needs no cube root.
  std::vector<double> neighbour_cbrt_r_star, cbrt_radius;
  std::vector<Vec3> position_at_build;
  // For the kernel's gather (engine/pair_gather.hpp): the sphere i of each listed pair (its row),
  // and each sphere's phase as a 32-bit integer (a vector gathers 32-bit lanes), both as at the
  // build (phases do not change within a run; a change of the spheres rebuilds or compacts).
  std::vector<std::int32_t> owner, phase32;
  bool valid = false;
  // The row filter's version (tests): the portable one, else AVX-512 where this CPU has it.
  bool portable = false;

  // Builds the list of the pairs closer than r_i + r_j + reach (reach: the skin plus the laws'
  // range beyond contact), clumps' inner pairs left out, in parallel rows (the same list for any
  // thread count); carries the histories over from the previous list when it was valid. Raises
  // max_radius to the largest radius seen. jkr: fill the cube-root caches.
  void build(const Particles& p, double reach, int threads, bool jkr, double& max_radius);
  // Keeps the pairs of the surviving spheres (new_index[i] >= 0) with their histories.
  void compact(const std::vector<std::int32_t>& new_index);
  // Sizes the JKR cube-root caches to the list (or empties them when `jkr` is false) ...
  void size_cube_roots(bool jkr, std::size_t n);
  // ... and fills those of spheres [begin, end) and of their rows.
  void fill_cube_roots(const Particles& p, std::size_t begin, std::size_t end);
  // Fills owner and phase32 from the rows and the spheres (build and compact keep them; the kernel
  // calls it where their sizes disagree with the list's, as after a state file is read).
  void index_slots(const Particles& p);
  std::size_t pairs() const { return valid ? neighbours.size() : 0; }

 private:
  // The build's buffers, kept from one build to the next (no allocation, nor the pages' first
  // touch, per build): the last list's rows, neighbours and histories (read to carry the histories
  // over), the cells and the threads' rows.
  std::vector<std::int32_t> last_rows_, last_neighbours_;
  std::vector<Vec3> last_shear_, last_rolling_;
  std::vector<std::uint8_t> last_bonded_;
  std::vector<std::int32_t> cell_of_, cell_start_, cell_fill_, order_, cell_clump_, row_length_;
  std::vector<Vec3> cell_x_;
  std::vector<double> cell_r_;
  std::vector<std::vector<std::int32_t>> block_neighbours_;
};

}  // namespace pumpsim::dem
