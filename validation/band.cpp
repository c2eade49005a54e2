#include "validation/band.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "src/core/errors.hpp"
#include "validation/evaluate.hpp"
#include "validation/stats.hpp"

namespace pumpsim {

ResidualModel residual_model(const PressureModel& model, const std::vector<MeasuredCase>& rows) {
  ResidualModel r;
  r.source = rows.empty() ? std::string() : rows.front().file;
  std::vector<double> logs;
  double abs_sum = 0, signed_sum = 0;
  for (const auto& row : rows) {
    double predicted = 0;
    try {
      predicted = model.predict(row.to_case()).sections.front().pressure_loss_Pa_per_m;
    } catch (const UsageError&) {
      ++r.refused;
      continue;
    }
    if (!(predicted > 0) || !std::isfinite(predicted) || !(row.measured_Pa_per_m > 0)) {
      ++r.refused;
      continue;
    }
    logs.push_back(std::log(row.measured_Pa_per_m / predicted));
    const double rel = (predicted - row.measured_Pa_per_m) / row.measured_Pa_per_m;
    abs_sum += std::abs(rel);
    signed_sum += rel;
  }
  r.n = static_cast<int>(logs.size());
  if (r.n < 3)
    throw UsageError(fmt::format("model '{}': only {} rows of {} could be run, a residual band needs at least 3",
                                 model.name(), r.n, r.source));
  double mean = 0;
  for (double v : logs) mean += v;
  mean /= r.n;
  double ss = 0;
  for (double v : logs) ss += (v - mean) * (v - mean);
  r.mean_log_ratio = mean;
  r.sd_log_ratio = std::sqrt(ss / (r.n - 1));
  r.mape_percent = 100 * abs_sum / r.n;
  r.bias_percent = 100 * signed_sum / r.n;
  return r;
}

double ResidualModel::ratio_quantile(double p) const {
  const double spread = sd_log_ratio * std::sqrt(1.0 + 1.0 / n);
  return std::exp(mean_log_ratio + spread * stats::t_quantile(p, n - 1));
}

double ResidualModel::draw_ratio(std::mt19937_64& rng) const {
  std::student_t_distribution<double> t(n - 1);
  return std::exp(mean_log_ratio + sd_log_ratio * std::sqrt(1.0 + 1.0 / n) * t(rng));
}

Percentiles percentiles(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const auto at = [&](double p) {
    const double x = p * static_cast<double>(v.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(x));
    const std::size_t j = std::min(i + 1, v.size() - 1);
    return v[i] + (x - static_cast<double>(i)) * (v[j] - v[i]);
  };
  return {at(0.05), at(0.50), at(0.95)};
}

double draw_truncated_normal(std::mt19937_64& rng, double mean, double sd, double lo, double hi) {
  if (!(sd > 0)) return std::clamp(mean, lo, hi);
  std::normal_distribution<double> normal(mean, sd);
  for (int i = 0; i < 100; ++i) {
    const double v = normal(rng);
    if (v >= lo && v <= hi) return v;
  }
  return std::clamp(mean, lo, hi);
}

namespace {

// The part of a total the model's error per metre of pipe does not scale: the lift and the fixed
// table terms.
double unscaled_of(const PressureBreakdown& b) {
  double fixed = 0;
  for (const auto& s : b.sections) fixed += s.lift_Pa + (s.fixed_extra ? s.bend_Pa + s.fitting_Pa : 0.0);
  return fixed;
}

}  // namespace

Band prediction_band(const PressureModel& model, const Case& c, const BandSources& sources, int samples,
                     std::uint64_t seed) {
  if (!sources.residual && !sources.draw_model && !sources.draw_case)
    throw UsageError("a band needs at least one source: measured data, parameter covariance or input uncertainty");
  if (samples < 100) throw UsageError(fmt::format("a band needs at least 100 samples, got {}", samples));
  Band band;
  band.samples = samples;
  band.seed = seed;
  const PressureBreakdown nominal = model.predict(c);
  // One run: which sources vary.
  const auto run = [&](bool residual, bool parameters, bool inputs) {
    std::mt19937_64 rng(seed);
    std::vector<double> totals;
    totals.reserve(static_cast<std::size_t>(samples));
    for (int i = 0; i < samples; ++i) {
      PressureBreakdown b;
      try {
        std::unique_ptr<PressureModel> drawn = parameters ? sources.draw_model(rng) : nullptr;
        const PressureModel& m = drawn ? *drawn : model;
        b = inputs ? m.predict(sources.draw_case(rng)) : (drawn ? m.predict(c) : nominal);
      } catch (const UsageError&) {
        ++band.failed;
        continue;
      }
      const double fixed = unscaled_of(b);
      const double ratio = residual ? sources.residual->draw_ratio(rng) : 1.0;
      totals.push_back(fixed + (b.total_pressure_Pa - fixed) * ratio);
    }
    if (totals.empty()) throw UsageError(fmt::format("model '{}' refused every drawn case of the band", model.name()));
    return percentiles(std::move(totals));
  };
  if (sources.residual) band.by_source[kSourceModelError] = run(true, false, false);
  if (sources.draw_model) band.by_source[kSourceParameters] = run(false, true, false);
  if (sources.draw_case) band.by_source[kSourceInputs] = run(false, false, true);
  band.failed = 0;
  band.total_Pa = run(bool(sources.residual), bool(sources.draw_model), bool(sources.draw_case));
  return band;
}

}  // namespace pumpsim
