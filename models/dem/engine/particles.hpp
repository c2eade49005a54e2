// Spheres in structure-of-arrays form: one array per quantity, index i is particle i. A sphere's
// phase is an index into MaterialSet::phases; what a phase stands for is the case's (the pump and
// slump cases: models/dem/mix/particle_classes.hpp).
#pragma once
#include <cstdint>
#include <vector>

#include "models/dem/engine/vec3.hpp"

namespace pumpsim::dem {

struct Particles {
  std::vector<Vec3> position;         // m
  std::vector<Vec3> velocity;         // m/s
  std::vector<Vec3> angular_velocity; // rad/s
  std::vector<Vec3> force;            // N (sum of the last step's contact forces and gravity)
  std::vector<Vec3> torque;           // N m
  std::vector<double> radius;         // m
  std::vector<double> mass;           // kg
  std::vector<double> inertia;        // kg m^2 (2/5 m R^2 for a solid sphere)
  std::vector<std::uint8_t> phase;    // index into MaterialSet::phases (its meaning: the case's)
  std::vector<std::int64_t> id;       // stable identifier (survives removal of others)
  std::vector<std::int32_t> clump;    // -1, or the index of the rigid clump it belongs to
  std::vector<std::int32_t> contact_count;  // contacts with a non-zero force, last step

  std::size_t size() const { return radius.size(); }
};

}  // namespace pumpsim::dem
