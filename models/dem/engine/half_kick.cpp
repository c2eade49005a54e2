// The two first half-kicks of engine/half_kick.hpp. This file is compiled with -ffp-contract=off
// (models/dem/CMakeLists.txt): each product and sum rounded alone in both, as the scalar code reads.
#include "models/dem/engine/half_kick.hpp"

#include "models/dem/engine/x86_variants.hpp"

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

// The second half-kick and the next step's first, for free spheres: F + m g (with gravity), then v += F (h / m)
// and omega += T (h / I) twice (each addition rounded as in the two kicks apart), the drift, the
// row and the skin check; F and T zeroed.
bool step_kick_portable(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt, const Vec3* gravity,
                        double limit2) {
  const double h = 0.5 * dt;
  bool moved = false;
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 f = gravity != nullptr ? a.force[i] + *gravity * a.mass[i] : a.force[i];
    const Vec3 dv = f * (h / a.mass[i]), dw = a.torque[i] * (h / a.inertia[i]);
    a.velocity[i] += dv;
    a.velocity[i] += dv;
    a.angular_velocity[i] += dw;
    a.angular_velocity[i] += dw;
    a.position[i] += a.velocity[i] * dt;
    if (a.rows != nullptr) a.rows[i] = {a.position[i].x, a.position[i].y, a.position[i].z, a.radius[i]};
    if (a.position_at_build != nullptr && norm2(a.position[i] - a.position_at_build[i]) > limit2) moved = true;
    a.force[i] = {};
    a.torque[i] = {};
  }
  return moved;
}

#if PUMPSIM_X86_VARIANTS
PUMPSIM_AVX512_BEGIN
// The 24 doubles at p (three vectors) plus d0 .. d2, kKicks times, each addition rounded alone;
// stored, and returned in p0 .. p2.
template <int kKicks>
PUMPSIM_AVX512 [[gnu::always_inline]] inline void add_repeatedly(double* p, __m512d d0, __m512d d1, __m512d d2,
                                                                 __m512d& p0, __m512d& p1, __m512d& p2) {
  p0 = _mm512_loadu_pd(p), p1 = _mm512_loadu_pd(p + 8), p2 = _mm512_loadu_pd(p + 16);
  for (int k = 0; k < kKicks; ++k) {
    p0 = _mm512_add_pd(p0, d0);
    p1 = _mm512_add_pd(p1, d1);
    p2 = _mm512_add_pd(p2, d2);
  }
  _mm512_storeu_pd(p, p0);
  _mm512_storeu_pd(p + 8, p1);
  _mm512_storeu_pd(p + 16, p2);
}

// omega += T (h / I), kKicks times, for spheres i .. i + 7 (half: h in every lane).
template <int kKicks = 1>
PUMPSIM_AVX512 [[gnu::always_inline]] inline void kick_rotation(const HalfKickArrays& a, std::size_t i, __m512d half) {
  __m512d f0, f1, f2;
  avx512::spread_xyz(_mm512_div_pd(half, _mm512_loadu_pd(a.inertia + i)), f0, f1, f2);
  const double* t = &a.torque[i].x;
  __m512d w0, w1, w2;
  add_repeatedly<kKicks>(&a.angular_velocity[i].x, _mm512_mul_pd(_mm512_loadu_pd(t), f0),
                         _mm512_mul_pd(_mm512_loadu_pd(t + 8), f1), _mm512_mul_pd(_mm512_loadu_pd(t + 16), f2), w0, w1,
                         w2);
}

