// The lubricating layer at the pipe wall as a wall law: a stress per unit of wall area that does
// not depend on the normal stress (Kaplan, de Larrard & Sedran 2005, the interface law measured
// with a tribometer; in plug flow dP/dL = (2/R) (tau0_LL + eta U), eq. (13)'s plug regime):
//
//   tau_w(u) = tau0_LL u / sqrt(u^2 + u_eps^2) + eta u,   eta = mu_LL / e          (Kaplan 2005)
//
// u the slip speed of the concrete on the wall, e the layer's thickness. The yield term is
// regularised below a stated speed u_eps (a smooth sign(u)), so the force has no jump at rest; the
// error it makes at the pumping speeds is 1 - u / sqrt(u^2 + u_eps^2), 1.8e-4 at 0.53 m/s for the
// default 0.01 m/s. The particles carry it (engine/wall_layer.hpp); this file holds the law and
// its parameters only, as pure functions.
#pragma once
#include <cmath>

namespace pumpsim::dem {

// Default regularisation speed: 0.01 m/s (an assumption of pumpsim: 2 % of the slowest piston
// speed of the test, 0.53 m/s, so the yield term is within 2e-4 of tau0_LL at pumping speeds,
// and the viscous-like slope tau0_LL / u_eps near rest stays far below the explicit step's limit:
// for an 8 mm mortar sphere sharing a 16 mm ring of a 100 mm pipe, 2 m / (A tau0 / u_eps) is 3e-4 s
// against a step of 2e-5 s; README docs/dem-pump.md).
constexpr double kDefaultLayerRegularisationSpeed_m_s = 0.01;
// Default layer thickness: the same 3 mm as the `kaplan` model (models/analytical, an assumption of
// pumpsim there: the literature's 1-3 mm, LUBRICATING-LAYER.md).
constexpr double kDefaultLayerThickness_m = 0.003;
// Default wall patch: 16 mm, about the diameter of a coarse-aggregate particle of the reduced case
// and two mortar particles (an assumption of pumpsim: the patch must be large enough that most
// patches hold a particle in their band, small enough to resolve the plug's front and the bend).
constexpr double kDefaultLayerPatch_m = 0.016;

// One (particle class, wall material) pair's layer. Off by default: Coulomb friction as before.
struct LubricatingLayerLaw {
  bool enabled = false;
  double yield_stress_Pa = 0;              // tau0_LL (tribometer, data/mixes.csv tau0_ll_Pa)
  double viscous_constant_Pa_s_m = 0;      // eta = mu_LL / e (Pa.s/m)
  double thickness_m = kDefaultLayerThickness_m;  // e: the band in which a particle shares the layer
  double regularisation_speed_m_s = kDefaultLayerRegularisationSpeed_m_s;  // u_eps
  // Aggregate reaching through the layer: when true, a particle of this class whose gap to the
  // wall is below reach_through_gap_fraction x e (0: touching) keeps its Coulomb wall friction
  // and takes no share of the layer; when false, its wall contacts lose their friction (the
  // normal repulsion, adhesion and rolling resistance stay) and it always shares the layer.
  bool reach_through = false;
  double reach_through_gap_fraction = 0;
};

// The layer built from the tribometer values and the thickness: eta = mu_LL / e.
inline LubricatingLayerLaw kaplan_layer(double tau0_ll_Pa, double mu_ll_Pas, double thickness_m) {
  LubricatingLayerLaw law;
  law.enabled = true;
  law.yield_stress_Pa = tau0_ll_Pa;
  law.viscous_constant_Pa_s_m = mu_ll_Pas / thickness_m;
  law.thickness_m = thickness_m;
  return law;
}

// The yield part of tau_w at slip speed u >= 0 (Pa): tau0_LL u / sqrt(u^2 + u_eps^2).
inline double layer_yield_stress_Pa(const LubricatingLayerLaw& law, double u) {
  const double ue = law.regularisation_speed_m_s;
  return ue > 0 ? law.yield_stress_Pa * u / std::sqrt(u * u + ue * ue) : (u > 0 ? law.yield_stress_Pa : 0.0);
}
// The viscous part: eta u (Pa).
inline double layer_viscous_stress_Pa(const LubricatingLayerLaw& law, double u) {
  return law.viscous_constant_Pa_s_m * u;
}
// Kaplan's interface law, regularised (above): the wall stress at slip speed u >= 0 (Pa).
inline double layer_wall_stress_Pa(const LubricatingLayerLaw& law, double u) {
  return layer_yield_stress_Pa(law, u) + layer_viscous_stress_Pa(law, u);
}

}  // namespace pumpsim::dem
