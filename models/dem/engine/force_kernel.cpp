// The forces (LAMMPS's PairGranular and FixWallGran in one pass): the templated kernel, one
// compiled instance per combination of contact laws, chosen once per run (select_kernel); each
// thread a block of spheres: its pairs (gathered into batches for the vectorised laws of
// engine/contact_batch.hpp, or the scalar loop), its wall contacts, then the halos' sums, gravity and
// the second half-kick. compute_forces adds the lubricating layer and sums the clumps.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "models/dem/contact/contact_kernel.hpp"
#include "models/dem/engine/block_split.hpp"
#include "models/dem/engine/simulation_impl.hpp"

namespace pumpsim::dem {

// (A named namespace, not an anonymous one: the kernel's templates capture it, and in a unity
// build, scripts/test.sh, GCC warns about a template's field of an internal type.)
namespace force_kernel_detail {
// Where a thread adds a pair's force on sphere j: its block's spheres [.., end) in the particle
// arrays, those past its block in its halo (index j - end). Held by value, so that the loops
// keep the pointers in registers.
struct BlockSums {
  Vec3* __restrict force;
  Vec3* __restrict torque;
  std::int32_t* __restrict count;
  Vec3* __restrict halo_force;
  Vec3* __restrict halo_torque;
  std::int32_t* __restrict halo_count;
  std::size_t end;
  void store_i(std::int32_t i, const Vec3& f, const Vec3& t, std::int32_t c) const {
    force[i] = f;
    torque[i] = t;
    count[i] = c;
  }
  void add_to_j(std::int32_t j, const Vec3& f, const Vec3& t) const {
    const bool halo = static_cast<std::size_t>(j) >= end;
    const std::size_t k = halo ? static_cast<std::size_t>(j) - end : static_cast<std::size_t>(j);
    (halo ? halo_force : force)[k] += f;
    (halo ? halo_torque : torque)[k] += t;
    ++(halo ? halo_count : count)[k];
  }
};
}  // namespace force_kernel_detail
using force_kernel_detail::BlockSums;

// A spin-wait's pause.
inline void cpu_relax() {
#if defined(__x86_64__)
  __builtin_ia32_pause();
#endif
}

template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C>
void Simulation::Impl::force_kernel(Simulation& sim) {
  auto& im = *sim.impl_;
  auto& p = sim.particles_;
  const std::size_t n = p.size(), nw = sim.walls_.size();
  const int threads = sim.config_.threads;
  const double dt = sim.dt_;
  const double range = im.range;
  const Vec3* __restrict x = p.position.data();
  const Vec3* __restrict v = p.velocity.data();
  const Vec3* __restrict w = p.angular_velocity.data();
  const double* __restrict rad = p.radius.data();
  const double* __restrict mass = p.mass.data();
  const std::uint8_t* __restrict phase = p.phase.data();
  const std::int32_t* __restrict rows = im.list.row_start.data();
  const std::int32_t* __restrict nb = im.list.neighbours.data();
  Vec3* __restrict shear = im.list.shear.data();
  Vec3* __restrict roll = im.list.rolling.data();
  const double* __restrict neighbour_cbrt = im.list.neighbour_cbrt_r_star.data();
  const double* __restrict cbrt_rad = im.list.cbrt_radius.data();
  // Rest bonds (contact/rest_bond.hpp; scalar loops only): a bonded pair takes the bonded
  // parameters; bond_now bonds every pair found touching in this evaluation.
  std::uint8_t* __restrict bonded = im.list.bonded.size() == im.list.neighbours.size() && !im.list.bonded.empty()
                                        ? im.list.bonded.data() : nullptr;
  const bool bond_now = im.bond_now && bonded != nullptr;
  const std::size_t np = im.n_phases, nwm = im.n_wall_materials;
  double max_overlap = 0;
  std::int64_t contacts = 0;
  constexpr bool kBatched = laws_batched(N, D, T, R, C);  // batched_laws()
  // Springs only for the laws that keep them (law_table.hpp): no history traffic otherwise.
  constexpr bool kShearSpring = law_keeps_spring(T), kRollingSpring = law_keeps_spring(R);
  if (im.wall_listed.size() != im.wall_shear.size()) {
    im.wall_listed.assign(im.wall_shear.size(), 1);
    im.wall_lists_valid = false;
  }
  std::uint8_t* __restrict wall_listed = im.wall_listed.data();
  im.list_walls(sim);
  // The gather's rows, unless the first half-kick has just written them (step()).
  const bool write_rows = kBatched && im.batch != nullptr && !(im.sphere_rows_fresh && im.sphere_rows.size() == n);
  if (kBatched && im.batch != nullptr) {
    if (im.list.owner.size() != im.list.neighbours.size() || im.list.phase32.size() != n) im.list.index_slots(p);
    im.sphere_rows.resize(n);
  }
  im.sphere_rows_fresh = false;
  const bool audit = im.audit;
  double contact_power = 0;
  // Each thread a contiguous block of spheres holding an equal share of the work (block_split.hpp);
  // it computes the block's pairs and wall contacts and writes the block's sums straight
  // into the particle arrays, those of the spheres past its block that its pairs reach (its halo)
  // apart, which the halo's owner adds after the barrier.
  {
    std::int64_t block_contacts[kMaxSplitThreads];
    const bool summed = im.blocks_summed && threads <= kMaxSplitThreads;
    for (int k = 0; summed && k < threads; ++k) block_contacts[k] = im.thread_scratch[static_cast<std::size_t>(k)].block_contacts;
    split_blocks(im.thread_end, block_contacts, summed, rows, p.contact_count.data(), n, threads);
  }
  int threads_used = threads;
  // The next step's first half-kick in the last loop too, when step() asks (Impl::may_kick_ahead)
  // and the second half-kick is here.
  const bool kick_ahead = im.kick_after_forces && im.may_kick_ahead(n);
  const double skin_limit2 = im.skin_limit2();
  SphereRow* ahead_rows = kBatched && im.batch != nullptr ? im.sphere_rows.data() : nullptr;
  const bool sums_zeroed = im.sums_zeroed;  // by the last evaluation's step kick
  im.sums_zeroed = false;
  int moved = 0;
  const std::uint64_t evaluation = ++im.evaluations;
#pragma omp parallel num_threads(threads) reduction(max : max_overlap) reduction(+ : contacts, contact_power) reduction(| : moved)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();  // threads, unless the runtime gives fewer: then even blocks
    const bool split = nt == threads;
    if (t == 0 && !split) threads_used = nt;
    const std::size_t block_begin = split ? (t == 0 ? 0 : im.thread_end[static_cast<std::size_t>(t - 1)]) : n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
    const std::size_t block_end = split ? im.thread_end[static_cast<std::size_t>(t)] : n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
    std::size_t top = block_end;
    for (std::size_t i = block_begin; i < block_end; ++i)
      if (rows[i + 1] > rows[i]) top = std::max(top, static_cast<std::size_t>(nb[rows[i + 1] - 1]) + 1);
    if (!split) im.thread_end[static_cast<std::size_t>(t)] = block_end;
    im.thread_top[t].top = top;
    im.thread_top[t].evaluation.store(evaluation, std::memory_order_release);
    ThreadScratch& scratch = im.thread_scratch[static_cast<std::size_t>(t)];
    scratch.halo_force.assign(top - block_end, Vec3{});
    scratch.halo_torque.assign(top - block_end, Vec3{});
    scratch.halo_count.assign(top - block_end, 0);
    Vec3* __restrict f = p.force.data();
    Vec3* __restrict tq = p.torque.data();
    std::int32_t* __restrict cnt = p.contact_count.data();
    if (!sums_zeroed) {
      std::fill(f + block_begin, f + block_end, Vec3{});
      std::fill(tq + block_begin, tq + block_end, Vec3{});
    }
    std::fill(cnt + block_begin, cnt + block_end, 0);  // (the counts are read by the split first)
    const BlockSums sums{f,
                         tq,
                         cnt,
                         scratch.halo_force.data(),
                         scratch.halo_torque.data(),
                         scratch.halo_count.data(),
                         block_end};
    if (write_rows) {
      // The gather's rows of the block's spheres (position and radius), read by every thread's pairs.
      for (std::size_t i = block_begin; i < block_end; ++i) im.sphere_rows[i] = {x[i].x, x[i].y, x[i].z, rad[i]};
#pragma omp barrier
    }
    Vec3* wf = scratch.wall_force.data();
    Vec3* wt = scratch.wall_torque.data();
    std::fill(wf, wf + nw, Vec3{});
    std::fill(wt, wt + nw, Vec3{});
    if (kBatched && im.batch != nullptr) {
      // Gather the pairs in reach into the thread's batch, run the laws over it vectorised
      // (contact_batch.hpp), scatter back in the batch's order (each pair's force and torques added
      // to i and to j in place, so the sums' order is fixed for a thread count).
      ContactBatch& b = scratch.batch;
      b.size = 0;
      const ContactSources sources{mass, neighbour_cbrt};
      const auto flush = [&] {
        im.kinematics(b, v, w);
        im.batch(b, sources, im.pair_columns, dt);
        // Locals, not the captures: the loop keeps them in registers.
        const BlockSums out = sums;
        Vec3* __restrict springs_out = shear;
        std::int64_t batch_contacts = 0;
        double batch_max_overlap = max_overlap;
        // Sphere i's contacts are consecutive in the batch (the gather follows the rows): its sums
        // are held in registers over its run, loaded at its first contact and stored after its last
        // (no other contact adds to i meanwhile: every j is past i). The additions are those of
        // adding each contact in memory, in the same order, so the bits are the same, without the
        // store and the load between two of them that chained one contact to the next.
        const int size = b.size;
        std::int32_t run_i = -1;
        Vec3 fi, ti;
        std::int32_t ci = 0;
        for (int e = 0; e < size; ++e) {
          if constexpr (kShearSpring) springs_out[b.slot[e]] = {b.sx[e], b.sy[e], b.sz[e]};
          if (!b.touching[e]) continue;
          const std::int32_t i = b.i[e], j = b.j[e];
          if (i != run_i) {
            if (run_i >= 0) out.store_i(run_i, fi, ti, ci);
            run_i = i;
            fi = out.force[i], ti = out.torque[i], ci = out.count[i];
          }
          const Vec3 fe{b.fx[e], b.fy[e], b.fz[e]};
          fi += fe;
          ti += Vec3{b.tix[e], b.tiy[e], b.tiz[e]};
          ++ci;
          out.add_to_j(j, -fe, Vec3{b.tjx[e], b.tjy[e], b.tjz[e]});
          ++batch_contacts;
          if (b.overlap[e] > batch_max_overlap * b.min_radius[e])  // divides rarely
            batch_max_overlap = b.overlap[e] / b.min_radius[e];
        }
        if (run_i >= 0) out.store_i(run_i, fi, ti, ci);
        contacts += batch_contacts;
        max_overlap = batch_max_overlap;
        b.size = 0;
      };
      // The gather (engine/pair_gather.hpp) over the block's list slots, rows one after the other,
      // into the batch until it is full, then the flush.
      const PairGatherSources gather_sources{im.sphere_rows.data(), im.list.phase32.data(), im.list.owner.data(), nb,
                                             kShearSpring ? shear : nullptr, static_cast<std::int32_t>(np), range};
      const std::int32_t k_end = rows[block_end];
      std::int32_t k = rows[block_begin];
      do {
        k = im.gather(b, gather_sources, k, k_end);
        flush();
      } while (k < k_end);
    } else {
      for (std::size_t i = block_begin; i < block_end; ++i) {
        const Vec3 xi = x[i], vi = v[i], wi = w[i];
        const double ri = rad[i], mi = mass[i];
        const PairParameters* pp_row = &im.pair_params[phase[i] * np];
        const PairParameters* bond_row = bonded ? &im.bonded_pair_params[phase[i] * np] : nullptr;
        Vec3 fi, ti;
        std::int32_t count_i = 0;
        for (std::int32_t k = rows[i]; k < rows[i + 1]; ++k) {
          const std::int32_t j = nb[k];
          const Vec3 d = xi - x[j];
          const double dist2 = norm2(d);
          const double rj = rad[j], rsum = ri + rj;
          const double reach = rsum + range;
          if (dist2 >= reach * reach) {
            if constexpr (kShearSpring) shear[k] = {};
            if constexpr (kRollingSpring) roll[k] = {};
            if (bonded) bonded[k] = 0;
            continue;
          }
          double arm_i, arm_j;
          ContactGeometry g = sphere_contact_geometry(d, dist2, ri, rj, mi, mass[j], vi - v[j], wi, w[j], arm_i, arm_j);
          if constexpr (N == NormalLaw::Jkr) g.cbrt_r_star = neighbour_cbrt[k];
          ContactResult res;
          const bool bond = bonded && (bond_now || bonded[k]);
          if (!compose_contact<N, D, T, R, C>((bond ? bond_row : pp_row)[phase[j]], g, dt, shear[k], roll[k], res)) {
            if (bonded) bonded[k] = 0;  // a bond that breaks is lost
            continue;
          }
          if (bond_now) bonded[k] = 1;
          fi += res.force;
          if (audit) contact_power += dot(res.force, g.relative_velocity) + dot(res.rolling_torque, g.relative_angular_velocity);
          const Vec3 n_x_ft = cross(g.normal, res.force - g.normal * res.normal_force);
          ti += res.rolling_torque - n_x_ft * arm_i;
          sums.add_to_j(j, -res.force, -(res.rolling_torque + n_x_ft * arm_j));
          ++count_i;
          ++contacts;
          const double r_min = std::min(ri, rj);
          if (g.overlap > max_overlap * r_min) max_overlap = g.overlap / r_min;  // divides rarely
        }
        f[i] += fi;
        tq[i] += ti;
        cnt[i] += count_i;
      }
    }
    if (nw > 0) {
      // The thread's spheres wall by wall (a sphere's wall forces added in wall order), only those
      // of the wall's list (list_walls: the others cannot touch it, and their histories with it are
      // zero), in chunks: the chunk's spheres flagged by whether they may touch (the histories of
      // those that left zeroed), then the candidates' contacts computed. A chunk is the
      // listed spheres among kChunk consecutive spheres of the block, so that a batch holds the
      // contacts it would hold were every sphere tested (the vectorised laws' last bits depend on
      // where a contact sits in the batch).
      constexpr int kChunk = kContactBatchSize;  // a chunk's contacts fit one wall batch
      std::int32_t listed[kChunk];
      WallBatch* batch = kBatched && im.batch != nullptr && im.wall_batch != nullptr ? &scratch.wall_batch : nullptr;
      WallGatherSources wall_sources{x, v, w, rad, mass, cbrt_rad, batch != nullptr ? im.list.phase32.data() : nullptr,
                                     kShearSpring ? im.wall_shear.data() : nullptr,
                                     kRollingSpring ? im.wall_rolling.data() : nullptr, wall_listed,
                                     static_cast<std::int32_t>(nw), 0, static_cast<std::int32_t>(nwm), range,
                                     C == CohesionLaw::Sjkr, N == NormalLaw::Jkr};
      for (std::size_t iw = 0; iw < nw; ++iw) {
        const Wall& wall = sim.walls_[iw];
        wall_sources.wall = static_cast<std::int32_t>(iw);
        const std::vector<std::int32_t>& spheres = im.wall_spheres[iw];
        const auto first = std::lower_bound(spheres.begin(), spheres.end(), static_cast<std::int32_t>(block_begin));
        const auto last = std::lower_bound(first, spheres.end(), static_cast<std::int32_t>(block_end));
        for (auto chunk = first; chunk < last;) {
          const std::size_t begin = block_begin + (static_cast<std::size_t>(*chunk) - block_begin) / kChunk * kChunk;
          const auto chunk_end = std::lower_bound(chunk, chunk + std::min<std::ptrdiff_t>(kChunk, last - chunk),
                                                  static_cast<std::int32_t>(std::min(begin + kChunk, block_end)));
          const int size = static_cast<int>(chunk_end - chunk);
          const std::int32_t* index = &*chunk;
          chunk = chunk_end;
          const auto add_contact = [&](std::size_t i, const Vec3& force, const Vec3& torque, const Vec3& rolling,
                                       const Vec3& contact_point, double overlap) {
            f[i] += force;
            tq[i] += torque;
            wf[iw] -= force;
            wt[iw] -= cross(contact_point - wall.origin, force) + rolling;
            if (overlap > max_overlap * rad[i]) max_overlap = overlap / rad[i];
          };
          // The batched laws: the chunk's candidates gathered into the wall batch (engine/wall_gather.hpp:
          // one chunk's contacts at most, so one flush per chunk). The scalar ones: the chunk listed,
          // then each candidate's geometry and laws here, with the geometry of the wall's shape inlined
          // for the common ones.
          int batched = 0;
          if (batch != nullptr) {
            batched = im.wall_gather(*batch, wall, wall_sources, index, size);
          } else {
            const int count = list_wall_chunk(wall, wall_sources, index, size, listed);
            const auto candidates = [&](const auto& geometry) {
              for (int q = 0; q < count; ++q) {
                const std::size_t i = static_cast<std::size_t>(listed[q]);
                const double ri = rad[i];
                Vec3& hs = im.wall_shear[i * nw + iw];
                Vec3& hr = im.wall_rolling[i * nw + iw];
                const WallContactGeometry wg = geometry(x[i], ri);
                if (!wg.candidate || wg.overlap <= -range) {
                  zero_wall_histories(wall_sources, listed[q]);
                  continue;
                }
                const ContactGeometry g = wall_candidate_geometry(wall, wg, v[i], w[i], ri, mass[i], C == CohesionLaw::Sjkr,
                                                                  N == NormalLaw::Jkr ? cbrt_rad[i] : 0.0);
                const auto params = phase[i] * nwm + static_cast<std::size_t>(wall.material);
                ContactResult res;
                if (!compose_contact<N, D, T, R, C>(im.wall_params[params], g, dt, hs, hr, res)) continue;
                if (audit) contact_power += dot(res.force, g.relative_velocity) + dot(res.rolling_torque, g.relative_angular_velocity);
                const Vec3 n_x_ft = cross(g.normal, res.force - g.normal * res.normal_force);
                add_contact(i, res.force, res.rolling_torque - n_x_ft * (ri - wg.overlap), res.rolling_torque,
                            wg.contact_point, wg.overlap);
              }
            };
            switch (wall.shape) {
              case WallShape::Plane:
                candidates([&](const Vec3& c, double r) { return wall_contact_geometry_shape<WallShape::Plane>(wall, c, r); });
                break;
              case WallShape::Cylinder:
                candidates([&](const Vec3& c, double r) { return wall_contact_geometry_shape<WallShape::Cylinder>(wall, c, r); });
                break;
              default: candidates([&](const Vec3& c, double r) { return wall_contact_geometry(wall, c, r); }); break;
            }
          }
          if (batched > 0) {
            WallBatch& wb = *batch;
            wb.size = batched;
            im.wall_batch(wb, im.wall_shear.data(), im.wall_columns, dt);
            for (int e = 0; e < batched; ++e) {
              if constexpr (kShearSpring)
                im.wall_shear[static_cast<std::size_t>(wb.slot[e])] = {wb.sx[e], wb.sy[e], wb.sz[e]};
              if (!wb.touching[e]) continue;
              add_contact(static_cast<std::size_t>(wb.i[e]), {wb.fx[e], wb.fy[e], wb.fz[e]}, {wb.tx[e], wb.ty[e], wb.tz[e]},
                          {wb.rx[e], wb.ry[e], wb.rz[e]}, {wb.px[e], wb.py[e], wb.pz[e]}, wb.overlap[e]);
            }
          }
        }
      }
    }
    // Each thread its block: the halos of the blocks before it that reach a sphere added in
    // thread order, gravity added, and (during a step) the free spheres given the second half-kick
    // of velocity Verlet (clumps follow in integrate_clumps_second_half, after their sums).
    // (Halo by halo, then sphere by sphere: each sphere's sums in the same order.) The spheres of
    // the block past every earlier thread's top get no halo and are read by no other thread's
    // pairs, so they are done before the barrier (thread 0: its whole block), the others after it.
    const Vec3 gravity = sim.config_.gravity_m_s2;
    const auto kick = [&](std::size_t begin, std::size_t end) {
      if (begin >= end) return;
      if (kick_ahead) {
        if (im.step_kick(half_kick_arrays(p, im.list.position_at_build.data(), ahead_rows), begin, end, dt, &gravity,
                         skin_limit2))
          moved = 1;
      } else {
        im.second_half_kick(half_kick_arrays(p, nullptr), begin, end, dt, &gravity, im.kick_after_forces);
      }
    };
    std::size_t reached = block_begin;  // the earlier threads' tops
    for (int k = 0; k < t; ++k) {
      const Simulation::Impl::ThreadTop& other = im.thread_top[static_cast<std::size_t>(k)];
      while (other.evaluation.load(std::memory_order_acquire) != evaluation) cpu_relax();
      reached = std::max(reached, other.top);
    }
    const std::size_t own = std::min(reached, block_end);  // [own, block_end): no halo, no reader
    kick(own, block_end);
#pragma omp barrier
    for (int k = 0; k < t; ++k) {
      const std::size_t end = std::min(block_end, im.thread_top[static_cast<std::size_t>(k)].top);
      const ThreadScratch& before = im.thread_scratch[static_cast<std::size_t>(k)];
      for (std::size_t i = block_begin; i < end; ++i) {
        const std::size_t slot = i - im.thread_end[k];
        p.force[i] += before.halo_force[slot];
        p.torque[i] += before.halo_torque[slot];
        p.contact_count[i] += before.halo_count[slot];
      }
    }
    // The block's contact counts, final now, summed for the next split.
    std::int64_t block_contacts = 0;
    for (std::size_t i = block_begin; i < block_end; ++i) block_contacts += p.contact_count[i];
    scratch.block_contacts = block_contacts;
    kick(block_begin, own);
  }
  if (kick_ahead) im.kicked_ahead(moved != 0, ahead_rows != nullptr);
  for (std::size_t iw = 0; iw < nw; ++iw) {
    Vec3 fs, ts;
    for (int k = 0; k < threads; ++k) {
      fs += im.thread_scratch[static_cast<std::size_t>(k)].wall_force[iw];
      ts += im.thread_scratch[static_cast<std::size_t>(k)].wall_torque[iw];
    }
    sim.walls_[iw].force = fs;
    sim.walls_[iw].torque = ts;
  }
  im.blocks_summed = threads_used == threads;
  if (!im.blocks_summed) im.thread_end.assign(static_cast<std::size_t>(threads), n);  // no split: thread 0's block all
  im.max_overlap_fraction = max_overlap;
  im.contacts = contacts;
  im.bond_now = false;
  im.contact_power = contact_power;
}

