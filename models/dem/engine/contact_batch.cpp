// The batched pair and wall laws, one function per combination of batched, compatible laws
// (law_table.hpp: 24 today), each compiled three times (AVX-512, AVX2 + FMA, the x86-64 baseline)
// and chosen by the loader for the CPU it runs on. FMA contracts a x b + c into one rounding, so
// the last bits of a run depend on the variant (identical for a given CPU, thread count and seed).
#include "models/dem/engine/contact_batch.hpp"

#include "models/dem/engine/x86_variants.hpp"

namespace pumpsim::dem {

#if PUMPSIM_X86_VARIANTS
#define PUMPSIM_CPU_VARIANTS __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define PUMPSIM_CPU_VARIANTS
#endif

namespace {

template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C>
PUMPSIM_CPU_VARIANTS void batch_contacts(ContactBatch& b, const ContactSources& s, const PairParameterColumns& p, double dt) {
  contact_batch_forces<N, D, T, R, C>(b, s, p, dt);
}

template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C>
PUMPSIM_CPU_VARIANTS void batch_walls(WallBatch& b, const Vec3* s, const PairParameterColumns& p, double dt) {
  wall_batch_forces<N, D, T, R, C>(b, s, p, dt);
}

// Whether the combination (integral_constants, as with_laws passes them) has batch functions.
template <class N, class D, class T, class R, class C> constexpr bool has_batch() {
  return laws_batched(N::value, D::value, T::value, R::value, C::value) && laws_compatible(N::value, C::value);
}

}  // namespace

ContactBatchFunction contact_batch_function(const ContactModel& m) {
  return with_laws(m, [](auto n, auto d, auto t, auto r, auto c) -> ContactBatchFunction {
    using N = decltype(n); using D = decltype(d); using T = decltype(t); using R = decltype(r); using C = decltype(c);
    if constexpr (has_batch<N, D, T, R, C>()) return &batch_contacts<N::value, D::value, T::value, R::value, C::value>;
    else return nullptr;
  });
}

WallBatchFunction wall_batch_function(const ContactModel& m) {
  return with_laws(m, [](auto n, auto d, auto t, auto r, auto c) -> WallBatchFunction {
    using N = decltype(n); using D = decltype(d); using T = decltype(t); using R = decltype(r); using C = decltype(c);
    if constexpr (has_batch<N, D, T, R, C>()) return &batch_walls<N::value, D::value, T::value, R::value, C::value>;
    else return nullptr;
  });
}

}  // namespace pumpsim::dem
