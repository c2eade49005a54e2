#include "validation/diagnose/fit.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <limits>
#include <mutex>

#include "validation/stats.hpp"

namespace pumpsim {

std::string Candidate::name() const {
  if (effects.empty()) return "none";
  std::string out;
  for (const auto& e : effects) out += (out.empty() ? "" : "+") + e->name();
  return out;
}

std::vector<EffectParameter> Candidate::parameters() const {
  std::vector<EffectParameter> out;
  for (const auto& e : effects)
    for (auto p : e->parameters()) {
      if (effects.size() > 1) p.name = e->name() + "." + p.name;
      out.push_back(std::move(p));
    }
  return out;
}

int Candidate::parameter_count() const {
  int n = 0;
  for (const auto& e : effects) n += static_cast<int>(e->parameters().size());
  return n;
}

std::shared_ptr<const PressureModel> Candidate::build(const std::shared_ptr<const PressureModel>& base,
                                                      const std::vector<double>& values) const {
  std::shared_ptr<const PressureModel> model = base;
  std::size_t offset = 0;
  for (const auto& e : effects) {
    const std::size_t count = e->parameters().size();
    std::vector<double> own(values.begin() + static_cast<long>(offset),
                            values.begin() + static_cast<long>(offset + count));
    model = std::make_shared<EffectModel>(model, e, std::move(own));
    offset += count;
  }
  return model;
}

std::vector<double> relative_residuals(const PressureModel& model, const FitData& data) {
  std::vector<double> out(data.rows.size(), kFailedResidual);
  for (std::size_t i = 0; i < data.rows.size(); ++i) {
    const std::size_t row = data.rows[i];
    const double measured = (*data.measured)[row];
    try {
      const double predicted = first_section_loss_Pa_per_m(model, (*data.cases)[row]);
      if (std::isfinite(predicted)) out[i] = (predicted - measured) / measured;
    } catch (const std::exception&) {
      // a parameter value the model rejects (e.g. k > 1): a large residual steers the fit away
    }
  }
  return out;
}

std::string estimate_text(const ParameterEstimate& e, int digits) {
  const std::string unit = e.unit.empty() || e.unit == "1" ? "" : " " + e.unit;
  if (!e.status.empty()) return fmt::format("{} = {:.{}g}{} ({})", e.name, e.value, digits, unit, e.status);
  return fmt::format("{} = {:.{}g} [{:.{}g}, {:.{}g}]{}", e.name, e.value, digits, e.ci_low, digits, e.ci_high, digits,
                     unit);
}

namespace {

// A fit coordinate's standard error at or below this is a collapsed interval, not a precise one:
// coordinates are of order one and the data relative to a percent or so (assumed threshold).
constexpr double kCollapsedCoordinateSe = 1e-6;
// Two parameters correlated beyond this in the fit are one direction, not two.
constexpr double kFixedByAnotherCorrelation = 0.9999;

struct FitContext {
  const std::shared_ptr<const PressureModel>* base;
  const Candidate* candidate;
  const FitData* data;
  std::vector<EffectParameter> specs;
};

std::vector<double> values_of(const std::vector<EffectParameter>& specs, const gsl_vector* x) {
  std::vector<double> v(specs.size());
  for (std::size_t j = 0; j < specs.size(); ++j) v[j] = from_fit_coordinate(specs[j], gsl_vector_get(x, j));
  return v;
}

int residual_callback(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto& ctx = *static_cast<const FitContext*>(params);
  const auto model = ctx.candidate->build(*ctx.base, values_of(ctx.specs, x));
  const std::vector<double> r = relative_residuals(*model, *ctx.data);
  // Least squares on log(pred / meas) = log(1 + r): unbiased for multiplicative errors to O(sigma^2 / 2),
  // where squared relative residuals pull the fit low by about 2 sigma^2.
  for (std::size_t i = 0; i < r.size(); ++i)
    gsl_vector_set(f, i, r[i] > -1.0 && r[i] < kFailedResidual ? std::log1p(r[i]) : kFailedResidual);
  return GSL_SUCCESS;
}

double sum_of_squares(const std::vector<double>& r) {
  double s = 0;
  for (double v : r) s += v * v;
  return s;
}

struct Run {
  std::vector<double> coordinates;
  double ssr = std::numeric_limits<double>::infinity();
  std::vector<double> covariance;  // p x p, of the coordinates, (J^T J)^-1
  int iterations = 0;
  int status = GSL_SUCCESS;
};

Run run_lm(FitContext& ctx, const std::vector<double>& start_values) {
  const std::size_t n = ctx.data->rows.size(), p = ctx.specs.size();
  Run out;
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residual_callback;
  fdf.df = nullptr;  // forward-difference Jacobian
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &ctx;
  gsl_multifit_nlinear_parameters fit_params = gsl_multifit_nlinear_default_parameters();
  fit_params.trs = gsl_multifit_nlinear_trs_lm;
  gsl_multifit_nlinear_workspace* w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fit_params, n, p);
  gsl_vector* x0 = gsl_vector_alloc(p);
  for (std::size_t j = 0; j < p; ++j)
    gsl_vector_set(x0, j, to_fit_coordinate(ctx.specs[j], start_values[j]));
  int info = 0;
  out.status = gsl_multifit_nlinear_init(x0, &fdf, w);
  if (out.status == GSL_SUCCESS)
    out.status = gsl_multifit_nlinear_driver(200, 1e-8, 1e-8, 1e-10, nullptr, nullptr, &info, w);
  const gsl_vector* x = gsl_multifit_nlinear_position(w);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  out.coordinates.resize(p);
  for (std::size_t j = 0; j < p; ++j) out.coordinates[j] = gsl_vector_get(x, j);
  double ssr = 0;
  gsl_blas_ddot(f, f, &ssr);
  out.ssr = std::isfinite(ssr) ? ssr : std::numeric_limits<double>::infinity();
  out.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  gsl_matrix* covar = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covar);
  out.covariance.resize(p * p);
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b) out.covariance[a * p + b] = gsl_matrix_get(covar, a, b);
  gsl_matrix_free(covar);
  gsl_vector_free(x0);
  gsl_multifit_nlinear_free(w);
  return out;
}

}  // namespace

