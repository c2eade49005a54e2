#include "models/dem/engine/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "models/dem/contact/mixing.hpp"
#include "models/dem/engine/x86_variants.hpp"

namespace pumpsim::dem {

namespace {

// The spheres of the cells in cell order, as the row filter reads them.
struct CellSpheres {
  const Vec3* x;
  const double* r;
  const std::int32_t* clump;
  const std::int32_t* order;  // the sphere's index
};

// Sphere i's partners among the cell spheres of the runs [begin[q], end[q]), q < runs: each j = order[k]
// with j > i, not of i's clump, closer than r_i + r_k + reach, written to row in cell order (their
// number returned). The row has room for 8 past the candidates (the AVX-512 filter stores eight at a time).
struct RowQuery {
  Vec3 x;
  double r, reach;
  std::int32_t clump, i;
};
using RowFilter = std::size_t (*)(const CellSpheres& c, const std::int32_t* begin, const std::int32_t* end, int runs,
                                  const RowQuery& q, std::int32_t* row);

// Every candidate written, the count moved on only for a pair kept (no branch on the tests).
std::size_t filter_portable(const CellSpheres& c, const std::int32_t* begin, const std::int32_t* end, int runs,
                            const RowQuery& q, std::int32_t* row) {
  std::size_t count = 0;
  for (int run = 0; run < runs; ++run)
    for (std::int32_t k = begin[run]; k < end[run]; ++k) {
      const std::int32_t j = c.order[k];
      const double cut = q.r + c.r[k] + q.reach;
      const bool rigid = q.clump >= 0 && q.clump == c.clump[k];  // a clump's own: no contact
      const int keep = static_cast<int>(j > q.i) & static_cast<int>(!rigid) & static_cast<int>(norm2(q.x - c.x[k]) < cut * cut);
      row[count] = j;
      count += static_cast<std::size_t>(keep);
    }
  return count;
}

#if PUMPSIM_X86_VARIANTS
PUMPSIM_AVX512_BEGIN
// Eight candidates at a time (the last few as masked lanes), the same arithmetic lane by lane: d =
// x_i - x_k, |d|^2 = (dx dx + dy dy) + dz dz, cut = (r_i + r_k) + reach, each rounded alone.
PUMPSIM_AVX512 std::size_t filter_avx512(const CellSpheres& c, const std::int32_t* begin, const std::int32_t* end,
                                         int runs, const RowQuery& q, std::int32_t* row) {
  const __m512d x0 = _mm512_set1_pd(q.x.x), y0 = _mm512_set1_pd(q.x.y), z0 = _mm512_set1_pd(q.x.z);
  const __m512d r0 = _mm512_set1_pd(q.r), add = _mm512_set1_pd(q.reach);
  const __m256i self = _mm256_set1_epi32(q.i), clump = _mm256_set1_epi32(q.clump);
  std::size_t count = 0;
  for (int run = 0; run < runs; ++run)
    for (std::int32_t k = begin[run], k_end = end[run]; k < k_end; k += 8) {
      const int lanes = k_end - k < 8 ? k_end - k : 8;
      const auto in = static_cast<__mmask8>((1u << lanes) - 1);
      const std::uint32_t words = lanes == 8 ? 0xffffffu : (1u << (3 * lanes)) - 1;  // of the 24 doubles
      const double* p = &c.x[k].x;
      __m512d x, y, z;
      avx512::split_xyz(_mm512_maskz_loadu_pd(static_cast<__mmask8>(words), p),
                        _mm512_maskz_loadu_pd(static_cast<__mmask8>(words >> 8), p + 8),
                        _mm512_maskz_loadu_pd(static_cast<__mmask8>(words >> 16), p + 16), x, y, z);
      const __m512d r = _mm512_maskz_loadu_pd(in, c.r + k);
      const __m256i j = _mm256_maskz_loadu_epi32(in, c.order + k);
      const __m512d dx = _mm512_sub_pd(x0, x), dy = _mm512_sub_pd(y0, y), dz = _mm512_sub_pd(z0, z);
      const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
      const __m512d cut = _mm512_add_pd(_mm512_add_pd(r0, r), add);
      __mmask8 keep = in & _mm512_cmp_pd_mask(d2, _mm512_mul_pd(cut, cut), _CMP_LT_OQ) & _mm256_cmpgt_epi32_mask(j, self);
      if (q.clump >= 0) keep &= static_cast<__mmask8>(~_mm256_cmpeq_epi32_mask(_mm256_maskz_loadu_epi32(in, c.clump + k), clump));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(row + count), _mm256_maskz_compress_epi32(keep, j));
      count += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(keep)));
    }
  PUMPSIM_AVX512_LEAVE();
  return count;
}
PUMPSIM_AVX512_END
#endif

