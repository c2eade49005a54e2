#include "src/core/breakdown.hpp"

namespace pumpsim {

void PressureBreakdown::finalize() {
  total_pressure_Pa = 0.0;
  for (auto& s : sections) {
    s.pressure_Pa = s.friction_Pa + s.bend_Pa + s.fitting_Pa + s.lift_Pa;
    s.pressure_loss_Pa_per_m = s.length_m > 0 ? s.pressure_Pa / s.length_m : 0.0;
    total_pressure_Pa += s.pressure_Pa;
  }
}

}  // namespace pumpsim
