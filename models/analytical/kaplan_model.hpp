// The `kaplan` model: eq. (13) (kaplan_eq13.hpp) as the straight-pipe loss of a FrictionModel.
#pragma once
#include <memory>

#include "models/analytical/friction_model.hpp"

namespace pumpsim {

class KaplanModel : public FrictionModel {
 public:
  static constexpr double kDefaultLayerThickness_m = 0.003;  // e = 3 mm (paper, refs [36, 54])
  static constexpr double kDefaultFillingCoefficient = 1.0;  // k = 1: a full pipe

  // Options: layer_thickness_m, filling_coefficient, and the circuit options. A case's
  // Concrete::layer_thickness_m / filling_coefficient override these per case.
  static std::unique_ptr<PressureModel> make(const ModelOptions& options);

  KaplanModel(double layer_thickness_m, double filling_coefficient, CircuitOptions circuit);
  std::string name() const override { return "kaplan"; }
  std::string summary() const override;

 protected:
  StraightLoss straight_loss(const Concrete& concrete, double diameter_m,
                             double flow_m3_s) const override;

 private:
  double layer_thickness_m_;
  double filling_coefficient_;
};

}  // namespace pumpsim
