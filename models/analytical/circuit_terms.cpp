#include "models/analytical/circuit_terms.hpp"

#include <algorithm>
#include <cmath>

namespace pumpsim::circuit_terms {

const char* to_string(BendMethod method) {
  return method == BendMethod::EquivalentLength ? "equivalent-length" : "table";
}

double bend_equivalent_length_m(double bend_angle_rad, double bend_radius_m) {
  const double t = std::clamp((bend_radius_m - 0.5) / (1.0 - 0.5), 0.0, 1.0);
  const double per_90_deg = kEquivalentLengthR05_m + t * (kEquivalentLengthR10_m - kEquivalentLengthR05_m);
  return per_90_deg * bend_angle_rad / (0.5 * units::pi);
}

double hose_equivalent_length_m(double hose_length_m) {
  if (hose_length_m < kHoseShortest_m) return kHoseEquivalentLength_m * hose_length_m / kHoseShortest_m;
  if (hose_length_m > kHoseLongest_m) return kHoseEquivalentLength_m * hose_length_m / kHoseLongest_m;
  return kHoseEquivalentLength_m;
}

double reducer_equivalent_length_m(double inlet_diameter_m, double outlet_diameter_m) {
  const auto term = [](double d_m) { return std::exp2((100.0 - units::m_to_mm(d_m)) / 25.0); };
  return std::max(0.0, 32.0 * (term(outlet_diameter_m) - term(inlet_diameter_m)));
}

}  // namespace pumpsim::circuit_terms
