#include "src/core/materials.hpp"

namespace pumpsim {

std::optional<double> Material::youngs_modulus_Pa() const {
  if (!shear_modulus_Pa || !poisson_ratio) return std::nullopt;
  return 2.0 * *shear_modulus_Pa * (1.0 + *poisson_ratio);
}

}  // namespace pumpsim
