// libFuzzer target: bytes as a mix table (load_mixes' schema, data/mixes.csv).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>

#include "bench/fuzz/fuzz_checks.hpp"
#include "src/io/tables.hpp"

using namespace pumpsim;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string name = "fuzz_mixes.csv";
  fuzz::check_loader(
      [&](std::string_view t) {
        const std::vector<Mix> mixes = load_mixes_from_text(t, name);
        std::set<std::string> ids;
        for (const Mix& m : mixes) {
          fuzz::require(!m.id.empty() && ids.insert(m.id).second, "mix ids are set and unique");
          fuzz::require(std::isfinite(m.kg_per_m3.total()) && m.kg_per_m3.total() >= 0,
                        "the mass per cubic metre is finite");
          fuzz::require(m.rheology.mu_Pas > 0 && m.rheology.mu_ll_Pas > 0, "viscosities > 0");
          fuzz::require(m.sand_rate >= 0 && m.sand_rate <= 1, "sand rate in [0, 1]");
          fuzz::require(!m.source.empty(), "a mix names its source");
        }
        return std::vector<int>(mixes.size(), 0);  // load_mixes keeps no line numbers
      },
      text, name);
  return 0;
}
