// Running models over measured cases.
#pragma once
#include <vector>

#include "src/core/case.hpp"
#include "src/core/pressure_model.hpp"

namespace pumpsim {

// The model's predicted loss per metre (Pa/m) for each measured row, in row order: the loss of
// the row's one-metre section (MeasuredCase::to_case). Rows run in parallel (predict is const).
std::vector<double> predict_losses(const PressureModel& model, const std::vector<MeasuredCase>& rows);

// The measured losses (Pa/m), in row order.
std::vector<double> measured_losses(const std::vector<MeasuredCase>& rows);

}  // namespace pumpsim
