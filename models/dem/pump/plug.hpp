// Generating the concrete plug: a dense random packing of CAP and MP spheres inside a straight
// length of pipe, without overlaps beyond a small tolerance, reproducible from a seed: the
// collective rearrangement of models/dem/mix/packing.hpp in a cylinder, with centres drawn
// uniformly in the pipe at full size and each sweep over-relaxed (1.8 x the overlap). Optionally
// the radii start smaller (`initial_scale` < 1) and grow in steps of 1 %; measured slower for these
// plugs, so off by default.
#pragma once
#include <cstdint>
#include <vector>

#include "models/dem/engine/vec3.hpp"
#include "models/dem/mix/packing.hpp"
#include "models/dem/mix/particle_classes.hpp"

namespace pumpsim::dem {

struct PlugSpec {
  // The pipe segment in its own frame: axis +x from x = 0 to x = length_m, centred on y = z = 0.
  double pipe_radius_m = 0.05;
  double length_m = 0.935;
  std::vector<ParticleClass> classes;  // sizes and phases
  std::vector<long> counts;            // per class
  std::uint64_t seed = 1;
  double overlap_tolerance = 0.005;  // largest overlap / smaller radius accepted at the end
  double initial_scale = 1.0;        // radii at the first stage, relative to full size
  int max_sweeps = 4000;             // total relaxation sweeps before giving up
};

using PlugParticle = PackedSphere;  // position in the pipe frame; class_index into PlugSpec::classes

struct Plug {
  std::vector<PlugParticle> particles;
  double max_overlap_fraction = 0;  // largest overlap / smaller radius, at the end
  double max_wall_penetration_m = 0;  // largest (centre radius + r - pipe radius), <= 0 inside
  double solid_fraction = 0;        // particle volume / segment volume
  int sweeps = 0;
};

// Throws InfeasibleError when a particle does not fit the pipe, or the packing cannot reach the
// tolerance within max_sweeps (the solid fraction asked for is too high for this method), naming
// what was reached. (max_overlap_fraction of packing.hpp checks a plug's particles.)
Plug generate_plug(const PlugSpec& spec);

}  // namespace pumpsim::dem