void Simulation::Impl::list_walls(Simulation& sim) {
  const auto& p = sim.particles_;
  const std::size_t n = p.size(), nw = sim.walls_.size();
  if (wall_spheres.size() != nw) {
    wall_spheres.assign(nw, {});
    wall_poses.assign(nw, Wall{});
    wall_lists_valid = false;
  }
  // From the positions at the neighbour list's build, from which no sphere is more than half the
  // skin away at a force evaluation (else the list is built again, and this with it); without
  // them (no list yet), from the current positions, and listed again at the next evaluation.
  const bool at_build = list.valid && list.position_at_build.size() == n;
  const Vec3* x0 = at_build ? list.position_at_build.data() : p.position.data();
  const double margin = skin;
  for (std::size_t iw = 0; iw < nw; ++iw) {
    const Wall& wall = sim.walls_[iw];
    const double reach = std::max(range, layer.band_reach(iw));
    if (wall_lists_valid && wall_pose_change(wall_poses[iw], wall, max_radius + reach + margin) <= 0.5 * skin) continue;
    std::vector<std::int32_t>& spheres = wall_spheres[iw];
    spheres.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (wall_may_touch_within(wall, x0[i], p.radius[i], reach, margin)) {
        spheres.push_back(static_cast<std::int32_t>(i));
        continue;
      }
      const std::size_t slot = i * nw + iw;
      if (wall_listed[slot]) {  // off the list, so never tested: its histories zeroed now
        wall_shear[slot] = {};
        wall_rolling[slot] = {};
        wall_listed[slot] = 0;
      }
    }
    wall_poses[iw] = wall;
  }
  wall_lists_valid = at_build;
}

