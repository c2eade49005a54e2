// The batched pair and wall laws, one function per combination of laws (24: jkr with sjkr is refused), each compiled three times
// (AVX-512, AVX2 + FMA, the x86-64 baseline) and chosen by the loader for the CPU it runs on.
// FMA contracts a x b + c into one rounding, so the last bits of a run depend on the variant
// (identical for a given CPU, thread count and seed, as before).
#include "models/dem/engine/pair_batch.hpp"

namespace pumpsim::dem {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define PUMPSIM_CPU_VARIANTS __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define PUMPSIM_HAS_VARIANTS 1
#else
#define PUMPSIM_CPU_VARIANTS
#define PUMPSIM_HAS_VARIANTS 0
#endif

namespace {

#define PUMPSIM_BATCH(NAME, N, D, T, R, C)                                                               \
  PUMPSIM_CPU_VARIANTS void NAME(PairBatch& b, const PairSources& s, const PairParameterColumns& p, double dt) { \
    pair_batch_forces<NormalLaw::N, DampingLaw::D, TangentialLaw::T, RollingLaw::R, CohesionLaw::C>(b, s, p, dt); \
  }                                                                                                      \
  PUMPSIM_CPU_VARIANTS void wall_##NAME(WallBatch& b, const Vec3* s, const PairParameterColumns& p, double dt) { \
    wall_batch_forces<NormalLaw::N, DampingLaw::D, TangentialLaw::T, RollingLaw::R, CohesionLaw::C>(b, s, p, dt); \
  }
PUMPSIM_BATCH(batch_h0000, Hertz, None, None, None, None)
PUMPSIM_BATCH(batch_h000s, Hertz, None, None, None, Sjkr)
PUMPSIM_BATCH(batch_h00c0, Hertz, None, None, Cdt, None)
PUMPSIM_BATCH(batch_h00cs, Hertz, None, None, Cdt, Sjkr)
PUMPSIM_BATCH(batch_h0m00, Hertz, None, MindlinHistory, None, None)
PUMPSIM_BATCH(batch_h0m0s, Hertz, None, MindlinHistory, None, Sjkr)
PUMPSIM_BATCH(batch_h0mc0, Hertz, None, MindlinHistory, Cdt, None)
PUMPSIM_BATCH(batch_h0mcs, Hertz, None, MindlinHistory, Cdt, Sjkr)
PUMPSIM_BATCH(batch_hv000, Hertz, Viscous, None, None, None)
PUMPSIM_BATCH(batch_hv00s, Hertz, Viscous, None, None, Sjkr)
PUMPSIM_BATCH(batch_hv0c0, Hertz, Viscous, None, Cdt, None)
PUMPSIM_BATCH(batch_hv0cs, Hertz, Viscous, None, Cdt, Sjkr)
PUMPSIM_BATCH(batch_hvm00, Hertz, Viscous, MindlinHistory, None, None)
PUMPSIM_BATCH(batch_hvm0s, Hertz, Viscous, MindlinHistory, None, Sjkr)
PUMPSIM_BATCH(batch_hvmc0, Hertz, Viscous, MindlinHistory, Cdt, None)
PUMPSIM_BATCH(batch_hvmcs, Hertz, Viscous, MindlinHistory, Cdt, Sjkr)
PUMPSIM_BATCH(batch_j0000, Jkr, None, None, None, None)
PUMPSIM_BATCH(batch_j00c0, Jkr, None, None, Cdt, None)
PUMPSIM_BATCH(batch_j0m00, Jkr, None, MindlinHistory, None, None)
PUMPSIM_BATCH(batch_j0mc0, Jkr, None, MindlinHistory, Cdt, None)
PUMPSIM_BATCH(batch_jv000, Jkr, Viscous, None, None, None)
PUMPSIM_BATCH(batch_jv0c0, Jkr, Viscous, None, Cdt, None)
PUMPSIM_BATCH(batch_jvm00, Jkr, Viscous, MindlinHistory, None, None)
PUMPSIM_BATCH(batch_jvmc0, Jkr, Viscous, MindlinHistory, Cdt, None)
#undef PUMPSIM_BATCH

// Index: normal (jkr 16), damping (viscous 8), tangential (mindlin 4), rolling (cdt 2), cohesion
// (sjkr 1); jkr with sjkr is refused by the registry (nullptr).
int law_index(const ContactModel& m) {
  return (m.normal == NormalLaw::Jkr ? 16 : 0) + (m.damping == DampingLaw::Viscous ? 8 : 0) +
         (m.tangential == TangentialLaw::MindlinHistory ? 4 : 0) + (m.rolling == RollingLaw::Cdt ? 2 : 0) +
         (m.cohesion == CohesionLaw::Sjkr ? 1 : 0);
}

// The functions of a law combination, by law_index (nullptr: refused).
struct BatchFunctions {
  PairBatchFunction pairs;
  WallBatchFunction walls;
};
#define PUMPSIM_ENTRY(NAME) BatchFunctions{NAME, wall_##NAME}
constexpr BatchFunctions kNone{nullptr, nullptr};
constexpr BatchFunctions kBatchTable[32] = {
    PUMPSIM_ENTRY(batch_h0000), PUMPSIM_ENTRY(batch_h000s), PUMPSIM_ENTRY(batch_h00c0), PUMPSIM_ENTRY(batch_h00cs),
    PUMPSIM_ENTRY(batch_h0m00), PUMPSIM_ENTRY(batch_h0m0s), PUMPSIM_ENTRY(batch_h0mc0), PUMPSIM_ENTRY(batch_h0mcs),
    PUMPSIM_ENTRY(batch_hv000), PUMPSIM_ENTRY(batch_hv00s), PUMPSIM_ENTRY(batch_hv0c0), PUMPSIM_ENTRY(batch_hv0cs),
    PUMPSIM_ENTRY(batch_hvm00), PUMPSIM_ENTRY(batch_hvm0s), PUMPSIM_ENTRY(batch_hvmc0), PUMPSIM_ENTRY(batch_hvmcs),
    PUMPSIM_ENTRY(batch_j0000), kNone, PUMPSIM_ENTRY(batch_j00c0), kNone,
    PUMPSIM_ENTRY(batch_j0m00), kNone, PUMPSIM_ENTRY(batch_j0mc0), kNone,
    PUMPSIM_ENTRY(batch_jv000), kNone, PUMPSIM_ENTRY(batch_jv0c0), kNone,
    PUMPSIM_ENTRY(batch_jvm00), kNone, PUMPSIM_ENTRY(batch_jvmc0), kNone,
};
#undef PUMPSIM_ENTRY
}  // namespace

PairBatchFunction pair_batch_function(const ContactModel& m) {
  return batched_laws(m) ? kBatchTable[law_index(m)].pairs : nullptr;
}

WallBatchFunction wall_batch_function(const ContactModel& m) {
  return batched_laws(m) ? kBatchTable[law_index(m)].walls : nullptr;
}

const char* pair_batch_instruction_set() {
#if PUMPSIM_HAS_VARIANTS
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return "x86-64-v4";
  if (__builtin_cpu_supports("x86-64-v3")) return "x86-64-v3";
#endif
  return "baseline";
}

}  // namespace pumpsim::dem
