// The `jgj` model: JGJ/T 10 appendix B (jgj_appendix_b.hpp) as the straight-pipe loss of a
// FrictionModel. Needs the slump; ignores the rheology, e and k.
#pragma once
#include <memory>

#include "models/analytical/friction_model.hpp"

namespace pumpsim {

class JgjModel : public FrictionModel {
 public:
  // Options: valve_switch_ratio (t2/t1, default 0.3), alpha2 (default 0.9), circuit options.
  static std::unique_ptr<PressureModel> make(const ModelOptions& options);

  JgjModel(double valve_switch_ratio, double alpha2, CircuitOptions circuit);
  std::string name() const override { return "jgj"; }
  std::string summary() const override;

 protected:
  StraightLoss straight_loss(const Concrete& concrete, double diameter_m,
                             double flow_m3_s) const override;

 private:
  double valve_switch_ratio_;
  double alpha2_;
};

}  // namespace pumpsim
