// Fitting a candidate correction (a base model plus zero, one or two effects) to measured losses
// by nonlinear least squares on the log residuals log(pred / meas) (errors are relative), with GSL's
// trust-region Levenberg-Marquardt (gsl_multifit_nlinear) and a finite-difference Jacobian.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "src/core/case.hpp"
#include "src/core/pressure_model.hpp"
#include "validation/effects/effect.hpp"

namespace pumpsim {

// The base model corrected by these effects, applied in order (none: the base model alone).
struct Candidate {
  std::vector<std::shared_ptr<const Effect>> effects;

  std::string name() const;  // "none", "yield_wall_stress", "layer_thickness+yield_wall_stress"
  std::vector<EffectParameter> parameters() const;  // concatenated in effect order
  int parameter_count() const;
  // The corrected model with these parameter values (concatenated).
  std::shared_ptr<const PressureModel> build(const std::shared_ptr<const PressureModel>& base,
                                             const std::vector<double>& values) const;
};

struct ParameterEstimate {
  std::string name, unit;
  double value = 0;
  double std_error = 0;            // delta method through the fit coordinate
  double ci_low = 0, ci_high = 0;  // 95 % (Student t, n - p dof), mapped from the fit coordinate
  // False when the data do not pin the parameter down: its fit coordinate's standard error is zero
  // (a flat or degenerate Jacobian), not finite, or larger than 10 (coordinates are of order one).
  bool identified = true;
  // Plain words when the interval is not a real one: "at bound" (the value at an end of its
  // transform's domain or of its physical range), "not identified: ..." (a collapsed interval, a
  // parameter moving with another, or one the data do not pin down); "" for an identified one.
  std::string status;
  bool in_range = true;            // inside the parameter's declared physical range
};

// How an estimate is printed: "v [lo, hi]", or "v (at bound)" / "v (not identified: ...)".
std::string estimate_text(const ParameterEstimate& e, int digits = 4);

struct FitResult {
  bool ok = false;                 // finite, at least one step possible
  std::vector<double> values;      // best parameter values
  std::vector<ParameterEstimate> estimates;
  // Covariance of the fit coordinates (to_fit_coordinate), s^2 (J^T J)^-1 with s^2 = ssr / (n - p),
  // p x p row-major; with `coordinates`, what a prediction band samples the parameters from.
  std::vector<double> coordinates, coordinate_covariance;
  double ssr = 0;                  // sum of squared log residuals at the optimum
  int rows = 0;
  int iterations = 0;
  std::string message;             // why it failed or what GSL said
};

// What a fit sees: cases and measured losses (Pa/m), and which rows to use.
struct FitData {
  const std::vector<Case>* cases = nullptr;
  const std::vector<double>* measured = nullptr;
  std::vector<std::size_t> rows;
};

// Fits the candidate's parameters. `starts` holds starting values (each a full vector); empty:
// the parameters' initial values, then (when `multi_start`) those with every positive parameter
// divided and multiplied by 3. A candidate without parameters is just evaluated.
FitResult fit_candidate(const std::shared_ptr<const PressureModel>& base, const Candidate& candidate,
                        const FitData& data, std::vector<std::vector<double>> starts = {},
                        bool multi_start = true);

// Relative residual (pred - meas) / meas of a model on the given rows; a case the model rejects
// or predicts as non-finite gets kFailedResidual.
inline constexpr double kFailedResidual = 1e3;
std::vector<double> relative_residuals(const PressureModel& model, const FitData& data);

}  // namespace pumpsim
