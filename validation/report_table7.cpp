#include "validation/report_table7.hpp"

#include <cmath>
#include <stdexcept>

#include "src/core/units.hpp"

namespace pumpsim {

double fit_plug_layer_thickness_m(const std::vector<MeasuredCase>& rows,
                                  const std::vector<double>& target_Pa_per_m) {
  if (rows.size() != target_Pa_per_m.size() || rows.empty())
    throw std::invalid_argument("fit_plug_layer_thickness_m: rows and targets differ or are empty");
  double numerator = 0, denominator = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const double R = 0.5 * rows[i].diameter_m;
    const double U = rows[i].mean_velocity_m_s();
    const double a = 2.0 / R * rows[i].rheology.tau0_ll_Pa;
    const double b = 2.0 / R * rows[i].rheology.mu_ll_Pas * U;
    const double c = target_Pa_per_m[i];
    numerator += b * (c - a) / (c * c);
    denominator += b * b / (c * c);
  }
  return denominator / numerator;  // e = 1 / x
}

}  // namespace pumpsim
