// The band around a prediction: P5 / P50 / P95 of the total pressure, from three sources, each
// alone and together, by seeded sampling (docs/estimates.md, "The band"):
//  (a) the model's own error on measured data. The log ratio log(measured / predicted) over the
//      rows of a measurement table is taken as normal (a log-normal error): mean m, standard
//      deviation s, n rows. A new case's ratio is then m + s sqrt(1 + 1/n) T, T Student's t with
//      n - 1 degrees of freedom: a prediction interval for one new observation, not a confidence
//      interval of the mean (the sqrt(1 + 1/n) and the t are the small-sample correction). The ratio
//      multiplies the pipe friction and the terms proportional to it (equivalent lengths), not the
//      lift rho g h (no model error) nor the fixed table terms (SectionResult::fixed_extra), whose
//      error the data do not measure.
//  (b) a corrected model's fitted parameters, drawn from a normal in their fit coordinates with the
//      covariance of the fit (corrected_model.json "parameter_covariance").
//  (c) the inputs' uncertainty the user gives (value +- standard deviation, normal, kept inside each
//      input's allowed range).
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "src/core/case.hpp"
#include "src/core/pressure_model.hpp"

namespace pumpsim {

// (a): the log ratio's distribution over a measurement table.
struct ResidualModel {
  int n = 0;
  double mean_log_ratio = 0;  // m = mean of log(measured / predicted)
  double sd_log_ratio = 0;    // s, with n - 1 in the denominator
  double mape_percent = 0, bias_percent = 0;  // of the same rows, for the guidance
  std::string source;         // the table's file
  int refused = 0;            // rows the model could not run (left out)
  // The predictive quantile of the ratio measured / predicted at probability p.
  double ratio_quantile(double p) const;
  // One draw of the ratio.
  double draw_ratio(std::mt19937_64& rng) const;
};
// Throws UsageError when fewer than 3 rows can be run.
ResidualModel residual_model(const PressureModel& model, const std::vector<MeasuredCase>& rows);

struct Percentiles {
  double p5 = 0, p50 = 0, p95 = 0;
};
// The 5th, 50th and 95th percentiles of the values (linear interpolation between order statistics).
Percentiles percentiles(std::vector<double> values);

// What varies in a draw. Each is optional; a source left empty does not vary.
struct BandSources {
  std::optional<ResidualModel> residual;                                          // (a)
  std::function<std::unique_ptr<PressureModel>(std::mt19937_64&)> draw_model;     // (b)
  std::function<Case(std::mt19937_64&)> draw_case;                                // (c)
};

struct Band {
  Percentiles total_Pa;                          // all sources together
  std::map<std::string, Percentiles> by_source;  // "model error", "parameters", "inputs": each alone
  int samples = 0;
  std::uint64_t seed = 0;
  int failed = 0;  // draws the model refused (left out)
};

// Samples `samples` totals for each source alone and for all together (the same seed for each).
// Throws UsageError when no source is given or every draw fails.
Band prediction_band(const PressureModel& model, const Case& c, const BandSources& sources, int samples,
                     std::uint64_t seed);

// The name of each source as Band::by_source holds it.
inline constexpr const char* kSourceModelError = "model error";
inline constexpr const char* kSourceParameters = "parameters";
inline constexpr const char* kSourceInputs = "inputs";

// A draw of a normal(mean, sd) kept inside [lo, hi] (redrawn up to 100 times, then clamped).
double draw_truncated_normal(std::mt19937_64& rng, double mean, double sd, double lo, double hi);

}  // namespace pumpsim
