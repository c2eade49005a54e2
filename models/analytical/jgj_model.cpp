#include "models/analytical/jgj_model.hpp"

#include <fmt/format.h>

#include "models/analytical/jgj_appendix_b.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim {

std::unique_ptr<PressureModel> JgjModel::make(const ModelOptions& options) {
  const CircuitOptions circuit = circuit_options_from("jgj", options, {"valve_switch_ratio", "alpha2"});
  const double ratio = option_or(options, "valve_switch_ratio", jgj::kDefaultValveSwitchRatio);
  const double alpha2 = option_or(options, "alpha2", jgj::kDefaultAlpha2);
  if (!(ratio >= 0)) throw UsageError(fmt::format("model 'jgj': valve_switch_ratio must be >= 0, got {}", ratio));
  if (!(alpha2 > 0)) throw UsageError(fmt::format("model 'jgj': alpha2 must be positive, got {}", alpha2));
  return std::make_unique<JgjModel>(ratio, alpha2, circuit);
}

JgjModel::JgjModel(double valve_switch_ratio, double alpha2, CircuitOptions circuit)
    : FrictionModel(circuit), valve_switch_ratio_(valve_switch_ratio), alpha2_(alpha2) {}

std::string JgjModel::summary() const {
  return fmt::format("Chinese pumping code JGJ/T 10 appendix B, loss per metre from the slump "
                     "(t2/t1 = {}, alpha2 = {})", valve_switch_ratio_, alpha2_);
}

StraightLoss JgjModel::straight_loss(const Concrete& concrete, double diameter_m,
                                     double flow_m3_s) const {
  if (!concrete.slump_m)
    throw UsageError(fmt::format(
        "model 'jgj' needs the slump of mix '{}' and has none: give the concrete's {}, or a slump_mm "
        "column in the data", concrete.mix_id.empty() ? std::string("(flags)") : concrete.mix_id, param("slump_m")));
  const double slump_mm = units::m_to_mm(*concrete.slump_m);
  if (!(slump_mm >= 0 && slump_mm < jgj::kK1ZeroSlumpMm))
    throw UsageError(fmt::format("model 'jgj': slump {} mm is outside the formula's range 0 to {} mm "
                                 "(K1 = (3.00 - 0.01 S) x 100 Pa reaches zero at {} mm)",
                                 slump_mm, jgj::kK1ZeroSlumpMm, jgj::kK1ZeroSlumpMm));
  const double radius = 0.5 * diameter_m;
  const double velocity = flow_m3_s / (units::pi * radius * radius);
  StraightLoss out;
  out.velocity_m_s = velocity;
  out.loss_Pa_per_m = jgj::loss_Pa_per_m(*concrete.slump_m, velocity, radius, valve_switch_ratio_, alpha2_);
  if (concrete.layer_thickness_m || concrete.filling_coefficient)
    out.notes.push_back("jgj does not use the layer thickness e or the filling coefficient k given for this case");
  return out;
}

}  // namespace pumpsim
