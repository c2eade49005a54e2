// The two wall gathers of engine/wall_gather.hpp. This file is compiled with -ffp-contract=off
// (models/dem/CMakeLists.txt): each product and sum rounded alone in both.
#include "models/dem/engine/wall_gather.hpp"

#include "models/dem/engine/x86_variants.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

namespace {

// Sphere i, listed: its row at e if it is a candidate within range (the next row returned), else its
// histories zeroed (e returned).
template <WallShape kShape>
int gather_candidate(WallBatch& b, const Wall& wall, const WallGatherSources& s, std::int32_t i, int e) {
  const double r = s.radius[i];
  const WallContactGeometry wg = wall_contact_geometry_shape<kShape>(wall, s.position[i], r);
  if (!wg.candidate || wg.overlap <= -s.range) {
    zero_wall_histories(s, i);
    return e;
  }
  const ContactGeometry g =
      wall_candidate_geometry(wall, wg, s.velocity[i], s.spin[i], r, s.mass[i], s.sjkr, s.jkr ? s.cbrt_radius[i] : 0.0);
  b.slot[e] = i * s.walls + s.wall;
  b.i[e] = i;
  b.params[e] = s.phase[i] * s.wall_materials + wall.material;
  b.overlap[e] = g.overlap;
  b.nx[e] = g.normal.x, b.ny[e] = g.normal.y, b.nz[e] = g.normal.z;
  b.vx[e] = g.relative_velocity.x, b.vy[e] = g.relative_velocity.y, b.vz[e] = g.relative_velocity.z;
  b.wx[e] = g.relative_angular_velocity.x, b.wy[e] = g.relative_angular_velocity.y, b.wz[e] = g.relative_angular_velocity.z;
  b.radius[e] = r, b.mass[e] = g.m_star, b.sjkr_area[e] = g.sjkr_area, b.cbrt_radius[e] = g.cbrt_r_star;
  b.px[e] = wg.contact_point.x, b.py[e] = wg.contact_point.y, b.pz[e] = wg.contact_point.z;
  return e + 1;
}

// Spheres index[0, count) one by one; the rows' number returned.
template <WallShape kShape>
int gather_shape(WallBatch& b, const Wall& wall, const WallGatherSources& s, const std::int32_t* index, int count) {
  int e = 0;
  for (int q = 0; q < count; ++q)
    if (list_wall_sphere<kShape>(wall, s, index[q])) e = gather_candidate<kShape>(b, wall, s, index[q], e);
  return e;
}

int wall_gather_portable(WallBatch& b, const Wall& wall, const WallGatherSources& s, const std::int32_t* index, int count) {
  return with_wall_shape(wall.shape, [&](auto shape) { return gather_shape<decltype(shape)::value>(b, wall, s, index, count); });
}

#if PUMPSIM_X86_VARIANTS
PUMPSIM_AVX512_BEGIN
// The lanes of `keep`, in order, stored whole from `to` (the lanes past them zero).
PUMPSIM_AVX512 [[gnu::always_inline]] inline void compress_store(double* to, __mmask8 keep, __m512d a) {
  _mm512_storeu_pd(to, _mm512_maskz_compress_pd(keep, a));
}
PUMPSIM_AVX512 [[gnu::always_inline]] inline void compress_store(std::int32_t* to, __mmask8 keep, __m256i a) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(to), _mm256_maskz_compress_epi32(keep, a));
}