Simulation::Impl::Kernel Simulation::Impl::select_kernel(const ContactModel& m) {
  // Once per run: each compatible combination of the law table's laws is its own compiled kernel.
  return with_laws(m, [](auto n, auto d, auto t, auto r, auto c) -> Kernel {
    using N = decltype(n); using D = decltype(d); using T = decltype(t); using R = decltype(r); using C = decltype(c);
    if constexpr (laws_compatible(N::value, C::value))
      return &force_kernel<N::value, D::value, T::value, R::value, C::value>;
    else return nullptr;  // refused by check_contact_model before
  });
}

void Simulation::compute_forces() {
  auto& im = *impl_;
  if (im.layer.active()) {
    // The layer's forces join the contacts' before the second half-kick, which the kernel then
    // leaves to this function (without a layer the kernel kicks in its last loop, as before).
    const bool kick = im.kick_after_forces;
    im.kick_after_forces = false;
    im.kernel(*this);
    im.kick_after_forces = kick;
    auto& p = particles_;
    im.layer.apply(p, walls_, p.force.data(), p.torque.data(), dt_, config_.threads, &im.wall_spheres);
    if (im.audit) audit_time_centring();
    if (kick) {  // (gravity added by the kernel)
      const std::size_t n = p.size();
      const bool ahead = im.may_kick_ahead(n);  // with the next step's first half-kick (step())
      SphereRow* rows = ahead && im.batch != nullptr && im.sphere_rows.size() == n ? im.sphere_rows.data() : nullptr;
      const HalfKickArrays arrays = half_kick_arrays(p, ahead ? im.list.position_at_build.data() : nullptr, rows);
      const double limit2 = im.skin_limit2();
      int moved = 0;
#pragma omp parallel num_threads(config_.threads) reduction(| : moved)
      {
        const auto [begin, end] = im.kernel_block(static_cast<std::size_t>(omp_get_thread_num()),
                                                  static_cast<std::size_t>(omp_get_num_threads()), n);
        if (!ahead) im.second_half_kick(arrays, begin, end, dt_, nullptr, true);
        else if (im.step_kick(arrays, begin, end, dt_, nullptr, limit2)) moved = 1;
      }
      if (ahead) im.kicked_ahead(moved != 0, rows != nullptr);
    }
  } else {
    im.kernel(*this);
    if (im.audit) audit_time_centring();
  }
  // Rigid clumps: total force and torque about the centre of mass.
  for (auto& c : impl_->clumps) sum_clump_forces(c, particles_);
}

