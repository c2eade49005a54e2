// Materials (glass aggregates, steel, binders) and aggregate gradings.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace pumpsim {

struct Material {
  std::string name;
  double density_kg_m3 = 0;
  std::optional<double> shear_modulus_Pa;
  std::optional<double> poisson_ratio;
  std::string source;
  // E = 2 G (1 + nu), when both are known.
  std::optional<double> youngs_modulus_Pa() const;
};

// A size distribution by volume: fractions sum to 1.
struct GradingClass {
  double diameter_m = 0;
  double volume_fraction = 0;
};
using Grading = std::vector<GradingClass>;

}  // namespace pumpsim