// Spheres i .. i + 7, all free, their forces f0 .. f2 (24 doubles): v += F (h / m) and omega +=
// T (h / I), kKicks times; x += v dt; the rows (when given); returns whether one of them now lies
// beyond the skin check's limit.
template <int kKicks>
PUMPSIM_AVX512 [[gnu::always_inline]] inline bool kick_drift_group(const HalfKickArrays& a, std::size_t i, __m512d f0,
                                                                   __m512d f1, __m512d f2, __m512d half, __m512d step,
                                                                   __m512d limit) {
  // Rows 0-1 from the first vector, 2-3 and 4-5 across two, 6-7 from the third; r from the radii.
  const __m512i row01 = _mm512_setr_epi64(0, 1, 2, 8, 3, 4, 5, 9), row67 = _mm512_setr_epi64(2, 3, 4, 14, 5, 6, 7, 15);
  const __m512i row23 = _mm512_setr_epi64(6, 7, 8, 0, 9, 10, 11, 0), with_r23 = _mm512_setr_epi64(0, 1, 2, 10, 4, 5, 6, 11);
  const __m512i row45 = _mm512_setr_epi64(4, 5, 6, 0, 7, 8, 9, 0), with_r45 = _mm512_setr_epi64(0, 1, 2, 12, 4, 5, 6, 13);
  // Translation: v += F (h / m), x += v dt.
  __m512d fm0, fm1, fm2;
  avx512::spread_xyz(_mm512_div_pd(half, _mm512_loadu_pd(a.mass + i)), fm0, fm1, fm2);
  __m512d v0, v1, v2;
  add_repeatedly<kKicks>(&a.velocity[i].x, _mm512_mul_pd(f0, fm0), _mm512_mul_pd(f1, fm1), _mm512_mul_pd(f2, fm2), v0,
                         v1, v2);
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
  kick_rotation<kKicks>(a, i, half);
  if (a.position_at_build == nullptr) return false;
  const double* x0 = &a.position_at_build[i].x;
  const __m512d e0 = _mm512_sub_pd(p0, _mm512_loadu_pd(x0)), e1 = _mm512_sub_pd(p1, _mm512_loadu_pd(x0 + 8)),
                e2 = _mm512_sub_pd(p2, _mm512_loadu_pd(x0 + 16));
  __m512d dx, dy, dz;
  avx512::split_xyz(e0, e1, e2, dx, dy, dz);
  const __m512d n2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
  return _mm512_cmp_pd_mask(n2, limit, _CMP_GT_OQ) != 0;
}

// Whether spheres i .. i + 7 are all free (clump < 0).
PUMPSIM_AVX512 [[gnu::always_inline]] inline bool all_free(const HalfKickArrays& a, std::size_t i) {
  const __m256i clump = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a.clump + i));
  return _mm256_movemask_epi8(_mm256_cmpgt_epi32(_mm256_setzero_si256(), clump)) == -1;
}

// Eight spheres a time: their Vec3s are 24 doubles, three vectors; a per-sphere factor spread over
// its three components by a permutation; the eight squared displacements from the three vectors
// taken apart into x, y and z. A group with a clump's sphere goes sphere by sphere.
PUMPSIM_AVX512 bool kick_avx512(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt, double limit2) {
  const __m512d half = _mm512_set1_pd(0.5 * dt), step = _mm512_set1_pd(dt), limit = _mm512_set1_pd(limit2);
  bool moved = false;
  std::size_t i = begin;
  for (; i + 8 <= end; i += 8) {
    if (!all_free(a, i)) {
      PUMPSIM_AVX512_LEAVE();
      moved = kick_portable(a, i, i + 8, dt, limit2) || moved;
      continue;
    }
    const double* f = &a.force[i].x;
    if (kick_drift_group<1>(a, i, _mm512_loadu_pd(f), _mm512_loadu_pd(f + 8), _mm512_loadu_pd(f + 16), half, step, limit))
      moved = true;
  }
  PUMPSIM_AVX512_LEAVE();
  return kick_portable(a, i, end, dt, limit2) || moved;
}

// Eight free spheres a time as kick_avx512, F + m g first (with gravity), both kicks from it, F and T zeroed.
PUMPSIM_AVX512 bool step_kick_avx512(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt,
                                     const Vec3* gravity, double limit2) {
  const Vec3 g = gravity != nullptr ? *gravity : Vec3{};
  const __m512d half = _mm512_set1_pd(0.5 * dt), step = _mm512_set1_pd(dt), limit = _mm512_set1_pd(limit2);
  const __m512d g0 = _mm512_setr_pd(g.x, g.y, g.z, g.x, g.y, g.z, g.x, g.y),
                g1 = _mm512_setr_pd(g.z, g.x, g.y, g.z, g.x, g.y, g.z, g.x),
                g2 = _mm512_setr_pd(g.y, g.z, g.x, g.y, g.z, g.x, g.y, g.z);
  const __m512d zero = _mm512_setzero_pd();
  bool moved = false;
  std::size_t i = begin;
  for (; i + 8 <= end; i += 8) {
    double* f = &a.force[i].x;
    __m512d f0 = _mm512_loadu_pd(f), f1 = _mm512_loadu_pd(f + 8), f2 = _mm512_loadu_pd(f + 16);
    if (gravity != nullptr) {
      __m512d m0, m1, m2;
      avx512::spread_xyz(_mm512_loadu_pd(a.mass + i), m0, m1, m2);
      f0 = _mm512_add_pd(f0, _mm512_mul_pd(g0, m0));
      f1 = _mm512_add_pd(f1, _mm512_mul_pd(g1, m1));
      f2 = _mm512_add_pd(f2, _mm512_mul_pd(g2, m2));
    }
    if (kick_drift_group<2>(a, i, f0, f1, f2, half, step, limit)) moved = true;
    double* t = &a.torque[i].x;
    _mm512_storeu_pd(f, zero);
    _mm512_storeu_pd(f + 8, zero);
    _mm512_storeu_pd(f + 16, zero);
    _mm512_storeu_pd(t, zero);
    _mm512_storeu_pd(t + 8, zero);
    _mm512_storeu_pd(t + 16, zero);
  }
  PUMPSIM_AVX512_LEAVE();
  return step_kick_portable(a, i, end, dt, gravity, limit2) || moved;
}