// The kernel's contact power uses the velocities at the half step (after the first half-kick),
// which is biased by O(dt) for stiff contacts. Velocity Verlet's exact discrete work of a force F
// evaluated at x(t + dt) is F . (v(t + dt/2) + v(t + 3dt/2)) / 2 dt, and v(t + 3dt/2) - v(t + dt/2) =
// F_total dt / m for a free sphere: so each part's power gains F_part . F_total / m dt / 2 (and
// the torques' likewise), which this adds to the contacts' and the layer's powers. With it the
// audit's parts add up to the kinetic energy change to round-off (for free spheres: clumps are
// not audited).
void Simulation::audit_time_centring() {
  auto& im = *impl_;
  const auto& p = particles_;
  const Vec3 g = config_.gravity_m_s2;
  const bool layer = im.layer.active();
  const std::vector<Vec3>* lf = layer ? &im.layer.particle_force() : nullptr;
  const std::vector<Vec3>* lt = layer ? &im.layer.particle_torque() : nullptr;
  double contacts = 0, layer_part = 0;
  const double h = 0.5 * dt_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.clump[i] >= 0) continue;
    const Vec3 a = p.force[i] * (h / p.mass[i]), alpha = p.torque[i] * (h / p.inertia[i]);
    Vec3 fc = p.force[i] - g * p.mass[i], tc = p.torque[i];
    if (layer) {
      fc -= (*lf)[i];
      tc -= (*lt)[i];
      layer_part += dot((*lf)[i], a) + dot((*lt)[i], alpha);
    }
    contacts += dot(fc, a) + dot(tc, alpha);
  }
  im.contact_power += contacts;
  im.layer_power = (layer ? im.layer.last().power_W : 0.0) - layer_part;
}

}  // namespace pumpsim::dem
