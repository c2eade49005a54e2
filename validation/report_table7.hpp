// Table 7 of Hao et al. (2021) reconciled: the paper's own error statistics recomputed from its
// rows, eq. (13) in SI beside them, and the effective layer thickness e with which the plug form
// of eq. (13) reproduces the paper's "calculated" row.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "src/core/case.hpp"

namespace pumpsim {

// The statistics the paper prints (section 4.2): simulation vs test 4.59 %, calculated vs test
// 152.71 %.
inline constexpr double kPaperPrintedDemErrorPercent = 4.59;
inline constexpr double kPaperPrintedCalculatedErrorPercent = 152.71;

// The e (m) that makes the plug form P/L = (2/R)(tau0_LL + mu_LL U / e) closest to the `target`
// losses in relative least squares: with x = 1/e, a_i = 2 tau0_LL/R, b_i = 2 mu_LL U/R, c_i the
// target, x = sum(b_i (c_i - a_i) / c_i^2) / sum(b_i^2 / c_i^2). U = Q / (pi R^2), k = 1.
double fit_plug_layer_thickness_m(const std::vector<MeasuredCase>& rows,
                                  const std::vector<double>& target_Pa_per_m);

struct Table7Reconciliation {
  int n_calculated = 0, n_dem = 0;
  std::optional<double> paper_calculated_mape_percent;  // recomputed from the rows
  std::optional<double> paper_dem_mape_percent;
  std::optional<double> eq13_si_mape_percent;           // kaplan with e = 3 mm, k = 1
  // The plug-form fit to the calculated row.
  std::optional<double> fitted_layer_thickness_m;
  double fitted_mape_vs_calculated_percent = 0;  // how well the fit reproduces the row
  double fitted_max_vs_calculated_percent = 0;
  int calculated_above_ceiling = 0;  // rows where the calculated value exceeds eq. (13)'s no-slip ceiling
  int measured_above_ceiling = 0;    // rows where the measured loss does (no e reaches them)
  int eq13_sheared_rows = 0;         // rows where eq. (13) with e = 3 mm is in the sheared regime
  // calculated / mu_LL per flow (MPa/m per Pa.s): the paper's row is nearly proportional to mu_LL.
  std::vector<std::pair<double, std::pair<double, double>>> per_flow_ratio_range;  // flow m3/h -> (min, max)
};

}  // namespace pumpsim
