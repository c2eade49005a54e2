#include "models/dem/engine/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "models/dem/contact/mixing.hpp"

namespace pumpsim::dem {

void NeighbourList::build(const Particles& p, double reach, int threads_wanted, bool jkr, double& max_radius) {
  const std::size_t n = p.size();
  std::vector<std::int32_t> old_rows = std::move(row_start), old_nb = std::move(neighbours);
  std::vector<Vec3> old_shear = std::move(shear), old_roll = std::move(rolling);
  std::vector<std::uint8_t> old_bonded = std::move(bonded);
  const bool had_list = valid;
  const std::size_t old_n = had_list ? old_rows.size() - 1 : 0;
  row_start.assign(n + 1, 0);
  neighbours.clear();
  shear.clear();
  rolling.clear();
  bonded.clear();
  owner.clear();
  size_cube_roots(false, 0);
  position_at_build = p.position;
  phase32.assign(p.phase.begin(), p.phase.end());
  if (n == 0) {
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
  std::vector<std::int32_t> cell_of(n), cell_start(nx * ny * nz + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = p.position[i] - lo;
    const long cx = std::min(nx - 1, static_cast<long>(d.x * inv)), cy = std::min(ny - 1, static_cast<long>(d.y * inv)),
               cz = std::min(nz - 1, static_cast<long>(d.z * inv));
    cell_of[i] = static_cast<std::int32_t>((cz * ny + cy) * nx + cx);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c + 1 < cell_start.size(); ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<std::int32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::int32_t>(i);
  }
  // The spheres' positions, radii and clumps in cell order: a cell's spheres, and a row of three
  // cells along x, lie side by side.
  std::vector<Vec3> cell_x(n);
  std::vector<double> cell_r(n);
  std::vector<std::int32_t> cell_clump(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto j = static_cast<std::size_t>(order[k]);
    cell_x[k] = p.position[j];
    cell_r[k] = p.radius[j];
    cell_clump[k] = p.clump[j];
  }
  // The rows in parallel, each thread a contiguous block of spheres: a row (the j > i within
  // reach, sorted) does not depend on any other, so the list is the serial one for any thread count.
  const int threads = std::max(1, threads_wanted);
  std::vector<std::vector<std::int32_t>> block_neighbours(static_cast<std::size_t>(threads));
  std::vector<std::int32_t> row_length(n);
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
    std::vector<std::int32_t>& out = block_neighbours[static_cast<std::size_t>(t)];
    std::vector<std::int32_t> row;
    for (std::size_t i = begin; i < end; ++i) {
      const long c = cell_of[i];
      const long cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
      const long x0 = std::max(0L, cx - 1), x1 = std::min(nx - 1, cx + 1);
      const long z0 = std::max(0L, cz - 1), z1 = std::min(nz - 1, cz + 1);
      const long y0 = std::max(0L, cy - 1), y1 = std::min(ny - 1, cy + 1);
      std::size_t candidates = 0;
      for (long z = z0; z <= z1; ++z)
        for (long y = y0; y <= y1; ++y)
          candidates += static_cast<std::size_t>(cell_start[(z * ny + y) * nx + x1 + 1] - cell_start[(z * ny + y) * nx + x0]);
      if (row.size() < candidates) row.resize(candidates);
      const Vec3 xi = p.position[i];
      const double ri = p.radius[i];
      const std::int32_t clump_i = p.clump[i];
      const auto self = static_cast<std::int32_t>(i);
      std::size_t count = 0;
      // The cells in rows of three along x, each row's spheres one run of the cell order; every
      // candidate written, the count moved on only for a pair kept (no branch on the tests).
      for (long z = z0; z <= z1; ++z)
        for (long y = y0; y <= y1; ++y) {
          const std::int32_t k_end = cell_start[(z * ny + y) * nx + x1 + 1];
          for (std::int32_t k = cell_start[(z * ny + y) * nx + x0]; k < k_end; ++k) {
            const std::int32_t j = order[k];
            const double cut = ri + cell_r[k] + reach;
            const bool rigid = clump_i >= 0 && clump_i == cell_clump[k];  // a clump's own: no contact
            const int keep = static_cast<int>(j > self) & static_cast<int>(!rigid) &
                             static_cast<int>(norm2(xi - cell_x[k]) < cut * cut);
            row[count] = j;
            count += static_cast<std::size_t>(keep);
          }
        }
      std::sort(row.begin(), row.begin() + static_cast<std::ptrdiff_t>(count));
      out.insert(out.end(), row.begin(), row.begin() + static_cast<std::ptrdiff_t>(count));
      row_length[i] = static_cast<std::int32_t>(count);
    }
  }
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] = row_start[i] + row_length[i];
  const auto total = static_cast<std::size_t>(row_start[n]);
  neighbours.resize(total);
  owner.resize(total);
  shear.assign(total, Vec3{});
  rolling.assign(total, Vec3{});
  if (bonds) bonded.assign(total, 0);
  const bool carry_bonds = bonds && old_bonded.size() == old_nb.size();
  size_cube_roots(jkr, n);
  // Each block into place, carrying the histories over from the previous list (rows sorted by j).
#pragma omp parallel num_threads(used_threads)
  for (int t = omp_get_thread_num(); t < used_threads; t += omp_get_num_threads()) {
    const auto [begin, end] = block_of(t, used_threads);
    const auto& block = block_neighbours[static_cast<std::size_t>(t)];
    std::copy(block.begin(), block.end(), neighbours.begin() + row_start[begin]);
    for (std::size_t i = begin; i < end; ++i)
      std::fill(owner.begin() + row_start[i], owner.begin() + row_start[i + 1], static_cast<std::int32_t>(i));
    fill_cube_roots(p, begin, end);
    for (std::size_t i = begin; i < end && had_list && i < old_n; ++i) {
      auto ko = static_cast<std::size_t>(old_rows[i]);
      const auto ko_end = static_cast<std::size_t>(old_rows[i + 1]);
      for (auto k = row_start[i]; k < row_start[i + 1]; ++k) {
        const std::int32_t j = neighbours[k];
        while (ko < ko_end && old_nb[ko] < j) ++ko;
        if (ko < ko_end && old_nb[ko] == j) {
          shear[k] = old_shear[ko];
          rolling[k] = old_roll[ko];
          if (carry_bonds) bonded[k] = old_bonded[ko];
        }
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
