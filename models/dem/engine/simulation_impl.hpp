// The engine's private state (Simulation::Impl), shared by the files of the engine: set-up
// (setup.cpp), the step (simulation.cpp), the force kernel (force_kernel.cpp) and the state file
// (state_file.cpp). Not for use outside models/dem/engine.
#pragma once
#include <atomic>
#include <cstdint>
#include <utility>
#include <vector>

#include "models/dem/engine/clumps.hpp"
#include "models/dem/engine/neighbour_list.hpp"
#include "models/dem/engine/contact_batch.hpp"
#include "models/dem/engine/half_kick.hpp"
#include "models/dem/engine/pair_gather.hpp"
#include "models/dem/engine/simulation.hpp"
#include "models/dem/engine/thread_scratch.hpp"
#include "models/dem/engine/wall_gather.hpp"
#include "models/dem/engine/wall_layer.hpp"

namespace pumpsim::dem {

struct Simulation::Impl {
  // Mixed once at set-up (initialize()).
  std::vector<PairParameters> pair_params;  // phases x phases
  std::vector<PairParameters> wall_params;  // phases x wall materials
  std::size_t n_phases = 0, n_wall_materials = 0;
  // Rest bonds (contact/rest_bond.hpp): the surface-energy scale of a bonded contact (0: none made),
  // the bonded contacts' parameters (phases x phases), and whether the next force evaluation bonds
  // the contacts it finds touching (Simulation::bond_touching_pairs).
  double rest_bond_scale = 0;
  std::vector<PairParameters> bonded_pair_params;
  bool bond_now = false;
  double max_radius = 0, skin = 0, range = 0;  // range: largest JKR reach beyond contact
  NeighbourList list;  // pairs j > i and their histories
  // Sphere-wall histories, index i * n_walls + w, and whether each may be non-zero (it was a
  // candidate last step), so that only those are zeroed when the sphere leaves the wall; emptied
  // where the histories are resized or reordered (then all are taken as possibly non-zero).
  std::vector<Vec3> wall_shear, wall_rolling;
  std::vector<std::uint8_t> wall_listed;
  // Per wall, the spheres the kernel and the lubricating layer test against it (ascending): those
  // that may come within its reach (the laws' range, or the layer's band where that is thicker)
  // before the next listing (wall_may_touch_within, from their positions at the neighbour list's
  // build, with the skin as the margin: each sphere moves at most half of it, the wall at most the
  // other half), listed at every neighbour list build and again when the wall has moved more than
  // half the skin from its pose at the listing (wall_poses). Every other sphere's histories with
  // the wall are zero. `wall_lists_valid` false: list again before the next force evaluation.
  std::vector<std::vector<std::int32_t>> wall_spheres;
  std::vector<Wall> wall_poses;
  bool wall_lists_valid = false;
  // Per-thread accumulation, reduced in thread order (deterministic for a given thread count).
  // With threads: each thread's block of spheres [begin, end), and its halo [end, top), the
  // spheres past its block its pairs reach (j > i), whose sums it keeps apart (ThreadScratch).
  std::vector<std::size_t> thread_end;
  // Each thread's halo top of the current evaluation, published as soon as known (`evaluation`
  // set to the evaluation's number after `top`): a later thread reads them before the barrier to
  // kick the spheres of its block that no other thread reads or adds to (force_kernel.cpp).
  struct alignas(64) ThreadTop {
    std::size_t top = 0;
    std::atomic<std::uint64_t> evaluation{0};
  };
  std::vector<ThreadTop> thread_top;
  std::uint64_t evaluations = 0;  // kernel evaluations so far
  std::vector<ThreadScratch> thread_scratch;  // thread_scratch.hpp: each on pages of its own
  // The blocks (thread_end) and their contact sums (ThreadScratch::block_contacts) are those of the
  // spheres' contact counts as they are: the next split starts from them (force_kernel.cpp).
  bool blocks_summed = false;
  // Thread t's block of the last force evaluation, if that had nt threads and n spheres (the
  // per-sphere passes keep each sphere's data on the core that computed its forces); else an even share.
  std::pair<std::size_t, std::size_t> kernel_block(std::size_t t, std::size_t nt, std::size_t n) const {
    if (thread_end.size() == nt && !thread_end.empty() && thread_end.back() == n)
      return {t == 0 ? 0 : thread_end[t - 1], thread_end[t]};
    return {n * t / nt, n * (t + 1) / nt};
  }
  // The last step's diagnostics.
  double max_overlap_fraction = 0;
  std::int64_t contacts = 0;
  double contact_power = 0;  // W (audit only)
  double layer_power = 0;    // W (audit only): the layer's dissipation, time-centred
  std::vector<Clump> clumps;
  double energy_scale = 0, wall_speed_seen = 0;
  bool initialized = false;
  bool kick_after_forces = false;  // the kernel's last loop does the second half-kick (step())
  bool moved_beyond_skin = false;  // set by the first half-kick: a sphere moved > skin / 2
  // Simulation::run, when nothing reads the particles between this step and the next: the kernel's
  // last loop does the next step's first half-kick too (half_kick.hpp's StepKick), and the force and
  // torque sums start at zero in the next evaluation (see step()).
  bool kick_ahead = false;
  bool first_kick_done = false;  // the coming step's first half-kick is done (by the last kernel)
  bool sums_zeroed = false;      // and every sphere's force and torque zeroed
  // The skin check's limit on a sphere's squared displacement since the build: (skin / 2)^2.
  double skin_limit2() const { return 0.25 * skin * skin; }
  // Whether this evaluation's second half-kick may take the next step's first (kick_ahead asked,
  // free spheres only, a list to check the skin against, no audit: it reads the sums after).
  bool may_kick_ahead(std::size_t n) const {
    return kick_ahead && clumps.empty() && !audit && list.valid && list.position_at_build.size() == n;
  }
  // After the step kick: the next step's first half-kick done, its skin check's answer, the rows.
  void kicked_ahead(bool moved, bool rows_written) {
    first_kick_done = sums_zeroed = true;
    moved_beyond_skin = moved;
    sphere_rows_fresh = rows_written;
  }
  // The kernel, chosen once per run from the contact model (force_kernel.cpp).
  using Kernel = void (*)(Simulation&);
  Kernel kernel = nullptr;
  ContactBatchFunction batch = nullptr;       // the contact laws over a batch, when batched_laws()
  PairGather gather = nullptr;                // and the gather that fills it (pair_gather.hpp)
  KinematicGather kinematics = kinematic_gather_function();  // and the batch's v_i - v_j, omega_i, omega_j
  FirstHalfKick first_half_kick = first_half_kick_function();     // half_kick.hpp
  SecondHalfKick second_half_kick = second_half_kick_function();  // the kernel's last loop, the layer's kick
  StepKick step_kick = step_kick_function();                      // the kernel's last loop, with kick_ahead
  std::vector<SphereRow> sphere_rows;         // the gather's position and radius of each sphere
  bool sphere_rows_fresh = false;             // written by the first half-kick since the last kernel
  WallBatchFunction wall_batch = nullptr;  // and the wall laws
  WallGather wall_gather = wall_gather_function();  // and the gather that fills their batch (wall_gather.hpp)
  PairParameterColumns pair_columns;       // pair_params as columns, for the batch
  PairParameterColumns wall_columns;       // wall_params as columns
  bool batched_contacts = true;
  bool audit = false;  // energy audit: scalar laws, contact power summed
  WallLayer layer;     // the lubricating layer (inactive without one)

  template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C>
  static void force_kernel(Simulation& sim);
  static Kernel select_kernel(const ContactModel& m);
  // Lists the spheres each wall is tested against (wall_spheres), for the walls that need it.
  void list_walls(Simulation& sim);
  // The batch functions for the model, or none (set_batched_contacts(false) or the energy audit).
  void select_batch(const ContactModel& m);
  // bonded_pair_params from pair_params and rest_bond_scale.
  void mix_rest_bonds();
};

}  // namespace pumpsim::dem
