// Error metrics of predictions against measurements (relative errors in percent).
#pragma once
#include <string>
#include <vector>

namespace pumpsim {

struct ErrorMetrics {
  int n = 0;
  double mape_percent = 0;     // mean |pred - meas| / meas * 100
  double bias_percent = 0;     // mean (pred - meas) / meas * 100 (signed)
  double rmse = 0;             // sqrt(mean (pred - meas)^2), in the unit of the inputs
  double max_abs_percent = 0;  // largest |pred - meas| / meas * 100
  int max_index = -1;          // which row gave it
};

// Throws std::invalid_argument when sizes differ or a measured value is zero.
ErrorMetrics error_metrics(const std::vector<double>& predicted, const std::vector<double>& measured);

double relative_error_percent(double predicted, double measured);

}  // namespace pumpsim
