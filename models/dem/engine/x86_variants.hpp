// Where the engine runs code written for one x86-64 level: the batched laws compiled for several
// (GCC's target_clones, engine/contact_batch.cpp), and the AVX-512 versions of the pair and wall
// gathers and the half-kicks (engine/pair_gather.cpp, engine/wall_gather.cpp, engine/half_kick.cpp), each beside a portable version
// that gives the same results. Only with GCC on x86-64 outside sanitizer builds
// (PUMPSIM_X86_VARIANTS); elsewhere the portable code runs.
#pragma once
#include <cstdint>

#include "models/dem/engine/vec3.hpp"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define PUMPSIM_X86_VARIANTS 1
#include <immintrin.h>
#else
#define PUMPSIM_X86_VARIANTS 0
#endif

namespace pumpsim::dem {

// "x86-64-v4", "x86-64-v3" or "baseline": the best level this CPU runs (always "baseline" where
// PUMPSIM_X86_VARIANTS is 0).
const char* x86_level();
// Whether this CPU runs x86-64-v4 (AVX-512 F, BW, CD, DQ and VL), and this build has the code for it.
bool x86_64_v4();

}  // namespace pumpsim::dem

// The version of a function the engine runs: the AVX-512 one where this build and CPU have it and
// `portable` is false, else the portable one (which the AVX-512 one matches to the bit). The
// AVX-512 name is not read where PUMPSIM_X86_VARIANTS is 0 (the function is not compiled there).
#if PUMPSIM_X86_VARIANTS
#define PUMPSIM_CHOOSE_VERSION(portable, avx512_version, portable_version) \
  (!(portable) && ::pumpsim::dem::x86_64_v4() ? (avx512_version) : (portable_version))
#else
#define PUMPSIM_CHOOSE_VERSION(portable, avx512_version, portable_version) ((void)(portable), (portable_version))
#endif

namespace pumpsim::dem {

}  // namespace pumpsim::dem

#if PUMPSIM_X86_VARIANTS
// Around code that uses AVX-512 intrinsics: GCC 12's headers pass an undefined vector as the
// unused source of the masked builtins behind _mm512_insertf64x4, _mm512_unpack*_pd and
// _mm512_permutexvar_pd, which -Wmaybe-uninitialized then reports (GCC bug 105593, fixed in GCC
// 13); no value of it is used.
#define PUMPSIM_AVX512_BEGIN \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
#define PUMPSIM_AVX512_END _Pragma("GCC diagnostic pop")
#define PUMPSIM_AVX512 __attribute__((target("arch=x86-64-v4")))
// GCC emits no vzeroupper in a function with this target attribute (it does in target_clones'
// variants): one that leaves its upper vector halves dirty slows the baseline code after it, legacy
// SSE, by up to 3 x on this CPU (the lubricating layer's pass ran 3 x slower after the second
// half-kick). So every AVX-512 function here calls this before it calls or returns to other code.
#define PUMPSIM_AVX512_LEAVE() _mm256_zeroupper()

PUMPSIM_AVX512_BEGIN
namespace pumpsim::dem::avx512 {

// The Vec3s of eight spheres are 24 doubles, three vectors a, b, c: their x, y and z, eight each.
PUMPSIM_AVX512 [[gnu::always_inline]] inline void split_xyz(__m512d a, __m512d b, __m512d c, __m512d& x, __m512d& y,
                                                            __m512d& z) {
  const __m512i x01 = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0), x2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13);
  const __m512i y01 = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0), y2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14);
  const __m512i z01 = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0), z2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);
  x = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, x01, b), x2, c);
  y = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, y01, b), y2, c);
  z = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, z01, b), z2, c);
}

// One value per sphere of eight, spread over the three components of its Vec3 (the three vectors
// of the 24 doubles).
PUMPSIM_AVX512 [[gnu::always_inline]] inline void spread_xyz(__m512d v, __m512d& a, __m512d& b, __m512d& c) {
  a = _mm512_permutexvar_pd(_mm512_setr_epi64(0, 0, 0, 1, 1, 1, 2, 2), v);
  b = _mm512_permutexvar_pd(_mm512_setr_epi64(2, 3, 3, 3, 4, 4, 4, 5), v);
  c = _mm512_permutexvar_pd(_mm512_setr_epi64(5, 5, 6, 6, 6, 7, 7, 7), v);
}

// Eight rows of four doubles (a0..a7) as four vectors of eight: their first, second, third and
// fourth elements, in row order.
PUMPSIM_AVX512 [[gnu::always_inline]] inline void transpose_8x4(__m256d a0, __m256d a1, __m256d a2, __m256d a3, __m256d a4,
                                                                __m256d a5, __m256d a6, __m256d a7, __m512d& x, __m512d& y,
                                                                __m512d& z, __m512d& r) {
  const __m512d t0 = _mm512_insertf64x4(_mm512_zextpd256_pd512(a0), a4, 1);
  const __m512d t1 = _mm512_insertf64x4(_mm512_zextpd256_pd512(a1), a5, 1);
  const __m512d t2 = _mm512_insertf64x4(_mm512_zextpd256_pd512(a2), a6, 1);
  const __m512d t3 = _mm512_insertf64x4(_mm512_zextpd256_pd512(a3), a7, 1);
  const __m512d u0 = _mm512_unpacklo_pd(t0, t1);  // x0 x1 z0 z1 | x4 x5 z4 z5
  const __m512d u1 = _mm512_unpackhi_pd(t0, t1);  // y0 y1 r0 r1 | y4 y5 r4 r5
  const __m512d u2 = _mm512_unpacklo_pd(t2, t3);  // x2 x3 z2 z3 | x6 x7 z6 z7
  const __m512d u3 = _mm512_unpackhi_pd(t2, t3);
  const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), second = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  x = _mm512_permutex2var_pd(u0, first, u2);
  z = _mm512_permutex2var_pd(u0, second, u2);
  y = _mm512_permutex2var_pd(u1, first, u3);
  r = _mm512_permutex2var_pd(u1, second, u3);
}

// The Vec3s a[index[0..7]] as x, y and z vectors (each a masked load of its three doubles: none
// read past the Vec3).
PUMPSIM_AVX512 [[gnu::always_inline]] inline void transpose_vec3(const Vec3* a, const std::int32_t* index, __m512d& x,
                                                                 __m512d& y, __m512d& z) {
  const __mmask8 xyz = 0x7;
  __m512d unused;
  transpose_8x4(_mm256_maskz_loadu_pd(xyz, &a[index[0]].x), _mm256_maskz_loadu_pd(xyz, &a[index[1]].x),
                _mm256_maskz_loadu_pd(xyz, &a[index[2]].x), _mm256_maskz_loadu_pd(xyz, &a[index[3]].x),
                _mm256_maskz_loadu_pd(xyz, &a[index[4]].x), _mm256_maskz_loadu_pd(xyz, &a[index[5]].x),
                _mm256_maskz_loadu_pd(xyz, &a[index[6]].x), _mm256_maskz_loadu_pd(xyz, &a[index[7]].x), x, y, z,
                unused);
}

}  // namespace pumpsim::dem::avx512
PUMPSIM_AVX512_END
#endif
