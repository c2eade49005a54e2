// The library of candidate effects (each documented with its equation in library.cpp and in
// `pumpsim diagnose --help`), and the one factory that makes them by name.
//
//   layer_thickness          e replaces the model's lubricating-layer thickness (eq. 13: eta = mu_LL / e)
//   filling_coefficient      k replaces the pipe-filling coefficient (eq. 13: U = Q / (pi R^2 k))
//   yield_wall_stress        dP/dL += (2 / R) c tau0: a rate-independent wall stress c tau0
//   gravity_bottom_friction  dP/dL += mu_f rho g cos(theta): aggregate pressed on the pipe bottom
//   pump_pulsation           Q -> Q (1 + t2/t1): the flow is pushed during the stroke only
//   forced_plug              the bulk does not shear (plug regime forced), layer thickness e
//   covariate_linear[x]      dP/dL += a + b (x - x_ref): a term linear in any column
//   covariate_via[x:target]  target -> target * s * exp(b (x - x_ref)): a column acting through a
//                            model input (layer_thickness, tau0, mu, tau0_ll, mu_ll, slump)
//   group_factor[x]          each section's wall friction x f[level of text column x]
//   herschel_bulkley_layer   eta U -> s eta U0 (U / U0)^n: a shear-thinning layer, U0 stated
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "validation/effects/effect.hpp"

namespace pumpsim {

struct EffectInfo {
  std::string kind;
  bool needs_covariate = false;  // covariate_linear, covariate_via
  bool needs_target = false;     // covariate_via
  std::string equation;
  std::string meaning;
  std::vector<EffectParameter> parameters;
  bool needs_levels = false;     // group_factor: one parameter per level of its text column
};

// Every kind of the library, in the order above.
const std::vector<EffectInfo>& effect_catalogue();
// The model inputs a covariate_via effect can act through.
const std::vector<std::string>& covariate_via_targets();

// Makes an effect of the library. `covariate` and `target` are required by the kinds that need
// them (and refused by the others); `covariate_reference` is x_ref (for herschel_bulkley_layer: U0
// in m/s, 1 when not positive); `covariate_spread` is a typical spread of the column (it only
// scales the fit); `levels` are group_factor's fitted levels (refused by the others). Throws
// UsageError naming what is wrong.
std::shared_ptr<const Effect> make_effect(const std::string& kind, const std::string& covariate = "",
                                          const std::string& target = "",
                                          double covariate_reference = 0.0,
                                          double covariate_spread = 1.0,
                                          const std::vector<std::string>& levels = {});

}  // namespace pumpsim
