// The Chinese pumping code JGJ/T 10 ("Technical specification for construction of concrete
// pumping"), appendix B: pressure loss per metre of horizontal pipe from the slump, and the
// longest horizontal distance a pump can push. SI units, except the slump inside K1 and K2, which
// the code's empirical constants take in millimetres.
#pragma once

#include "src/core/units.hpp"

namespace pumpsim::jgj {

// Defaults of the code: t2/t1, the ratio of valve-switch time to stroke time, and alpha2, the
// coefficient of the radial-to-axial pressure ratio.
inline constexpr double kDefaultValveSwitchRatio = 0.3;
inline constexpr double kDefaultAlpha2 = 0.90;
// K1 and K2 fall to zero at these slumps; the code is not meant for wetter concrete.
inline constexpr double kK1ZeroSlumpMm = 300.0;

// Sticking coefficient K1 = (3.00 - 0.01 S) * 100 Pa, S in mm.
inline double k1_Pa(double slump_m) { return (3.00 - 0.01 * units::m_to_mm(slump_m)) * 100.0; }

// Velocity coefficient K2 = (4.00 - 0.01 S) * 100 Pa.s/m, S in mm.
inline double k2_Pas_m(double slump_m) { return (4.00 - 0.01 * units::m_to_mm(slump_m)) * 100.0; }

// dP/L = (2 / r) [K1 + K2 (1 + t2/t1) V] alpha2, Pa/m; r pipe radius (m), V mean velocity (m/s).
inline double loss_Pa_per_m(double slump_m, double velocity_m_s, double pipe_radius_m,
                            double valve_switch_ratio = kDefaultValveSwitchRatio,
                            double alpha2 = kDefaultAlpha2) {
  return 2.0 / pipe_radius_m *
         (k1_Pa(slump_m) + k2_Pas_m(slump_m) * (1.0 + valve_switch_ratio) * velocity_m_s) * alpha2;
}

// L_max = P_max / (dP/L): the longest horizontal pipe a pump of P_max pushes (m).
inline double max_horizontal_length_m(double pump_max_pressure_Pa, double loss_Pa_per_m) {
  return pump_max_pressure_Pa / loss_Pa_per_m;
}

}  // namespace pumpsim::jgj
