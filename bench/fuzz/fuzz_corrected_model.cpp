// libFuzzer target: bytes as a corrected-model file (the JSON `pumpsim diagnose` writes). Either the
// file is refused (InputError naming it, or UsageError for an unknown model or effect), or it gives
// a model whose prediction of the paper's B1 case is refused (InputError) or physically possible.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "bench/fuzz/fuzz_checks.hpp"
#include "models/analytical/register.hpp"
#include "src/core/case.hpp"
#include "src/core/errors.hpp"
#include "src/core/pressure_model.hpp"
#include "validation/diagnose/corrected_model.hpp"

using namespace pumpsim;

namespace {
ModelRegistry& registry() {
  static ModelRegistry r = [] {
    ModelRegistry m;
    register_analytical_models(m);
    return m;
  }();
  static bool resolver = [] {
    register_corrected_model_resolver(r);
    return true;
  }();
  (void)resolver;
  return r;
}

Case b1_case() {
  Case c;
  c.concrete.rheology = {28.0, 20.1, 12.2, 2.2};
  c.concrete.slump_m = 0.219;
  c.operating.flow_m3_s = 15.0 / 3600;
  PipeSection s;
  s.length_m = 50;
  s.diameter_m = 0.1;
  c.circuit.sections = {s};
  return c;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/pumpsim_fuzz_model_" + std::to_string(::getpid()) + ".json";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  std::unique_ptr<PressureModel> model;
  try {
    model = load_corrected_model(path, registry());
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics()) fuzz::require(d.file == path, "a refused model file is named", e.what());
    return 0;
  } catch (const UsageError&) {
    return 0;
  }
  try {
    const PressureBreakdown b = model->predict(b1_case());
    fuzz::require(impossible_result(b).empty(), "an accepted prediction is physically possible", impossible_result(b));
  } catch (const InputError&) {
  } catch (const UsageError&) {  // a base option the model refuses (a layer thickness of 0)
  }
  return 0;
}