RowFilter row_filter(bool portable) {
  return PUMPSIM_CHOOSE_VERSION(portable, &filter_avx512, &filter_portable);
}

}  // namespace

void NeighbourList::build(const Particles& p, double reach, int threads_wanted, bool jkr, double& max_radius) {
  const std::size_t n = p.size();
  // The last list becomes the "last" buffers; the new one is written into the buffers of the list
  // before it (their sizes set, every element then written).
  const bool had_list = valid;
  row_start.swap(last_rows_);
  neighbours.swap(last_neighbours_);
  shear.swap(last_shear_);
  rolling.swap(last_rolling_);
  bonded.swap(last_bonded_);
  const std::vector<std::int32_t>&old_rows = last_rows_, &old_nb = last_neighbours_;
  const std::vector<Vec3>&old_shear = last_shear_, &old_roll = last_rolling_;
  const std::vector<std::uint8_t>& old_bonded = last_bonded_;
  const std::size_t old_n = had_list ? old_rows.size() - 1 : 0;
  row_start.resize(n + 1);
  row_start[0] = 0;
  owner.clear();
  size_cube_roots(false, 0);
  position_at_build = p.position;
  phase32.assign(p.phase.begin(), p.phase.end());
  if (n == 0) {
    neighbours.clear(), shear.clear(), rolling.clear(), bonded.clear();
    valid = true;
    return;
  }
  double rmax = 0;
  Vec3 lo = p.position[0], hi = p.position[0];
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.radius[i]);
    const Vec3& x = p.position[i];
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  max_radius = std::max(max_radius, rmax);
  double cell = 2 * rmax + reach;
  auto count_cells = [&](double c, long& nx, long& ny, long& nz) {
    nx = std::max(1L, static_cast<long>((hi.x - lo.x) / c) + 1);
    ny = std::max(1L, static_cast<long>((hi.y - lo.y) / c) + 1);
    nz = std::max(1L, static_cast<long>((hi.z - lo.z) / c) + 1);
  };
  long nx, ny, nz;
  count_cells(cell, nx, ny, nz);
  while (static_cast<double>(nx) * ny * nz > 4.0 * n + 64) {  // far-flung particles: coarser cells
    cell *= 1.5;
    count_cells(cell, nx, ny, nz);
  }
  const double inv = 1.0 / cell;
  std::vector<std::int32_t>&cell_of = cell_of_, &cell_start = cell_start_, &order = order_;
  cell_of.resize(n), order.resize(n);
  cell_start.assign(static_cast<std::size_t>(nx * ny * nz + 1), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = p.position[i] - lo;
    const long cx = std::min(nx - 1, static_cast<long>(d.x * inv)), cy = std::min(ny - 1, static_cast<long>(d.y * inv)),
               cz = std::min(nz - 1, static_cast<long>(d.z * inv));
    cell_of[i] = static_cast<std::int32_t>((cz * ny + cy) * nx + cx);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c + 1 < cell_start.size(); ++c) cell_start[c + 1] += cell_start[c];
  // Each cell's spheres in index order.
  {
    std::vector<std::int32_t>& fill = cell_fill_;
    fill.assign(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::int32_t>(i);
  }
  // The spheres' positions, radii and clumps in cell order: a cell's spheres, and a row of three
  // cells along x, lie side by side.
  std::vector<Vec3>& cell_x = cell_x_;
  std::vector<double>& cell_r = cell_r_;
  std::vector<std::int32_t>& cell_clump = cell_clump_;
  cell_x.resize(n), cell_r.resize(n), cell_clump.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto j = static_cast<std::size_t>(order[k]);
    cell_x[k] = p.position[j];
    cell_r[k] = p.radius[j];
    cell_clump[k] = p.clump[j];
  }
  const CellSpheres cells{cell_x.data(), cell_r.data(), cell_clump.data(), order.data()};
  const RowFilter filter = row_filter(portable);
  // The rows in parallel, each thread a contiguous block of spheres: a row (the j > i within
  // reach, sorted) does not depend on any other, so the list is the serial one for any thread count.
  const int threads = std::max(1, threads_wanted);
  if (block_neighbours_.size() < static_cast<std::size_t>(threads)) block_neighbours_.resize(static_cast<std::size_t>(threads));
  std::vector<std::int32_t>& row_length = row_length_;
  row_length.resize(n);
  auto block_of = [n](int t, int nt) {
    return std::pair<std::size_t, std::size_t>{n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt),
                                               n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt)};
  };
  int used_threads = 1;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#pragma omp single
    used_threads = nt;
    const auto [begin, end] = block_of(t, nt);
    // The thread's rows in a vector of its own stack (its buffer taken from block_neighbours_ and
    // given back): the vectors' ends side by side in one cache line, which every append writes,
    // had the two cores pass that line to and fro (a build on two threads took as long as on one).
    std::vector<std::int32_t> out;
    out.swap(block_neighbours_[static_cast<std::size_t>(t)]);
    std::size_t used = 0;  // out's rows, from its start (the rest is room for the next rows)
    for (std::size_t i = begin; i < end; ++i) {
      const long c = cell_of[i];
      const long cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
      const long x0 = std::max(0L, cx - 1), x1 = std::min(nx - 1, cx + 1);
      const long z0 = std::max(0L, cz - 1), z1 = std::min(nz - 1, cz + 1);
      const long y0 = std::max(0L, cy - 1), y1 = std::min(ny - 1, cy + 1);
      // The cells in rows of three along x, each row's spheres one run of the cell order.
      std::int32_t run_begin[9], run_end[9];
      int runs = 0;
      std::size_t candidates = 0;
      for (long z = z0; z <= z1; ++z)
        for (long y = y0; y <= y1; ++y) {
          run_begin[runs] = cell_start[(z * ny + y) * nx + x0];
          run_end[runs] = cell_start[(z * ny + y) * nx + x1 + 1];
          candidates += static_cast<std::size_t>(run_end[runs] - run_begin[runs]);
          ++runs;
        }
      if (out.size() < used + candidates + 8) out.resize(2 * (used + candidates + 8));
      const RowQuery query{p.position[i], p.radius[i], reach, p.clump[i], static_cast<std::int32_t>(i)};
      std::int32_t* row = out.data() + used;
      const std::size_t count = filter(cells, run_begin, run_end, runs, query, row);
      std::sort(row, row + count);
      used += count;
      row_length[i] = static_cast<std::int32_t>(count);
    }
    out.swap(block_neighbours_[static_cast<std::size_t>(t)]);
  }
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] = row_start[i] + row_length[i];
  const auto total = static_cast<std::size_t>(row_start[n]);
  neighbours.resize(total);
  owner.resize(total);
  shear.resize(total);
  rolling.resize(total);
  if (bonds) bonded.resize(total);
  else bonded.clear();
  const bool carry = had_list && old_shear.size() == old_nb.size() && old_roll.size() == old_nb.size();
  const bool carry_bonds = bonds && old_bonded.size() == old_nb.size();
  size_cube_roots(jkr, n);
  // Each block into place, every pair's histories carried over from the previous list (rows sorted
  // by j) or zero.
