// Every contact law of the engine, one row each (LAMMPS's gran_sub_mod_register, LIGGGHTS's
// per-law macro). From these rows come the law enums, the keywords and their parsing, describe(),
// --help's list, the combinations the kernel is compiled for (select_kernel in
// engine/force_kernel.cpp, the batch functions of engine/contact_batch.cpp) and whether a law keeps a
// spring per contact or runs in the vectorised batch.
//
// A row: X(Enumerator, code, keyword, spring, batched, summary)
//   code     the enum's value, which state files store: never change or reuse one
//   spring   1 when the law keeps a history per contact (the engine stores and rotates it)
//   batched  1 when the law runs in the vectorised batch (engine/contact_batch.hpp); a combination
//            with a law that does not runs in the scalar loops
//   summary  the equation and its source (--help, docs)
// Adding a law: its formulas in its own header beside this one (normal.hpp, rolling.hpp, ...), its
// row here, and its branch in compose_contact (contact_kernel.hpp), which calls those formulas.
// A combination that cannot be run is refused in laws_compatible() below.
#pragma once
#include <cstddef>
#include <type_traits>
#include <utility>

namespace pumpsim::dem {

#define PUMPSIM_NORMAL_LAWS(X)                                                                     \
  X(Hertz, 0, "hertz", 0, 1, "F = 4/3 E* sqrt(R*) delta^1.5 (Hertz; Johnson 1985 eq. 4.23)")       \
  X(Jkr, 1, "jkr", 0, 1,                                                                           \
    "F = 4E*a^3/(3R*) - 4 sqrt(pi gamma E*) a^1.5, delta = a^2/R* - sqrt(4 pi gamma a/E*), down to " \
    "delta_c (EDEM's JKR)")

#define PUMPSIM_DAMPING_LAWS(X)                                                                               \
  X(Viscous, 1, "viscous", 0, 1, "F_d = -2 sqrt(5/6) beta sqrt(S m*) v, beta = ln e/sqrt(ln^2 e + pi^2) (EDEM)") \
  X(None, 0, "none", 0, 1, "no damping")

#define PUMPSIM_TANGENTIAL_LAWS(X)                                                                      \
  X(MindlinHistory, 1, "mindlin", 1, 1, "S_t = 8 G* a spring with history, Coulomb limit mu N (Mindlin 1949)") \
  X(None, 0, "none", 0, 1, "frictionless")

#define PUMPSIM_ROLLING_LAWS(X)                                                                        \
  X(Cdt, 1, "cdt", 0, 1, "M = -mu_r R_r N w/|w| (constant directional torque; Ai et al. 2011 A)")     \
  X(Epsd, 2, "epsd", 1, 0,                                                                             \
    "elastic-plastic spring, k_r = 2.25 S_n mu_r^2 R_r^2, |M| <= mu_r R_r N (Ai 2011 C)")               \
  X(None, 0, "none", 0, 1, "no rolling resistance")

#define PUMPSIM_COHESION_LAWS(X)                                                       \
  X(Sjkr, 1, "sjkr", 0, 1, "F = k A, A the intersection-circle area (LIGGGHTS sjkr)") \
  X(None, 0, "none", 0, 1, "no added cohesion")

// The kinds, in the order of ContactModel's fields and of the kernel's template arguments:
// X(enum type, ContactModel field, rows)
#define PUMPSIM_LAW_KINDS(X)                          \
  X(NormalLaw, normal, PUMPSIM_NORMAL_LAWS)           \
  X(DampingLaw, damping, PUMPSIM_DAMPING_LAWS)        \
  X(TangentialLaw, tangential, PUMPSIM_TANGENTIAL_LAWS) \
  X(RollingLaw, rolling, PUMPSIM_ROLLING_LAWS)        \
  X(CohesionLaw, cohesion, PUMPSIM_COHESION_LAWS)

// The enums.
#define PUMPSIM_LAW_ENUMERATOR(E, code, keyword, spring, batched, summary) E = (code),
#define PUMPSIM_LAW_ENUM(Type, field, ROWS) enum class Type { ROWS(PUMPSIM_LAW_ENUMERATOR) };
PUMPSIM_LAW_KINDS(PUMPSIM_LAW_ENUM)
#undef PUMPSIM_LAW_ENUM
#undef PUMPSIM_LAW_ENUMERATOR

// The rows of a kind as arrays: LawRows<RollingLaw>::value[k], ::keyword[k], ...
template <class Law> struct LawRows;
#define PUMPSIM_LAW_VALUE(E, code, keyword, spring, batched, summary) Law::E,
#define PUMPSIM_LAW_KEYWORD(E, code, keyword, spring, batched, summary) keyword,
#define PUMPSIM_LAW_SPRING(E, code, keyword, spring, batched, summary) (spring) != 0,
#define PUMPSIM_LAW_BATCHED(E, code, keyword, spring, batched, summary) (batched) != 0,
#define PUMPSIM_LAW_SUMMARY(E, code, keyword, spring, batched, summary) summary,
#define PUMPSIM_LAW_ROWS(Type, field, ROWS)                                     \
  template <> struct LawRows<Type> {                                            \
    using Law = Type;                                                           \
    static constexpr const char* kind = #field;                                 \
    static constexpr Law value[] = {ROWS(PUMPSIM_LAW_VALUE)};                   \
    static constexpr const char* keyword[] = {ROWS(PUMPSIM_LAW_KEYWORD)};       \
    static constexpr bool spring[] = {ROWS(PUMPSIM_LAW_SPRING)};                \
    static constexpr bool batched[] = {ROWS(PUMPSIM_LAW_BATCHED)};              \
    static constexpr const char* summary[] = {ROWS(PUMPSIM_LAW_SUMMARY)};       \
    static constexpr std::size_t size = sizeof(value) / sizeof(value[0]);       \
  };
PUMPSIM_LAW_KINDS(PUMPSIM_LAW_ROWS)
#undef PUMPSIM_LAW_ROWS
#undef PUMPSIM_LAW_SUMMARY
#undef PUMPSIM_LAW_BATCHED
#undef PUMPSIM_LAW_SPRING
#undef PUMPSIM_LAW_KEYWORD
#undef PUMPSIM_LAW_VALUE

// The row of a law (its index in LawRows<Law>).
template <class Law> constexpr std::size_t law_row(Law law) {
  for (std::size_t k = 0; k < LawRows<Law>::size; ++k)
    if (LawRows<Law>::value[k] == law) return k;
  return LawRows<Law>::size;
}
template <class Law> constexpr const char* law_keyword(Law law) { return LawRows<Law>::keyword[law_row(law)]; }
template <class Law> constexpr bool law_keeps_spring(Law law) { return LawRows<Law>::spring[law_row(law)]; }
template <class Law> constexpr bool law_batched(Law law) { return LawRows<Law>::batched[law_row(law)]; }

// Combinations that cannot be run: JKR carries its own adhesion, so no sjkr cohesion on top.
constexpr bool laws_compatible(NormalLaw normal, CohesionLaw cohesion) {
  return !(normal == NormalLaw::Jkr && cohesion == CohesionLaw::Sjkr);
}

// Calls f(std::integral_constant<Law, law>{}) for the row whose value is `law` (the run-time law
// made a compile-time one); returns what f returns, or a value-initialised result for no row.
template <class Law, class F, std::size_t... K>
auto with_law_rows(Law law, const F& f, std::index_sequence<K...>) {
  using Result = decltype(f(std::integral_constant<Law, LawRows<Law>::value[0]>{}));
  Result out{};
  ((law == LawRows<Law>::value[K] ? (void)(out = f(std::integral_constant<Law, LawRows<Law>::value[K]>{})) : (void)0),
   ...);
  return out;
}
template <class Law, class F> auto with_law(Law law, const F& f) {
  return with_law_rows(law, f, std::make_index_sequence<LawRows<Law>::size>{});
}

}  // namespace pumpsim::dem
