// The lubricating layer carried by the particles at a wall (contact/lubricating_layer.hpp gives
// the law). No published DEM of pumping carries the layer (LUBRICATING-LAYER.md), so this is
// pumpsim's own scheme; docs/dem-pump.md says why it is sound. In short:
//
// - Each wall that has a layer for some particle class (a cylinder or a torus segment: the pipe;
//   a plane with a patched extent: the slump test's plate) is divided into patches about a
//   particle in size (`patch_m`): rings along the axis (the bend's angle), patches around it. A
//   torus patch's area carries the (1 + (r/R_b) cos psi) factor of the extrados. A plate's
//   patches are squares over its extent (Wall::radius, the half-width), each its own ring.
// - A particle is in a patch's layer band when its gap to the wall (minus the overlap) is at most
//   the layer's thickness e; a particle near two layered walls belongs to the nearer one.
// - A patch's particles share the patch's force A tau_w(u) in proportion to their projected areas
//   (pi r^2), u the patch's mean slip velocity (the velocity of each particle's point nearest the
//   wall, rotation included, minus the wall's, in the particle's tangent plane, area-weighted). A
//   particle's share acts along -u in its own tangent plane, at that point (so it has a torque),
//   and the wall receives the opposite. (With `at_centre`, the stated approximation of the
//   exported LIGGGHTS deck: the centre's velocity, the force at the centre, no torque.) The power the particles lose is then exactly A tau_w(|u|)
//   |u| per patch (the projections cancel: sum_i w_i P_i u_i = W u), the dissipation of the layer.
// - A patch with no particle in its band hands its area to the occupied patches of its ring (in
//   proportion to theirs), so the ring's whole wall area carries the stress whatever the number of
//   particles at the wall; a ring with no particle carries nothing (the plug is not there).
// - A class marked reach_through keeps its Coulomb friction where it touches the wall (gap below
//   reach_through_gap_fraction x e) and takes no share of the layer there; otherwise the class's
//   wall friction is off (Simulation::initialize) and the layer replaces it.
//
// - Numerics: the force on a particle is its slip velocity times a drag coefficient
//   c = share (tau_y / sqrt(s^2 + u_eps^2) + eta), finite at rest; explicit updates stay stable
//   while c dt / m <= 1/2, so c is capped there (the force would otherwise reverse the slip
//   within a step): at pumping speeds in a plug c dt / m is far below the cap; the particles it
//   caps are counted (LayerStepRecord::capped_particles) and reported.
//
// Cost: one pass over the spheres the engine lists near a layered wall (a cheap shape test, the
// geometry for those near it), one over the occupied patches; no allocation per step once sized.
#pragma once
#include <cstdint>
#include <vector>

#include "models/dem/contact/lubricating_layer.hpp"
#include "models/dem/engine/particles.hpp"
#include "models/dem/engine/walls.hpp"

namespace pumpsim::dem {

// What the layer did in the last step (sums over all layered walls).
struct LayerStepRecord {
  double yield_force_N = 0;    // sum over patches of A tau_yield(u) (magnitudes)
  double viscous_force_N = 0;  // sum over patches of A eta u
  double power_W = 0;          // power the particles lost to the layer (>= 0)
  std::int64_t band_particles = 0;     // particles sharing the layer
  std::int64_t reach_through = 0;      // particles of a reach-through class touching the wall
  std::int64_t occupied_patches = 0, occupied_rings = 0;
  std::int64_t capped_particles = 0;   // whose drag hit the stability cap (above)
  double wetted_area_m2 = 0;           // area of the occupied rings
};

class WallLayer {
 public:
  // Patches for every cylinder, torus or bounded plane whose material has an enabled layer for some
  // phase (table: phases x wall materials, index phase * n_wall_materials + material). Throws
  // std::invalid_argument for a layer on a wall shape it cannot divide (a plane without an extent,
  // a disc, a cone, an unbounded cylinder), naming the wall.
  void build(const std::vector<Wall>& walls, const std::vector<LubricatingLayerLaw>& table, std::size_t n_phases,
             std::size_t n_wall_materials, double patch_m, bool at_centre = false);
  bool active() const { return !walls_.empty(); }
  // How far beyond contact a sphere may be and still be in a band of wall `wall` (m; 0 for a wall
  // without a layer): the thickest layer of any class there.
  double band_reach(std::size_t wall) const;
  // Adds the layer's forces and torques to force / torque (one per particle) and its reactions
  // to the walls' recorded force and torque; `threads` OpenMP threads (the same bits for any).
  // near_spheres (one list per wall, ascending; the engine's wall lists): the spheres that may be
  // within band_reach of each wall, the only ones tested; without it, every sphere.
  void apply(const Particles& p, std::vector<Wall>& walls, Vec3* force, Vec3* torque, double dt, int threads,
             const std::vector<std::vector<std::int32_t>>* near_spheres = nullptr);
  const LayerStepRecord& last() const { return last_; }
  // The layer's force on the particles in the last step, by wall (index as in the wall list).
  const std::vector<Vec3>& force_on_particles_by_wall() const { return force_by_wall_; }
  // The layer's force and torque on each particle in the last step (zero outside its band).
  const std::vector<Vec3>& particle_force() const { return particle_force_; }
  const std::vector<Vec3>& particle_torque() const { return particle_torque_; }

  // Patch geometry, for tests: the patch of a point near wall `wall` (-1 when the wall has no
  // patches), and the area of patch k of that wall.
  int patch_of(const std::vector<Wall>& walls, std::size_t wall, const Vec3& point_near_wall) const;
  double patch_area_m2(std::size_t wall, int patch) const;
  int patches_per_ring(std::size_t wall) const;

 private:
  struct LayeredWall {
    std::size_t wall = 0;
    int rings = 0, around = 0, first_patch = 0;
    double ring_step = 0;  // m along a cylinder, rad along a torus
    std::vector<std::uint8_t> phase_on;  // per phase: the layer acts on it at this wall
  };
  int patch_index(const LayeredWall& lw, const Wall& w, const Vec3& x) const;

  std::vector<LayeredWall> walls_;
  std::vector<LubricatingLayerLaw> table_;
  std::size_t n_wall_materials_ = 0;
  bool at_centre_ = false;
  std::vector<double> patch_area_;  // all walls' patches, wall by wall
  std::vector<std::int32_t> patch_ring_;  // per patch its ring, numbered over all walls
  std::vector<double> ring_area_;         // per ring the sum of its patches' areas
  std::vector<double> band_reach_;        // per wall (all walls): band_reach
  // Per step: the spheres tested (candidates_), and per candidate its patch (-1: none), wall,
  // weight, slip, normal; per patch the weight and weighted slip sums and the effective area (zero
  // but for the occupied patches, occupied_); the band's spheres (band_: where particle_force_ and
  // particle_torque_ are not zero).
  std::vector<std::int32_t> candidates_, occupied_, band_, merged_;  // merged_: scratch of the candidates' union
  std::vector<std::int32_t> patch_;
  std::vector<std::int32_t> layered_wall_;
  std::vector<double> weight_;
  std::vector<Vec3> slip_, normal_;
  std::vector<double> patch_weight_, patch_area_eff_;
  std::vector<Vec3> patch_slip_;
  std::vector<std::int64_t> reach_flag_;
  std::vector<Vec3> force_by_wall_, particle_force_, particle_torque_;
  std::vector<double> yield_part_, viscous_part_;  // per particle: its share's yield and viscous force
  std::vector<std::uint8_t> capped_;
  LayerStepRecord last_;
};

}  // namespace pumpsim::dem
