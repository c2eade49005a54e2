#include "models/dem/engine/x86_variants.hpp"

namespace pumpsim::dem {

const char* x86_level() {
#if PUMPSIM_X86_VARIANTS
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return "x86-64-v4";
  if (__builtin_cpu_supports("x86-64-v3")) return "x86-64-v3";
#endif
  return "baseline";
}

bool x86_64_v4() {
#if PUMPSIM_X86_VARIANTS
  __builtin_cpu_init();
  return __builtin_cpu_supports("x86-64-v4");
#else
  return false;
#endif
}

}  // namespace pumpsim::dem