#pragma omp parallel num_threads(used_threads)
  for (int t = omp_get_thread_num(); t < used_threads; t += omp_get_num_threads()) {
    const auto [begin, end] = block_of(t, used_threads);
    const std::int32_t* block = block_neighbours_[static_cast<std::size_t>(t)].data();
    std::copy(block, block + (row_start[end] - row_start[begin]), neighbours.begin() + row_start[begin]);
    for (std::size_t i = begin; i < end; ++i)
      std::fill(owner.begin() + row_start[i], owner.begin() + row_start[i + 1], static_cast<std::int32_t>(i));
    fill_cube_roots(p, begin, end);
    for (std::size_t i = begin; i < end; ++i) {
      const bool old_row = carry && i < old_n;
      auto ko = old_row ? static_cast<std::size_t>(old_rows[i]) : 0;
      const auto ko_end = old_row ? static_cast<std::size_t>(old_rows[i + 1]) : 0;
      for (auto k = static_cast<std::size_t>(row_start[i]); k < static_cast<std::size_t>(row_start[i + 1]); ++k) {
        const std::int32_t j = neighbours[k];
        while (ko < ko_end && old_nb[ko] < j) ++ko;
        const bool kept = ko < ko_end && old_nb[ko] == j;
        shear[k] = kept ? old_shear[ko] : Vec3{};
        rolling[k] = kept ? old_roll[ko] : Vec3{};
        if (bonds) bonded[k] = kept && carry_bonds ? old_bonded[ko] : 0;
      }
    }
  }
  valid = true;
}

