#include "models/analytical/circuit_terms.hpp"

#include <algorithm>

namespace pumpsim::circuit_terms {

const char* to_string(BendMethod method) {
  return method == BendMethod::EquivalentLength ? "equivalent-length" : "table";
}

double bend_equivalent_length_m(double bend_angle_rad, double bend_radius_m) {
  const double t = std::clamp((bend_radius_m - 0.5) / (1.0 - 0.5), 0.0, 1.0);
  const double per_90_deg = kEquivalentLengthR05_m + t * (kEquivalentLengthR10_m - kEquivalentLengthR05_m);
  return per_90_deg * bend_angle_rad / (0.5 * units::pi);
}

}  // namespace pumpsim::circuit_terms