PUMPSIM_AVX512 void second_kick_avx512(const HalfKickArrays& a, std::size_t begin, std::size_t end, double dt,
                                       const Vec3* gravity, bool kick) {
  const double h = 0.5 * dt;
  const __m512d half = _mm512_set1_pd(h);
  const Vec3 g = gravity != nullptr ? *gravity : Vec3{};
  const __m512d g0 = _mm512_setr_pd(g.x, g.y, g.z, g.x, g.y, g.z, g.x, g.y),
                g1 = _mm512_setr_pd(g.z, g.x, g.y, g.z, g.x, g.y, g.z, g.x),
                g2 = _mm512_setr_pd(g.y, g.z, g.x, g.y, g.z, g.x, g.y, g.z);
  std::size_t i = begin;
  for (; i + 8 <= end; i += 8) {
    if (kick && !all_free(a, i)) {
      PUMPSIM_AVX512_LEAVE();
      second_kick_portable(a, i, i + 8, dt, gravity, kick);
      continue;
    }
    const __m512d m = _mm512_loadu_pd(a.mass + i);
    double* f = &a.force[i].x;
    __m512d f0 = _mm512_loadu_pd(f), f1 = _mm512_loadu_pd(f + 8), f2 = _mm512_loadu_pd(f + 16);
    if (gravity != nullptr) {
      __m512d m0, m1, m2;
      avx512::spread_xyz(m, m0, m1, m2);
      f0 = _mm512_add_pd(f0, _mm512_mul_pd(g0, m0));
      f1 = _mm512_add_pd(f1, _mm512_mul_pd(g1, m1));
      f2 = _mm512_add_pd(f2, _mm512_mul_pd(g2, m2));
      _mm512_storeu_pd(f, f0);
      _mm512_storeu_pd(f + 8, f1);
      _mm512_storeu_pd(f + 16, f2);
    }
    if (!kick) continue;
    __m512d fm0, fm1, fm2;
    avx512::spread_xyz(_mm512_div_pd(half, m), fm0, fm1, fm2);
    double* v = &a.velocity[i].x;
    _mm512_storeu_pd(v, _mm512_add_pd(_mm512_loadu_pd(v), _mm512_mul_pd(f0, fm0)));
    _mm512_storeu_pd(v + 8, _mm512_add_pd(_mm512_loadu_pd(v + 8), _mm512_mul_pd(f1, fm1)));
    _mm512_storeu_pd(v + 16, _mm512_add_pd(_mm512_loadu_pd(v + 16), _mm512_mul_pd(f2, fm2)));
    kick_rotation(a, i, half);
  }
  PUMPSIM_AVX512_LEAVE();
  second_kick_portable(a, i, end, dt, gravity, kick);
}
PUMPSIM_AVX512_END
#endif

}  // namespace

SecondHalfKick second_half_kick_function(bool portable) {
  return PUMPSIM_CHOOSE_VERSION(portable, &second_kick_avx512, &second_kick_portable);
}

StepKick step_kick_function(bool portable) {
  return PUMPSIM_CHOOSE_VERSION(portable, &step_kick_avx512, &step_kick_portable);
}

FirstHalfKick first_half_kick_function(bool portable) {
  return PUMPSIM_CHOOSE_VERSION(portable, &kick_avx512, &kick_portable);
}

}  // namespace pumpsim::dem
