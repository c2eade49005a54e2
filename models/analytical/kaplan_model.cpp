#include "models/analytical/kaplan_model.hpp"

#include <cmath>
#include <fmt/format.h>

#include "models/analytical/kaplan_eq13.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim {

namespace {
void check_layer(const std::string& where, double e_m, double k) {
  if (!(e_m > 0))
    throw UsageError(fmt::format("{}: the lubricating-layer thickness e must be positive, got {} mm",
                                 where, units::m_to_mm(e_m)));
  if (!(k > 0 && k <= 1))
    throw UsageError(fmt::format("{}: the filling coefficient k must be in (0, 1], got {}", where, k));
}
}  // namespace

std::unique_ptr<PressureModel> KaplanModel::make(const ModelOptions& options) {
  const CircuitOptions circuit =
      circuit_options_from("kaplan", options, {"layer_thickness_m", "filling_coefficient"});
  const double e = option_or(options, "layer_thickness_m", kDefaultLayerThickness_m);
  const double k = option_or(options, "filling_coefficient", kDefaultFillingCoefficient);
  check_layer("model 'kaplan'", e, k);
  return std::make_unique<KaplanModel>(e, k, circuit);
}

KaplanModel::KaplanModel(double layer_thickness_m, double filling_coefficient, CircuitOptions circuit)
    : FrictionModel(circuit),
      layer_thickness_m_(layer_thickness_m),
      filling_coefficient_(filling_coefficient) {}

std::string KaplanModel::summary() const {
  return fmt::format("Kaplan et al. lubricating layer, eq. (13) in SI, plug/sheared regimes "
                     "(e = {} mm, k = {} unless the case sets them)",
                     units::m_to_mm(layer_thickness_m_), filling_coefficient_);
}

StraightLoss KaplanModel::straight_loss(const Concrete& concrete, double diameter_m,
                                        double flow_m3_s) const {
  const double e = concrete.layer_thickness_m.value_or(layer_thickness_m_);
  const double k = concrete.filling_coefficient.value_or(filling_coefficient_);
  check_layer("model 'kaplan'", e, k);
  const Rheology& r = concrete.rheology;
  if (std::isnan(r.tau0_Pa) || std::isnan(r.mu_Pas) || std::isnan(r.tau0_ll_Pa) || std::isnan(r.mu_ll_Pas))
    throw UsageError("model 'kaplan' needs the concrete's rheology: the yield stress tau0 and plastic viscosity mu "
                     "of the bulk and tau0_LL, mu_LL of the lubricating layer (this concrete has none; a slump "
                     "alone is enough for jgj)");
  if (!(r.mu_Pas > 0) || !(r.mu_ll_Pas > 0) || r.tau0_Pa < 0 || r.tau0_ll_Pa < 0)
    throw UsageError(fmt::format("model 'kaplan': the rheology needs mu > 0, mu_LL > 0, tau0 >= 0, "
                                 "tau0_LL >= 0; got mu = {} Pa.s, mu_LL = {} Pa.s, tau0 = {} Pa, "
                                 "tau0_LL = {} Pa", r.mu_Pas, r.mu_ll_Pas, r.tau0_Pa, r.tau0_ll_Pa));
  const kaplan::Eq13Result result = kaplan::eq13(r, flow_m3_s, 0.5 * diameter_m, e, k);
  StraightLoss out;
  out.loss_Pa_per_m = result.loss_Pa_per_m;
  out.velocity_m_s = result.velocity_m_s;
  out.regime = result.plug ? "plug" : "sheared";
  if (result.near_ceiling)
    out.notes.push_back(fmt::format(
        "kaplan: the sheared-regime loss {:.4f} MPa/m is within {:.0f} % of the no-slip Bingham "
        "ceiling {:.4f} MPa/m, which eq. (13) cannot exceed",
        units::pa_to_mpa(result.loss_Pa_per_m), 100 * (1 - kaplan::kCeilingWarningFraction),
        units::pa_to_mpa(result.ceiling_Pa_per_m)));
  if (result.above_ceiling)
    out.notes.push_back(fmt::format(
        "kaplan: the loss {:.4f} MPa/m is above the no-slip Bingham ceiling {:.4f} MPa/m{}: the inputs are outside "
        "eq. (13)'s range",
        units::pa_to_mpa(result.loss_Pa_per_m), units::pa_to_mpa(result.ceiling_Pa_per_m),
        r.tau0_ll_Pa > r.tau0_Pa ? fmt::format(" (tau0_LL = {:g} Pa exceeds the bulk's tau0 = {:g} Pa; the layer is "
                                               "the bulk's paste and yields first)", r.tau0_ll_Pa, r.tau0_Pa)
                                 : std::string()));
  return out;
}

}  // namespace pumpsim
