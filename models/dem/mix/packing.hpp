// A dense random packing of CAP and MP spheres inside any region that can say whether a sphere is
// inside and put one back inside: the pump's plug (a straight pipe, models/dem/pump/plug.hpp) and
// the slump cone.
//
// Method: collective rearrangement (Jodrey & Tory 1985; Bezrukov et al. 2002): centres drawn
// uniformly in the region (by the region's own draw, or by rejection in its bounding box), radii
// start at `initial_scale` of full size; each sweep pushes every overlapping pair apart along its
// line of centres (Gauss-Seidel, by `relaxation` times the overlap, each partner moving in inverse
// proportion to its volume) and puts every sphere back inside; when the largest overlap is below
// the stage tolerance the radii grow by 1 % and the next stage relaxes again, until full size.
// Deterministic for a seed (own uniform from mt19937_64, no library distribution).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "models/dem/engine/vec3.hpp"
#include "models/dem/mix/particle_classes.hpp"

namespace pumpsim::dem {

struct PackingRegion {
  Vec3 lower, upper;     // bounding box, m
  double volume_m3 = 0;  // of the region itself
  // True when a sphere of radius r centred there lies wholly inside.
  std::function<bool(const Vec3& centre, double r)> contains;
  // Moves the centre so that the sphere lies inside (no-op if it does).
  std::function<void(Vec3& centre, double r)> confine;
  // Optional: a uniform centre for a sphere of full radius r, from uniform01() in [0, 1); without
  // it, rejection in the bounding box at the first stage's radius.
  std::function<Vec3(const std::function<double()>& uniform01, double r)> draw;
};

// The frustum of a cone standing on z = 0 with axis +z: radius `bottom_radius` at z = 0,
// `top_radius` at z = height. A sphere is inside when r <= z <= height - r and its distance to
// the slanted surface, (R(z) - rho) cos a, is at least r (a the half-angle).
PackingRegion frustum_region(double bottom_radius, double top_radius, double height);

struct PackingSpec {
  PackingRegion region;
  std::vector<ParticleClass> classes;  // sizes and kinds
  std::vector<long> counts;            // per class
  std::uint64_t seed = 1;
  double overlap_tolerance = 0.005;  // largest overlap / smaller radius accepted at the end
  double initial_scale = 0.85;       // radii at the first stage, relative to full size
  int max_sweeps = 4000;
  // A sweep pushes an overlapping pair apart by this times its overlap: 1.01 (slightly past
  // contact, so that a sweep does not stall); the plug over-relaxes (pump/plug.cpp).
  double relaxation = 1.01;
  // The error message when it does not converge: "the <what> did not converge: ...; <remedy>".
  std::string what = "packing";
  std::string remedy = "ask for a lower solid fraction";
};

struct PackedSphere {
  Vec3 position;  // m
  double radius_m = 0;
  int class_index = 0;
  ParticleKind kind = ParticleKind::CAP;
};

struct Packing {
  std::vector<PackedSphere> spheres;
  double max_overlap_fraction = 0;  // largest overlap / smaller radius, at the end
  double solid_fraction = 0;        // sphere volume / region volume
  int sweeps = 0;
};

// Throws InfeasibleError when the solid fraction asked for is above random close packing, when a
// sphere is too large for the region, or when the packing does not converge within max_sweeps.
Packing pack_region(const PackingSpec& spec);

// Largest overlap / smaller radius over all pairs (cell grid; for checks and tests).
double max_overlap_fraction(const std::vector<PackedSphere>& spheres);

}  // namespace pumpsim::dem
