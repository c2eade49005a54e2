// The two first half-kicks of engine/half_kick.hpp. This file is compiled with -ffp-contract=off
// (models/dem/CMakeLists.txt): each product and sum rounded alone in both, as the scalar code reads.
#include "models/dem/engine/half_kick.hpp"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#include <immintrin.h>
#define PUMPSIM_HALF_KICK_AVX512 1
#else
#define PUMPSIM_HALF_KICK_AVX512 0
#endif

namespace pumpsim::dem {

namespace {

// Sphere by sphere.
bool kick_portable(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt, double limit2) {
  const double h = 0.5 * dt;
  bool moved = false;
  for (std::size_t i = begin; i < end; ++i) {
    if (a.clump[i] >= 0) continue;
    a.velocity[i] += a.force[i] * (h / a.mass[i]);
    a.angular_velocity[i] += a.torque[i] * (h / a.inertia[i]);
    a.position[i] += a.velocity[i] * dt;
    if (a.rows != nullptr) a.rows[i] = {a.position[i].x, a.position[i].y, a.position[i].z, a.radius[i]};
    if (a.position_at_build != nullptr && norm2(a.position[i] - a.position_at_build[i]) > limit2) moved = true;
  }
  return moved;
}

void second_kick_portable(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt, const Vec3* gravity,
                          bool kick) {
  const double h = 0.5 * dt;
  for (std::size_t i = begin; i < end; ++i) {
    if (gravity != nullptr) a.force[i] += *gravity * a.mass[i];
    if (kick && a.clump[i] < 0) {
      a.velocity[i] += a.force[i] * (h / a.mass[i]);
      a.angular_velocity[i] += a.torque[i] * (h / a.inertia[i]);
    }
  }
}

#if PUMPSIM_HALF_KICK_AVX512
// GCC 12's AVX-512 headers pass an undefined vector as the unused source of the masked builtin
// behind _mm512_permutexvar_pd, which -Wmaybe-uninitialized then reports (GCC bug 105593, fixed in
// GCC 13): no value of it is used.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Eight spheres a time: their Vec3s are 24 doubles, three vectors; a per-sphere factor spread over
// its three components by a permutation; the eight squared displacements from the three vectors
// taken apart into x, y and z. A group with a clump's sphere goes sphere by sphere.
__attribute__((target("arch=x86-64-v4"))) bool kick_avx512(const HalfKickArrays& a, std::size_t begin, std::size_t end,
                                                           double dt, double limit2) {
  const double h = 0.5 * dt;
  const __m512d half = _mm512_set1_pd(h), step = _mm512_set1_pd(dt), limit = _mm512_set1_pd(limit2);
  const __m512i spread0 = _mm512_setr_epi64(0, 0, 0, 1, 1, 1, 2, 2), spread1 = _mm512_setr_epi64(2, 3, 3, 3, 4, 4, 4, 5),
                spread2 = _mm512_setr_epi64(5, 5, 6, 6, 6, 7, 7, 7);
  const __m512i x01 = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0), x2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13);
  const __m512i y01 = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0), y2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14);
  const __m512i z01 = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0), z2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);
  // Rows 0-1 from the first vector, 2-3 and 4-5 across two, 6-7 from the third; r from the radii.
  const __m512i row01 = _mm512_setr_epi64(0, 1, 2, 8, 3, 4, 5, 9), row67 = _mm512_setr_epi64(2, 3, 4, 14, 5, 6, 7, 15);
  const __m512i row23 = _mm512_setr_epi64(6, 7, 8, 0, 9, 10, 11, 0), with_r23 = _mm512_setr_epi64(0, 1, 2, 10, 4, 5, 6, 11);
  const __m512i row45 = _mm512_setr_epi64(4, 5, 6, 0, 7, 8, 9, 0), with_r45 = _mm512_setr_epi64(0, 1, 2, 12, 4, 5, 6, 13);
  bool moved = false;
  std::size_t i = begin;
  for (; i + 8 <= end; i += 8) {
    const __m256i clump = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a.clump + i));
    if (_mm256_movemask_epi8(_mm256_cmpgt_epi32(_mm256_setzero_si256(), clump)) != -1) {  // not all < 0
      moved = kick_portable(a, i, i + 8, dt, limit2) || moved;
      continue;
    }
    // Translation: v += F (h / m), x += v dt.
    const __m512d fm = _mm512_div_pd(half, _mm512_loadu_pd(a.mass + i));
    const __m512d fm0 = _mm512_permutexvar_pd(spread0, fm), fm1 = _mm512_permutexvar_pd(spread1, fm),
                  fm2 = _mm512_permutexvar_pd(spread2, fm);
    double* v = &a.velocity[i].x;
    const double* f = &a.force[i].x;
    const __m512d v0 = _mm512_add_pd(_mm512_loadu_pd(v), _mm512_mul_pd(_mm512_loadu_pd(f), fm0));
    const __m512d v1 = _mm512_add_pd(_mm512_loadu_pd(v + 8), _mm512_mul_pd(_mm512_loadu_pd(f + 8), fm1));
    const __m512d v2 = _mm512_add_pd(_mm512_loadu_pd(v + 16), _mm512_mul_pd(_mm512_loadu_pd(f + 16), fm2));
    _mm512_storeu_pd(v, v0);
    _mm512_storeu_pd(v + 8, v1);
    _mm512_storeu_pd(v + 16, v2);
    double* x = &a.position[i].x;
    const __m512d p0 = _mm512_add_pd(_mm512_loadu_pd(x), _mm512_mul_pd(v0, step));
    const __m512d p1 = _mm512_add_pd(_mm512_loadu_pd(x + 8), _mm512_mul_pd(v1, step));
    const __m512d p2 = _mm512_add_pd(_mm512_loadu_pd(x + 16), _mm512_mul_pd(v2, step));
    _mm512_storeu_pd(x, p0);
    _mm512_storeu_pd(x + 8, p1);
    _mm512_storeu_pd(x + 16, p2);
    if (a.rows != nullptr) {  // eight rows (x, y, z, r), two a vector
      const __m512d r = _mm512_loadu_pd(a.radius + i);
      double* row = &a.rows[i].x;
      _mm512_storeu_pd(row, _mm512_permutex2var_pd(p0, row01, r));
      _mm512_storeu_pd(row + 8, _mm512_permutex2var_pd(_mm512_permutex2var_pd(p0, row23, p1), with_r23, r));
      _mm512_storeu_pd(row + 16, _mm512_permutex2var_pd(_mm512_permutex2var_pd(p1, row45, p2), with_r45, r));
      _mm512_storeu_pd(row + 24, _mm512_permutex2var_pd(p2, row67, r));
    }
    // Rotation: omega += T (h / I).
    const __m512d fi = _mm512_div_pd(half, _mm512_loadu_pd(a.inertia + i));
    double* w = &a.angular_velocity[i].x;
    const double* t = &a.torque[i].x;
    _mm512_storeu_pd(w, _mm512_add_pd(_mm512_loadu_pd(w), _mm512_mul_pd(_mm512_loadu_pd(t), _mm512_permutexvar_pd(spread0, fi))));
    _mm512_storeu_pd(w + 8, _mm512_add_pd(_mm512_loadu_pd(w + 8),
                                          _mm512_mul_pd(_mm512_loadu_pd(t + 8), _mm512_permutexvar_pd(spread1, fi))));
    _mm512_storeu_pd(w + 16, _mm512_add_pd(_mm512_loadu_pd(w + 16),
                                           _mm512_mul_pd(_mm512_loadu_pd(t + 16), _mm512_permutexvar_pd(spread2, fi))));
    if (a.position_at_build != nullptr) {
      const double* x0 = &a.position_at_build[i].x;
      const __m512d d0 = _mm512_sub_pd(p0, _mm512_loadu_pd(x0)), d1 = _mm512_sub_pd(p1, _mm512_loadu_pd(x0 + 8)),
                    d2 = _mm512_sub_pd(p2, _mm512_loadu_pd(x0 + 16));
      const __m512d dx = _mm512_permutex2var_pd(_mm512_permutex2var_pd(d0, x01, d1), x2, d2);
      const __m512d dy = _mm512_permutex2var_pd(_mm512_permutex2var_pd(d0, y01, d1), y2, d2);
      const __m512d dz = _mm512_permutex2var_pd(_mm512_permutex2var_pd(d0, z01, d1), z2, d2);
      const __m512d n2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
      if (_mm512_cmp_pd_mask(n2, limit, _CMP_GT_OQ) != 0) moved = true;
    }
  }
  return kick_portable(a, i, end, dt, limit2) || moved;
}

