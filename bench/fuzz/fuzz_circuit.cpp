// libFuzzer target: bytes as a circuit table (load_circuit's schema, data/circuits/*.csv).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "bench/fuzz/fuzz_checks.hpp"
#include "src/io/tables.hpp"

using namespace pumpsim;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string name = "fuzz_circuit.csv";
  fuzz::check_loader(
      [&](std::string_view t) {
        const Circuit c = load_circuit_from_text(t, name);
        fuzz::require(!c.sections.empty(), "a circuit has sections");
        for (const PipeSection& s : c.sections) {
          fuzz::require(s.length_m > 0 && s.diameter_m > 0, "length and diameter > 0");
          fuzz::require(std::abs(s.rise_m) <= s.length_m * (1 + 1e-9) + 1e-12,
                        "a section rises no more than its length");
          fuzz::require(!s.label.empty(), "a section has a label");
          if (s.is_bend())
            fuzz::require(s.bend_angle_rad > 0 && s.bend_radius_m >= s.radius_m(),
                          "a bend has an angle and a radius no smaller than the pipe's");
        }
        fuzz::require(std::isfinite(c.total_length_m()) && std::isfinite(c.total_rise_m()),
                      "finite totals");
        return std::vector<int>(c.sections.size(), 0);  // a Circuit keeps no line numbers
      },
      text, name);
  return 0;
}
