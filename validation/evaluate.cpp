#include "validation/evaluate.hpp"

#include <exception>

namespace pumpsim {

std::vector<double> predict_losses(const PressureModel& model, const std::vector<MeasuredCase>& rows) {
  std::vector<double> out(rows.size(), 0.0);
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic)
  for (long i = 0; i < static_cast<long>(rows.size()); ++i) {
    try {
      const PressureBreakdown b = model.predict(rows[i].to_case());
      out[i] = b.sections.empty() ? 0.0 : b.sections.front().pressure_loss_Pa_per_m;
    } catch (...) {
#pragma omp critical
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

std::vector<double> measured_losses(const std::vector<MeasuredCase>& rows) {
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r.measured_Pa_per_m);
  return out;
}

}  // namespace pumpsim
