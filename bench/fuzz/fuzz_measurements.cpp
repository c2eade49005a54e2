// libFuzzer target: bytes as a measurement table (load_measurements, data/pumping_test.csv).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "bench/fuzz/fuzz_checks.hpp"
#include "src/io/tables.hpp"

using namespace pumpsim;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string name = "fuzz_measurements.csv";
  fuzz::check_loader(
      [&](std::string_view t) {
        std::vector<int> lines;
        for (const MeasuredCase& m : load_measurements_from_text(t, name)) {
          fuzz::require(m.file == name, "a row remembers its file");
          fuzz::require(std::isfinite(m.diameter_m) && m.diameter_m > 0, "diameter > 0");
          fuzz::require(std::isfinite(m.flow_m3_s) && m.flow_m3_s > 0, "flow > 0");
          fuzz::require(m.measured_Pa_per_m > 0, "measured loss > 0");
          fuzz::require(m.rheology.mu_Pas > 0 && m.rheology.mu_ll_Pas > 0,
                        "viscosities > 0");
          fuzz::require(m.section != MeasuredSection::Bend || m.bend_radius_m.has_value(),
                        "a bend row has a radius");
          const Case c = m.to_case();
          fuzz::require(c.circuit.sections.size() == 1 &&
                            std::abs(c.circuit.total_length_m() - 1.0) < 1e-12,
                        "a measured row is one metre of pipe");
          fuzz::require(std::isfinite(m.mean_velocity_m_s()), "finite mean velocity");
          lines.push_back(m.line);
        }
        return lines;
      },
      text, name);
  return 0;
}