void NeighbourList::compact(const std::vector<std::int32_t>& new_index) {
  if (!valid) return;
  std::vector<std::int32_t> rows{0}, nb;
  std::vector<Vec3> sh, ro, xb;
  std::vector<double> cb;
  std::vector<std::uint8_t> bo;
  const bool carry_bonds = bonded.size() == neighbours.size();
  for (std::size_t i = 0; i < new_index.size(); ++i) {
    if (new_index[i] < 0) continue;
    for (auto k = row_start[i]; k < row_start[i + 1]; ++k) {
      const auto j = new_index[neighbours[k]];
      if (j < 0) continue;
      nb.push_back(j);
      sh.push_back(shear[k]);
      ro.push_back(rolling[k]);
      if (carry_bonds) bo.push_back(bonded[k]);
      if (!neighbour_cbrt_r_star.empty()) cb.push_back(neighbour_cbrt_r_star[k]);
    }
    rows.push_back(static_cast<std::int32_t>(nb.size()));
    xb.push_back(position_at_build[i]);
  }
  row_start = std::move(rows);
  neighbours = std::move(nb);
  shear = std::move(sh);
  rolling = std::move(ro);
  if (carry_bonds) bonded = std::move(bo);
  neighbour_cbrt_r_star = std::move(cb);
  position_at_build = std::move(xb);
  owner.clear();  // index_slots, once the spheres are compacted too
  phase32.clear();
}

void NeighbourList::index_slots(const Particles& p) {
  phase32.assign(p.phase.begin(), p.phase.end());
  owner.resize(neighbours.size());
  for (std::size_t i = 0; i + 1 < row_start.size(); ++i)
    std::fill(owner.begin() + row_start[i], owner.begin() + row_start[i + 1], static_cast<std::int32_t>(i));
}

void NeighbourList::size_cube_roots(bool jkr, std::size_t n) {
  neighbour_cbrt_r_star.assign(jkr ? neighbours.size() : 0, 0.0);
  cbrt_radius.assign(jkr ? n : 0, 0.0);
}

void NeighbourList::fill_cube_roots(const Particles& p, std::size_t begin, std::size_t end) {
  if (cbrt_radius.empty()) return;
  for (std::size_t i = begin; i < end; ++i) {
    cbrt_radius[i] = std::cbrt(p.radius[i]);
    for (auto k = row_start[i]; k < row_start[i + 1]; ++k)
      neighbour_cbrt_r_star[k] = std::cbrt(effective_radius(p.radius[i], p.radius[neighbours[k]]));
  }
}

}  // namespace pumpsim::dem