__attribute__((target("arch=x86-64-v4"))) void second_kick_avx512(const HalfKickArrays& a, std::size_t begin,
                                                                   std::size_t end, double dt, const Vec3* gravity,
                                                                   bool kick) {
  const double h = 0.5 * dt;
  const __m512d half = _mm512_set1_pd(h);
  const __m512i spread0 = _mm512_setr_epi64(0, 0, 0, 1, 1, 1, 2, 2), spread1 = _mm512_setr_epi64(2, 3, 3, 3, 4, 4, 4, 5),
                spread2 = _mm512_setr_epi64(5, 5, 6, 6, 6, 7, 7, 7);
  const Vec3 g = gravity != nullptr ? *gravity : Vec3{};
  const __m512d g0 = _mm512_setr_pd(g.x, g.y, g.z, g.x, g.y, g.z, g.x, g.y),
                g1 = _mm512_setr_pd(g.z, g.x, g.y, g.z, g.x, g.y, g.z, g.x),
                g2 = _mm512_setr_pd(g.y, g.z, g.x, g.y, g.z, g.x, g.y, g.z);
  std::size_t i = begin;
  for (; i + 8 <= end; i += 8) {
    const __m256i clump = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a.clump + i));
    if (kick && _mm256_movemask_epi8(_mm256_cmpgt_epi32(_mm256_setzero_si256(), clump)) != -1) {
      second_kick_portable(a, i, i + 8, dt, gravity, kick);
      continue;
    }
    const __m512d m = _mm512_loadu_pd(a.mass + i);
    double* f = &a.force[i].x;
    __m512d f0 = _mm512_loadu_pd(f), f1 = _mm512_loadu_pd(f + 8), f2 = _mm512_loadu_pd(f + 16);
    if (gravity != nullptr) {
      f0 = _mm512_add_pd(f0, _mm512_mul_pd(g0, _mm512_permutexvar_pd(spread0, m)));
      f1 = _mm512_add_pd(f1, _mm512_mul_pd(g1, _mm512_permutexvar_pd(spread1, m)));
      f2 = _mm512_add_pd(f2, _mm512_mul_pd(g2, _mm512_permutexvar_pd(spread2, m)));
      _mm512_storeu_pd(f, f0);
      _mm512_storeu_pd(f + 8, f1);
      _mm512_storeu_pd(f + 16, f2);
    }
    if (!kick) continue;
    const __m512d fm = _mm512_div_pd(half, m);
    double* v = &a.velocity[i].x;
    _mm512_storeu_pd(v, _mm512_add_pd(_mm512_loadu_pd(v), _mm512_mul_pd(f0, _mm512_permutexvar_pd(spread0, fm))));
    _mm512_storeu_pd(v + 8, _mm512_add_pd(_mm512_loadu_pd(v + 8), _mm512_mul_pd(f1, _mm512_permutexvar_pd(spread1, fm))));
    _mm512_storeu_pd(v + 16, _mm512_add_pd(_mm512_loadu_pd(v + 16), _mm512_mul_pd(f2, _mm512_permutexvar_pd(spread2, fm))));
    const __m512d fi = _mm512_div_pd(half, _mm512_loadu_pd(a.inertia + i));
    double* w = &a.angular_velocity[i].x;
    const double* t = &a.torque[i].x;
    _mm512_storeu_pd(w, _mm512_add_pd(_mm512_loadu_pd(w), _mm512_mul_pd(_mm512_loadu_pd(t), _mm512_permutexvar_pd(spread0, fi))));
    _mm512_storeu_pd(w + 8, _mm512_add_pd(_mm512_loadu_pd(w + 8),
                                          _mm512_mul_pd(_mm512_loadu_pd(t + 8), _mm512_permutexvar_pd(spread1, fi))));
    _mm512_storeu_pd(w + 16, _mm512_add_pd(_mm512_loadu_pd(w + 16),
                                           _mm512_mul_pd(_mm512_loadu_pd(t + 16), _mm512_permutexvar_pd(spread2, fi))));
  }
  second_kick_portable(a, i, end, dt, gravity, kick);
}
#pragma GCC diagnostic pop

bool avx512_available() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("x86-64-v4");
}
#endif

}  // namespace

SecondHalfKick second_half_kick_function(bool portable) {
#if PUMPSIM_HALF_KICK_AVX512
  if (!portable && avx512_available()) return &second_kick_avx512;
#endif
  (void)portable;
  return &second_kick_portable;
}

FirstHalfKick first_half_kick_function(bool portable) {
#if PUMPSIM_HALF_KICK_AVX512
  if (!portable && avx512_available()) return &kick_avx512;
#endif
  (void)portable;
  return &kick_portable;
}

}  // namespace pumpsim::dem
