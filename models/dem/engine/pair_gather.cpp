// The two gathers of engine/pair_gather.hpp. This file is compiled with -ffp-contract=off
// (models/dem/CMakeLists.txt): |d|^2 rounded as (dx dx + dy dy) + dz dz in both.
#include "models/dem/engine/pair_gather.hpp"

#include "models/dem/engine/x86_variants.hpp"

namespace pumpsim::dem {

namespace {

// Slot by slot.
std::int32_t gather_portable(ContactBatch& b, const PairGatherSources& s, std::int32_t k, std::int32_t k_end) {
  const SphereRow* __restrict spheres = s.spheres;
  const std::int32_t* __restrict owner = s.owner;
  const std::int32_t* __restrict list = s.neighbours;
  const std::int32_t* __restrict phase = s.phase;
  Vec3* __restrict springs = s.springs;
  int size = b.size;
  for (; k < k_end && size < kContactBatchSize; ++k) {
    const std::int32_t i = owner[k], j = list[k];
    const SphereRow& a = spheres[i];
    const SphereRow& c = spheres[j];
    const double dx = a.x - c.x, dy = a.y - c.y, dz = a.z - c.z;
    const double dist2 = (dx * dx + dy * dy) + dz * dz;
    const double reach = (a.r + c.r) + s.range;
    const int e = size;
    b.slot[e] = k;
    b.i[e] = i;
    b.j[e] = j;
    b.params[e] = phase[i] * s.phases + phase[j];
    b.dx[e] = dx, b.dy[e] = dy, b.dz[e] = dz, b.dist2[e] = dist2;
    b.ri[e] = a.r, b.rj[e] = c.r;
    if (springs != nullptr) {
      b.sx[e] = springs[k].x, b.sy[e] = springs[k].y, b.sz[e] = springs[k].z;
      springs[k] = {};
    }
    size = e + (dist2 < reach * reach);
  }
  b.size = size;
  return k;
}

// Pair by pair.
void kinematics_portable(ContactBatch& b, const Vec3* velocity, const Vec3* spin, int begin) {
  for (int e = begin; e < b.size; ++e) {
    const std::int32_t i = b.i[e], j = b.j[e];
    const Vec3 dv = velocity[i] - velocity[j];
    b.dvx[e] = dv.x, b.dvy[e] = dv.y, b.dvz[e] = dv.z;
    b.wix[e] = spin[i].x, b.wiy[e] = spin[i].y, b.wiz[e] = spin[i].z;
    b.wjx[e] = spin[j].x, b.wjy[e] = spin[j].y, b.wjz[e] = spin[j].z;
  }
}
void kinematic_gather_portable(ContactBatch& b, const Vec3* velocity, const Vec3* spin) {
  kinematics_portable(b, velocity, spin, 0);
}

#if PUMPSIM_X86_VARIANTS
PUMPSIM_AVX512_BEGIN
PUMPSIM_AVX512 [[gnu::always_inline]] inline void transpose_rows(const SphereRow* const* row, __m512d& x, __m512d& y,
                                                                 __m512d& z, __m512d& r) {
  avx512::transpose_8x4(_mm256_load_pd(&row[0]->x), _mm256_load_pd(&row[1]->x), _mm256_load_pd(&row[2]->x),
                _mm256_load_pd(&row[3]->x), _mm256_load_pd(&row[4]->x), _mm256_load_pd(&row[5]->x),
                _mm256_load_pd(&row[6]->x), _mm256_load_pd(&row[7]->x), x, y, z, r);
}

PUMPSIM_AVX512 void kinematic_gather_avx512(ContactBatch& b, const Vec3* velocity, const Vec3* spin) {
  int e = 0;
  for (; e + 8 <= b.size; e += 8) {
    __m512d vix, viy, viz, vjx, vjy, vjz;
    avx512::transpose_vec3(velocity, b.i + e, vix, viy, viz);
    avx512::transpose_vec3(velocity, b.j + e, vjx, vjy, vjz);
    _mm512_store_pd(b.dvx + e, _mm512_sub_pd(vix, vjx));
    _mm512_store_pd(b.dvy + e, _mm512_sub_pd(viy, vjy));
    _mm512_store_pd(b.dvz + e, _mm512_sub_pd(viz, vjz));
    __m512d wx, wy, wz;
    avx512::transpose_vec3(spin, b.i + e, wx, wy, wz);
    _mm512_store_pd(b.wix + e, wx);
    _mm512_store_pd(b.wiy + e, wy);
    _mm512_store_pd(b.wiz + e, wz);
    avx512::transpose_vec3(spin, b.j + e, wx, wy, wz);
    _mm512_store_pd(b.wjx + e, wx);
    _mm512_store_pd(b.wjy + e, wy);
    _mm512_store_pd(b.wjz + e, wz);
  }
  PUMPSIM_AVX512_LEAVE();
  kinematics_portable(b, velocity, spin, e);
}

// Eight slots a time while the batch has room for their pairs in reach (the rows are written eight
// at a time from the batch's size: ContactBatch's input arrays have room past a full batch), then
// slot by slot (so the batches are those of the portable gather).
PUMPSIM_AVX512 std::int32_t gather_avx512(ContactBatch& b, const PairGatherSources& s, std::int32_t k,
                                          std::int32_t k_end) {
  const SphereRow* spheres = s.spheres;
  const __m512d range = _mm512_set1_pd(s.range);
  const __m256i phases = _mm256_set1_epi32(s.phases);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  int size = b.size;
  while (k + 8 <= k_end && size < kContactBatchSize) {
    const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.owner + k));
    const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.neighbours + k));
    alignas(32) std::int32_t is[8], js[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(is), i);
    _mm256_store_si256(reinterpret_cast<__m256i*>(js), j);
    const SphereRow* ri[8] = {spheres + is[0], spheres + is[1], spheres + is[2], spheres + is[3],
                              spheres + is[4], spheres + is[5], spheres + is[6], spheres + is[7]};
    const SphereRow* rj[8] = {spheres + js[0], spheres + js[1], spheres + js[2], spheres + js[3],
                              spheres + js[4], spheres + js[5], spheres + js[6], spheres + js[7]};
    __m512d xi, yi, zi, rad_i, xj, yj, zj, rad_j;
    transpose_rows(ri, xi, yi, zi, rad_i);
    transpose_rows(rj, xj, yj, zj, rad_j);
    const __m512d dx = _mm512_sub_pd(xi, xj), dy = _mm512_sub_pd(yi, yj), dz = _mm512_sub_pd(zi, zj);
    const __m512d dist2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __m512d reach = _mm512_add_pd(_mm512_add_pd(rad_i, rad_j), range);
    const __mmask8 in = _mm512_cmp_pd_mask(dist2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
    if (size + __builtin_popcount(static_cast<unsigned>(in)) > kContactBatchSize) break;  // the last few: one by one
    const __m256i slot = _mm256_add_epi32(_mm256_set1_epi32(k), lanes);
    // One phase: every phase is 0, and so every index (no gather needed).
    const __m256i params = s.phases == 1 ? _mm256_setzero_si256()
                                         : _mm256_add_epi32(_mm256_mullo_epi32(_mm256_i32gather_epi32(s.phase, i, 4), phases),
                                                            _mm256_i32gather_epi32(s.phase, j, 4));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.slot + size), _mm256_maskz_compress_epi32(in, slot));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.i + size), _mm256_maskz_compress_epi32(in, i));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.j + size), _mm256_maskz_compress_epi32(in, j));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.params + size), _mm256_maskz_compress_epi32(in, params));
    _mm512_storeu_pd(b.dx + size, _mm512_maskz_compress_pd(in, dx));
    _mm512_storeu_pd(b.dy + size, _mm512_maskz_compress_pd(in, dy));
    _mm512_storeu_pd(b.dz + size, _mm512_maskz_compress_pd(in, dz));
    _mm512_storeu_pd(b.dist2 + size, _mm512_maskz_compress_pd(in, dist2));
    _mm512_storeu_pd(b.ri + size, _mm512_maskz_compress_pd(in, rad_i));
    _mm512_storeu_pd(b.rj + size, _mm512_maskz_compress_pd(in, rad_j));
    if (s.springs != nullptr) {
      double* sp = &s.springs[k].x;
      __m512d sx, sy, sz;  // the springs of the eight slots
      avx512::split_xyz(_mm512_loadu_pd(sp), _mm512_loadu_pd(sp + 8), _mm512_loadu_pd(sp + 16), sx, sy, sz);
      _mm512_storeu_pd(b.sx + size, _mm512_maskz_compress_pd(in, sx));
      _mm512_storeu_pd(b.sy + size, _mm512_maskz_compress_pd(in, sy));
      _mm512_storeu_pd(b.sz + size, _mm512_maskz_compress_pd(in, sz));
      const __m512d zero = _mm512_setzero_pd();
      _mm512_storeu_pd(sp, zero);
      _mm512_storeu_pd(sp + 8, zero);
      _mm512_storeu_pd(sp + 16, zero);
    }
    size += __builtin_popcount(static_cast<unsigned>(in));
    k += 8;
  }
  b.size = size;
  PUMPSIM_AVX512_LEAVE();
  return gather_portable(b, s, k, k_end);
}

PUMPSIM_AVX512_END
#endif

}  // namespace

PairGather pair_gather_function(bool portable) {
  return PUMPSIM_CHOOSE_VERSION(portable, &gather_avx512, &gather_portable);
}

KinematicGather kinematic_gather_function(bool portable) {
  return PUMPSIM_CHOOSE_VERSION(portable, &kinematic_gather_avx512, &kinematic_gather_portable);
}

const char* pair_gather_name() { return pair_gather_function() == &gather_portable ? "portable" : "avx512"; }

}  // namespace pumpsim::dem
