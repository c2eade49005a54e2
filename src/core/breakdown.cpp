#include "src/core/breakdown.hpp"

#include <cmath>
#include <fmt/format.h>

namespace pumpsim {

void PressureBreakdown::finalize() {
  total_pressure_Pa = 0.0;
  for (auto& s : sections) {
    s.pressure_Pa = s.friction_Pa + s.bend_Pa + s.fitting_Pa + s.lift_Pa;
    s.pressure_loss_Pa_per_m = s.length_m > 0 ? s.pressure_Pa / s.length_m : 0.0;
    total_pressure_Pa += s.pressure_Pa;
  }
}

std::string impossible_result(const PressureBreakdown& b) {
  if (!std::isfinite(b.total_pressure_Pa)) return fmt::format("total pressure {} Pa is not a finite number", b.total_pressure_Pa);
  for (std::size_t i = 0; i < b.sections.size(); ++i) {
    const auto& s = b.sections[i];
    const std::string where = fmt::format("section {}{}", i + 1, s.label.empty() ? "" : " (" + s.label + ")");
    for (const auto& [name, v] : {std::pair<const char*, double>{"friction", s.friction_Pa}, {"bend loss", s.bend_Pa},
                                  {"fitting loss", s.fitting_Pa}, {"lift", s.lift_Pa}, {"pressure", s.pressure_Pa}})
      if (!std::isfinite(v)) return fmt::format("{}: {} {} Pa is not a finite number", where, name, v);
    if (s.friction_Pa < 0)
      return fmt::format("{}: wall friction {:.6g} Pa is negative (friction cannot push the concrete)", where, s.friction_Pa);
    if (s.bend_Pa < 0) return fmt::format("{}: bend loss {:.6g} Pa is negative", where, s.bend_Pa);
    if (s.fitting_Pa < 0) return fmt::format("{}: fitting loss {:.6g} Pa is negative", where, s.fitting_Pa);
  }
  return {};
}

}  // namespace pumpsim