// A cylinder: eight spheres at a time, the arithmetic of wall_may_touch_shape, wall_contact_geometry_shape
// and wall_candidate_geometry lane by lane in the same order (so the same bits).
PUMPSIM_AVX512 int cylinder_gather_avx512(WallBatch& b, const Wall& wall, const WallGatherSources& s,
                                          const std::int32_t* index, int count) {
  const __m512d ox = _mm512_set1_pd(wall.origin.x), oy = _mm512_set1_pd(wall.origin.y), oz = _mm512_set1_pd(wall.origin.z);
  const __m512d ax = _mm512_set1_pd(wall.axis.x), ay = _mm512_set1_pd(wall.axis.y), az = _mm512_set1_pd(wall.axis.z);
  const __m512d big_r = _mm512_set1_pd(wall.radius), length = _mm512_set1_pd(wall.length), range = _mm512_set1_pd(s.range), minus_range = _mm512_set1_pd(-s.range);
  const __m512d length_range = _mm512_set1_pd(wall.length + s.range);
  const __m512d uvx = _mm512_set1_pd(wall.velocity.x), uvy = _mm512_set1_pd(wall.velocity.y), uvz = _mm512_set1_pd(wall.velocity.z);
  const __m512d ux = _mm512_set1_pd(wall.angular_velocity.x), uy = _mm512_set1_pd(wall.angular_velocity.y), uz = _mm512_set1_pd(wall.angular_velocity.z);
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), pi = _mm512_set1_pd(units::pi), sign = _mm512_set1_pd(-0.0);
  const __m256i walls = _mm256_set1_epi32(s.walls), wall_index = _mm256_set1_epi32(s.wall);
  const __m256i materials = _mm256_set1_epi32(s.wall_materials), material = _mm256_set1_epi32(wall.material);
  const bool bounded = wall.length > 0, inside = wall.inside;
  int e = 0;
  for (int q = 0; q < count; q += 8) {
    // The last few spheres: as many lanes, the others given the last sphere and masked off.
    const int lanes = count - q < 8 ? count - q : 8;
    alignas(32) std::int32_t last[8];
    if (lanes < 8)
      for (int l = 0; l < 8; ++l) last[l] = index[q + (l < lanes ? l : lanes - 1)];
    const std::int32_t* lane = lanes < 8 ? last : index + q;
    const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(lane));
    __m512d cx, cy, cz;
    avx512::transpose_vec3(s.position, lane, cx, cy, cz);
    const __m512d r = _mm512_i32gather_pd(i, s.radius, 8);
    const __m512d rx = _mm512_sub_pd(cx, ox), ry = _mm512_sub_pd(cy, oy), rz = _mm512_sub_pd(cz, oz);
    const __m512d sa = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(rx, ax), _mm512_mul_pd(ry, ay)), _mm512_mul_pd(rz, az));
    // wall_may_touch_shape<Cylinder>.
    const __m512d rho2 = _mm512_sub_pd(
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(rx, rx), _mm512_mul_pd(ry, ry)), _mm512_mul_pd(rz, rz)), _mm512_mul_pd(sa, sa));
    __mmask8 may = static_cast<__mmask8>((1u << lanes) - 1);
    if (inside) {
      const __m512d free = _mm512_sub_pd(_mm512_sub_pd(big_r, r), range);
      may &= _mm512_cmp_pd_mask(free, zero, _CMP_LE_OQ) | _mm512_cmp_pd_mask(rho2, _mm512_mul_pd(free, free), _CMP_GT_OQ);
    } else {
      const __m512d reach = _mm512_add_pd(_mm512_add_pd(big_r, r), range);
      may &= _mm512_cmp_pd_mask(rho2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
    }
    if (bounded)
      may &= _mm512_cmp_pd_mask(sa, minus_range, _CMP_NLT_UQ) & _mm512_cmp_pd_mask(sa, length_range, _CMP_NGT_UQ);
    for (int l = 0; l < lanes; ++l) set_wall_flag(s, lane[l], (may >> l) & 1);
    if (may == 0) continue;
    // wall_contact_geometry_shape<Cylinder>.
    __mmask8 keep = may;
    if (bounded) keep &= _mm512_cmp_pd_mask(sa, zero, _CMP_NLT_UQ) & _mm512_cmp_pd_mask(sa, length, _CMP_NGT_UQ);
    const __m512d qx = _mm512_sub_pd(rx, _mm512_mul_pd(ax, sa)), qy = _mm512_sub_pd(ry, _mm512_mul_pd(ay, sa)),
                  qz = _mm512_sub_pd(rz, _mm512_mul_pd(az, sa));
    const __m512d rho =
        _mm512_sqrt_pd(_mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(qx, qx), _mm512_mul_pd(qy, qy)), _mm512_mul_pd(qz, qz)));
    keep &= _mm512_cmp_pd_mask(rho, zero, _CMP_NLE_UQ);
    const __m512d inv = _mm512_div_pd(one, rho);
    __m512d nx = _mm512_mul_pd(qx, inv), ny = _mm512_mul_pd(qy, inv), nz = _mm512_mul_pd(qz, inv);  // out
    const __m512d px = _mm512_add_pd(_mm512_add_pd(ox, _mm512_mul_pd(ax, sa)), _mm512_mul_pd(nx, big_r));
    const __m512d py = _mm512_add_pd(_mm512_add_pd(oy, _mm512_mul_pd(ay, sa)), _mm512_mul_pd(ny, big_r));
    const __m512d pz = _mm512_add_pd(_mm512_add_pd(oz, _mm512_mul_pd(az, sa)), _mm512_mul_pd(nz, big_r));
    __m512d overlap;
    if (inside) {
      overlap = _mm512_sub_pd(r, _mm512_sub_pd(big_r, rho));
      nx = _mm512_xor_pd(nx, sign), ny = _mm512_xor_pd(ny, sign), nz = _mm512_xor_pd(nz, sign);
    } else {
      overlap = _mm512_sub_pd(r, _mm512_sub_pd(rho, big_r));
    }
    keep &= _mm512_cmp_pd_mask(overlap, minus_range, _CMP_NLE_UQ);
    for (__mmask8 out = may & static_cast<__mmask8>(~keep); out != 0; out &= static_cast<__mmask8>(out - 1))
      zero_wall_histories(s, lane[__builtin_ctz(out)]);
    if (keep == 0) continue;
    // wall_candidate_geometry.
    __m512d vx, vy, vz, wx, wy, wz;
    avx512::transpose_vec3(s.velocity, lane, vx, vy, vz);
    avx512::transpose_vec3(s.spin, lane, wx, wy, wz);
    const __m512d arm = _mm512_sub_pd(r, overlap);
    const __m512d cwx = _mm512_sub_pd(_mm512_mul_pd(wy, nz), _mm512_mul_pd(wz, ny));
    const __m512d cwy = _mm512_sub_pd(_mm512_mul_pd(wz, nx), _mm512_mul_pd(wx, nz));
    const __m512d cwz = _mm512_sub_pd(_mm512_mul_pd(wx, ny), _mm512_mul_pd(wy, nx));
    const __m512d dpx = _mm512_sub_pd(px, ox), dpy = _mm512_sub_pd(py, oy), dpz = _mm512_sub_pd(pz, oz);
    const __m512d wvx = _mm512_add_pd(uvx, _mm512_sub_pd(_mm512_mul_pd(uy, dpz), _mm512_mul_pd(uz, dpy)));
    const __m512d wvy = _mm512_add_pd(uvy, _mm512_sub_pd(_mm512_mul_pd(uz, dpx), _mm512_mul_pd(ux, dpz)));
    const __m512d wvz = _mm512_add_pd(uvz, _mm512_sub_pd(_mm512_mul_pd(ux, dpy), _mm512_mul_pd(uy, dpx)));
    const __m512d gvx = _mm512_sub_pd(_mm512_sub_pd(vx, _mm512_mul_pd(cwx, arm)), wvx);
    const __m512d gvy = _mm512_sub_pd(_mm512_sub_pd(vy, _mm512_mul_pd(cwy, arm)), wvy);
    const __m512d gvz = _mm512_sub_pd(_mm512_sub_pd(vz, _mm512_mul_pd(cwz, arm)), wvz);
    const __m512d mass = _mm512_i32gather_pd(i, s.mass, 8);
    const __m512d area = s.sjkr ? _mm512_mul_pd(pi, _mm512_sub_pd(_mm512_mul_pd(r, r), _mm512_mul_pd(arm, arm))) : zero;
    const __m512d cbrt = s.jkr ? _mm512_i32gather_pd(i, s.cbrt_radius, 8) : zero;
    const __m256i slot = _mm256_add_epi32(_mm256_mullo_epi32(i, walls), wall_index);
    const __m256i params = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_i32gather_epi32(s.phase, i, 4), materials), material);
    compress_store(b.slot + e, keep, slot), compress_store(b.i + e, keep, i), compress_store(b.params + e, keep, params);
    compress_store(b.overlap + e, keep, overlap);
    compress_store(b.nx + e, keep, nx), compress_store(b.ny + e, keep, ny), compress_store(b.nz + e, keep, nz);
    compress_store(b.vx + e, keep, gvx), compress_store(b.vy + e, keep, gvy), compress_store(b.vz + e, keep, gvz);
    compress_store(b.wx + e, keep, _mm512_sub_pd(wx, ux)), compress_store(b.wy + e, keep, _mm512_sub_pd(wy, uy)),
        compress_store(b.wz + e, keep, _mm512_sub_pd(wz, uz));
    compress_store(b.radius + e, keep, r), compress_store(b.mass + e, keep, mass);
    compress_store(b.sjkr_area + e, keep, area), compress_store(b.cbrt_radius + e, keep, cbrt);
    compress_store(b.px + e, keep, px), compress_store(b.py + e, keep, py), compress_store(b.pz + e, keep, pz);
    e += __builtin_popcount(static_cast<unsigned>(keep));
  }
  PUMPSIM_AVX512_LEAVE();
  return e;
}

int wall_gather_avx512(WallBatch& b, const Wall& wall, const WallGatherSources& s, const std::int32_t* index, int count) {
  if (wall.shape == WallShape::Cylinder) return cylinder_gather_avx512(b, wall, s, index, count);
  return wall_gather_portable(b, wall, s, index, count);
}
PUMPSIM_AVX512_END
#endif

}  // namespace

WallGather wall_gather_function(bool portable) {
  return PUMPSIM_CHOOSE_VERSION(portable, &wall_gather_avx512, &wall_gather_portable);
}

}  // namespace pumpsim::dem
