// Rigid clumps of spheres (the paper's bonded triplet, section 2.3.3; LAMMPS's fix rigid): a clump
// moves as one rigid body, its members' forces and torques summed about its centre of mass, its
// angular velocity solved from its angular momentum and inertia tensor each half-step.
#pragma once
#include <cstddef>
#include <vector>

#include "models/dem/engine/particles.hpp"

namespace pumpsim::dem {

struct Clump {
  std::vector<std::size_t> members;
  std::vector<Vec3> offsets;  // member centre minus centre of mass, world frame
  double mass = 0;
  Vec3 centre, velocity, angular_momentum, angular_velocity, force, torque;
};

// Bonds the given particles (not yet in a clump) into clump number `index`: its mass, centre,
// momentum and angular momentum from the members', which then move with it. Throws
// std::invalid_argument naming a particle that is unknown or already in a clump.
Clump make_clump(const std::vector<std::size_t>& members, int index, Particles& p);
// omega = I^-1 L, I the inertia tensor about the centre of mass (members as spheres, parallel axes).
Vec3 clump_angular_velocity(const Clump& c, const Particles& p);
// The clump's angular velocity from its angular momentum, then each member's velocity from the
// rigid motion (v = V + omega x r) and angular velocity.
void update_clump_velocities(Clump& c, Particles& p);
// The members' forces and torques summed about the centre of mass.
void sum_clump_forces(Clump& c, const Particles& p);
// Velocity Verlet's first half-kick and drift of a clump (members placed, velocities updated);
// true when a member moved more than sqrt(limit2) from x0 (x0 may be null: no check).
bool clump_first_half(Clump& c, Particles& p, double dt, const Vec3* x0, double limit2);
// The second half-kick.
void clump_second_half(Clump& c, Particles& p, double dt);

}  // namespace pumpsim::dem
