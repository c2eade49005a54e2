#include "validation/metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace pumpsim {

double relative_error_percent(double predicted, double measured) {
  if (measured == 0) throw std::invalid_argument("relative error against a measured value of zero");
  return (predicted - measured) / measured * 100.0;
}

ErrorMetrics error_metrics(const std::vector<double>& predicted, const std::vector<double>& measured) {
  if (predicted.size() != measured.size())
    throw std::invalid_argument("error_metrics: predicted and measured differ in size");
  ErrorMetrics m;
  m.n = static_cast<int>(measured.size());
  if (m.n == 0) return m;
  double sum_abs = 0, sum_signed = 0, sum_sq = 0;
  for (int i = 0; i < m.n; ++i) {
    const double rel = relative_error_percent(predicted[i], measured[i]);
    sum_abs += std::abs(rel);
    sum_signed += rel;
    sum_sq += (predicted[i] - measured[i]) * (predicted[i] - measured[i]);
    if (std::abs(rel) > m.max_abs_percent || m.max_index < 0) {
      m.max_abs_percent = std::abs(rel);
      m.max_index = i;
    }
  }
  m.mape_percent = sum_abs / m.n;
  m.bias_percent = sum_signed / m.n;
  m.rmse = std::sqrt(sum_sq / m.n);
  return m;
}

}  // namespace pumpsim
