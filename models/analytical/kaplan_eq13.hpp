// Kaplan's lubricating-layer model of pumping pressure, eq. (13) of Hao et al. (2021), in the form
// published by Kaplan, de Larrard and Sedran (2005), ACI Materials Journal 102(2). Consistent SI
// units throughout: Pa, Pa.s, m, m3/s. Each function is one equation; kaplan_eq13() composes them.
#pragma once
#include <string>

#include "src/core/mix.hpp"
#include "src/core/units.hpp"

namespace pumpsim::kaplan {

// Mean velocity of the concrete, U = Q / (pi R^2 k); k is the pipe-filling coefficient (1 = full).
inline double mean_velocity_m_s(double flow_m3_s, double pipe_radius_m, double filling_coefficient) {
  return flow_m3_s / (units::pi * pipe_radius_m * pipe_radius_m * filling_coefficient);
}

// Interface viscous constant eta = mu_LL / e (Pa.s/m): the layer of thickness e sheared by U.
inline double interface_viscous_constant_Pas_m(double mu_ll_Pas, double layer_thickness_m) {
  return mu_ll_Pas / layer_thickness_m;
}

// Interface law of the lubricating layer: tau_wall = tau0_LL + eta U (Pa).
inline double interface_wall_stress_Pa(double tau0_ll_Pa, double eta_Pas_m, double velocity_m_s) {
  return tau0_ll_Pa + eta_Pas_m * velocity_m_s;
}

// The bulk is not sheared (plug flow) when the interface stress it needs does not reach tau0.
inline bool is_plug_flow(double interface_wall_stress_Pa, double tau0_Pa) {
  return interface_wall_stress_Pa <= tau0_Pa;
}

// Plug regime: P / L = (2 / R) (tau0_LL + eta U), Pa/m.
inline double plug_loss_Pa_per_m(double tau0_ll_Pa, double eta_Pas_m, double velocity_m_s,
                                 double pipe_radius_m) {
  return 2.0 / pipe_radius_m * interface_wall_stress_Pa(tau0_ll_Pa, eta_Pas_m, velocity_m_s);
}

// Sheared regime (bulk sheared as a Bingham fluid, linearised Buckingham-Reiner profile):
// P / L = (2 / R) [ eta (U - R tau0_LL / (4 mu) + R tau0 / (3 mu)) / (1 + R eta / (4 mu)) + tau0_LL ]
inline double sheared_loss_Pa_per_m(const Rheology& r, double eta_Pas_m, double velocity_m_s,
                                    double pipe_radius_m) {
  const double R = pipe_radius_m;
  const double numerator =
      eta_Pas_m * (velocity_m_s - R * r.tau0_ll_Pa / (4.0 * r.mu_Pas) + R * r.tau0_Pa / (3.0 * r.mu_Pas));
  const double denominator = 1.0 + R * eta_Pas_m / (4.0 * r.mu_Pas);
  return 2.0 / R * (numerator / denominator + r.tau0_ll_Pa);
}

// The sheared form's limit as eta -> infinity (no slip at the wall): the linearised
// Buckingham-Reiner loss P / L = (2 / R) (4 mu U / R + 4 tau0 / 3). Eq. (13) cannot exceed it.
inline double no_slip_bingham_ceiling_Pa_per_m(double tau0_Pa, double mu_Pas, double velocity_m_s,
                                               double pipe_radius_m) {
  return 2.0 / pipe_radius_m *
         (4.0 * mu_Pas * velocity_m_s / pipe_radius_m + 4.0 * tau0_Pa / 3.0);
}

// At the switch (tau0_LL + eta U = tau0) the linearised sheared form lies above the plug form by
// (2 / R) a tau0 / (3 (1 + a)), a = R eta / (4 mu): the published model jumps there.
inline double regime_switch_jump_Pa_per_m(double tau0_Pa, double mu_Pas, double eta_Pas_m,
                                          double pipe_radius_m) {
  const double a = pipe_radius_m * eta_Pas_m / (4.0 * mu_Pas);
  return 2.0 / pipe_radius_m * a * tau0_Pa / (3.0 * (1.0 + a));
}

// A sheared result at or above this fraction of the no-slip ceiling gets a warning.
inline constexpr double kCeilingWarningFraction = 0.90;

struct Eq13Result {
  double loss_Pa_per_m = 0;
  bool plug = false;              // which regime applied
  double velocity_m_s = 0;        // U
  double wall_shear_stress_Pa = 0;  // R / 2 * loss (force balance)
  double interface_stress_Pa = 0;   // tau0_LL + eta U, the regime criterion
  double ceiling_Pa_per_m = 0;      // no-slip Bingham ceiling at the same U
  bool near_ceiling = false;        // sheared and within [kCeilingWarningFraction, 1] x ceiling
  bool above_ceiling = false;       // above the ceiling: only when the inputs leave eq. (13)'s range
};

// Eq. (13): the loss per metre of straight pipe, regime chosen by tau0_LL + eta U against tau0.
inline Eq13Result eq13(const Rheology& r, double flow_m3_s, double pipe_radius_m,
                       double layer_thickness_m, double filling_coefficient) {
  Eq13Result out;
  out.velocity_m_s = mean_velocity_m_s(flow_m3_s, pipe_radius_m, filling_coefficient);
  const double eta = interface_viscous_constant_Pas_m(r.mu_ll_Pas, layer_thickness_m);
  out.interface_stress_Pa = interface_wall_stress_Pa(r.tau0_ll_Pa, eta, out.velocity_m_s);
  out.plug = is_plug_flow(out.interface_stress_Pa, r.tau0_Pa);
  out.loss_Pa_per_m = out.plug ? plug_loss_Pa_per_m(r.tau0_ll_Pa, eta, out.velocity_m_s, pipe_radius_m)
                               : sheared_loss_Pa_per_m(r, eta, out.velocity_m_s, pipe_radius_m);
  out.wall_shear_stress_Pa = 0.5 * pipe_radius_m * out.loss_Pa_per_m;
  out.ceiling_Pa_per_m = no_slip_bingham_ceiling_Pa_per_m(r.tau0_Pa, r.mu_Pas, out.velocity_m_s, pipe_radius_m);
  out.above_ceiling = out.loss_Pa_per_m > out.ceiling_Pa_per_m * (1 + 1e-9);
  out.near_ceiling = !out.plug && !out.above_ceiling && out.loss_Pa_per_m >= kCeilingWarningFraction * out.ceiling_Pa_per_m;
  return out;
}

}  // namespace pumpsim::kaplan
