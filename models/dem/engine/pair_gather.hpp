// The force kernel's gather of the listed pairs into a ContactBatch (engine/contact_batch.hpp): over
// the list's slots in order (the rows of a thread's block one after the other), each pair's slot, i,
// j, parameters' index, d = x_i - x_j, |d|^2, the radii and tangential spring written at the batch's end, which
// moves on only for the pairs in reach (|d| < r_i + r_j + range); every listed spring is zeroed in
// the list (the batch's copy goes back for the pairs in reach). Two versions write the same batches
// to the bit ((dx dx + dy dy) + dz dz, each product and sum rounded: no contraction into fused
// multiply-adds): eight slots at a time with AVX-512 where the CPU has it (each sphere's position
// and radius read as one 32-byte row and transposed in registers, the rows in reach compressed in
// registers and stored whole), else slot by slot.
#pragma once
#include <cstdint>

#include "models/dem/engine/contact_batch.hpp"

namespace pumpsim::dem {

// A sphere's position and radius in one 32-byte row, as the gather reads them.
struct alignas(32) SphereRow {
  double x = 0, y = 0, z = 0, r = 0;
};

struct PairGatherSources {
  const SphereRow* spheres = nullptr;     // per sphere
  const std::int32_t* phase = nullptr;    // per sphere (NeighbourList::phase32)
  const std::int32_t* owner = nullptr;    // sphere i of each list slot (NeighbourList::owner)
  const std::int32_t* neighbours = nullptr;  // sphere j of each list slot
  Vec3* springs = nullptr;                // the list's tangential springs; nullptr: the laws keep none
  std::int32_t phases = 1;                // a pair's parameters: phase_i x phases + phase_j
  double range = 0;                       // the laws' range beyond touching
};

// Appends the pairs in reach of list slots [k, k_end) to b from b.size, in slot order, and returns
// the next slot: at k_end, or once b.size reaches kContactBatchSize (never past it).
using PairGather = std::int32_t (*)(ContactBatch& b, const PairGatherSources& s, std::int32_t k, std::int32_t k_end);
// The AVX-512 gather where this build and CPU have it (x86-64-v4; not in a sanitizer build), else
// the portable one; portable: always the portable one.
PairGather pair_gather_function(bool portable = false);
// "avx512" or "portable": which one pair_gather_function() gives.
const char* pair_gather_name();

// The kinematics of the batch's pairs [0, b.size) from their i and j: dv = v_i - v_j, omega_i and
// omega_j (ContactBatch's dvx .. wjz). Two versions write the same bits (the subtraction is one
// rounding either way): eight pairs at a time with AVX-512 (each Vec3 one masked load, eight
// transposed into x, y and z in registers), else pair by pair.
using KinematicGather = void (*)(ContactBatch& b, const Vec3* velocity, const Vec3* spin);
KinematicGather kinematic_gather_function(bool portable = false);

}  // namespace pumpsim::dem