FitResult fit_candidate(const std::shared_ptr<const PressureModel>& base, const Candidate& candidate,
                        const FitData& data, std::vector<std::vector<double>> starts,
                        bool multi_start) {
  static std::once_flag gsl_quiet;
  std::call_once(gsl_quiet, [] { gsl_set_error_handler_off(); });

  FitResult out;
  out.rows = static_cast<int>(data.rows.size());
  FitContext ctx{&base, &candidate, &data, candidate.parameters()};
  const std::size_t p = ctx.specs.size(), n = data.rows.size();

  if (p == 0) {
    std::vector<double> r = relative_residuals(*base, data);
    for (double& v : r) v = v > -1.0 && v < kFailedResidual ? std::log1p(v) : kFailedResidual;
    out.ssr = sum_of_squares(r);
    out.ok = std::isfinite(out.ssr);
    return out;
  }
  if (n <= p) {
    out.message = "fewer rows than parameters + 1";
    return out;
  }
  if (starts.empty()) {
    std::vector<double> initial;
    for (const auto& s : ctx.specs) initial.push_back(s.initial);
    starts.push_back(initial);
    if (multi_start)
      for (double factor : {1.0 / 3.0, 3.0}) {
        std::vector<double> v = initial;
        bool changed = false;
        for (std::size_t j = 0; j < p; ++j)
          if (ctx.specs[j].transform == ParameterTransform::Log) {
            v[j] *= factor;
            changed = true;
          }
        if (changed) starts.push_back(v);
      }
  }

  Run best;
  for (const auto& start : starts) {
    Run run = run_lm(ctx, start);
    if (run.ssr < best.ssr) best = std::move(run);
  }
  if (!std::isfinite(best.ssr)) {
    out.message = "no finite fit";
    return out;
  }
  out.ok = true;
  out.ssr = best.ssr;
  out.iterations = best.iterations;
  if (best.status != GSL_SUCCESS) out.message = gsl_strerror(best.status);

  const double dof = static_cast<double>(n - p);
  const double s2 = best.ssr / dof;
  const double t = stats::t_quantile(0.975, static_cast<int>(n - p));
  out.coordinates = best.coordinates;
  out.coordinate_covariance = best.covariance;
  for (double& v : out.coordinate_covariance) v *= s2;
  for (std::size_t j = 0; j < p; ++j) {
    const EffectParameter& spec = ctx.specs[j];
    const double coordinate = best.coordinates[j];
    const double var = best.covariance[j * p + j] * s2;
    const double se_coordinate = var >= 0 && std::isfinite(var) ? std::sqrt(var)
                                                                 : std::numeric_limits<double>::infinity();
    ParameterEstimate e;
    e.name = spec.name;
    e.unit = spec.unit;
    e.value = from_fit_coordinate(spec, coordinate);
    out.values.push_back(e.value);
    // Derivative of the value with respect to its fit coordinate, for the delta method.
    double slope = spec.scale;
    if (spec.transform == ParameterTransform::Log) slope = e.value;
    if (spec.transform == ParameterTransform::Logit) slope = e.value * (1.0 - e.value);
    e.std_error = std::fabs(slope) * se_coordinate;
    e.identified = std::isfinite(se_coordinate) && se_coordinate > kCollapsedCoordinateSe && se_coordinate < 10;
    e.in_range = within_physical_range(spec, e.value);
    const double span = std::max(std::fabs(e.value), spec.scale);
    const bool at_domain_end =
        (spec.transform == ParameterTransform::Logit && (e.value < 1e-6 || e.value > 1.0 - 1e-6)) ||
        (spec.transform == ParameterTransform::Log && e.value < 1e-9 * spec.scale);
    const bool at_range_end = (std::isfinite(spec.lo) && std::fabs(e.value - spec.lo) <= 1e-6 * span) ||
                              (std::isfinite(spec.hi) && std::fabs(e.value - spec.hi) <= 1e-6 * span);
    if (at_domain_end || at_range_end) {
      e.status = "at bound";
      e.identified = false;
    } else if (!std::isfinite(se_coordinate) || se_coordinate >= 10) {
      e.status = "not identified: the data do not pin it down";
    } else if (se_coordinate <= kCollapsedCoordinateSe) {
      e.status = "not identified: its interval collapses (fixed by the other parameters, or a direction the fit "
                 "cannot move)";
    } else {
      for (std::size_t k = 0; k < p; ++k) {
        if (k == j) continue;
        const double vk = best.covariance[k * p + k], vj = best.covariance[j * p + j];
        if (!(vk > 0) || !(vj > 0)) continue;
        const double rho = best.covariance[j * p + k] / std::sqrt(vk * vj);
        if (std::fabs(rho) > kFixedByAnotherCorrelation) {
          e.status = fmt::format("not identified: it moves with {} (correlation {:+.5f})", ctx.specs[k].name, rho);
          e.identified = false;
          break;
        }
      }
    }
    if (std::isfinite(se_coordinate)) {
      e.ci_low = from_fit_coordinate(spec, coordinate - t * se_coordinate);
      e.ci_high = from_fit_coordinate(spec, coordinate + t * se_coordinate);
    } else {
      e.ci_low = -std::numeric_limits<double>::infinity();
      e.ci_high = std::numeric_limits<double>::infinity();
    }
    out.estimates.push_back(e);
  }
  return out;
}

}  // namespace pumpsim
