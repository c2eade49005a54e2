#include "models/dem/output/time_series.hpp"

#include <fmt/format.h>
#include <stdexcept>

#include "src/io/output.hpp"

namespace pumpsim::dem {

TimeSeriesObserver::TimeSeriesObserver(std::string path, std::int64_t interval_steps)
    : path_(std::move(path)), interval_(interval_steps > 0 ? interval_steps : 1) {}

void TimeSeriesObserver::add_column(std::string name_with_unit, Column column) {
  if (!rows_.empty()) throw std::logic_error("time series: add columns before the first sample");
  names_.push_back(std::move(name_with_unit));
  columns_.push_back(std::move(column));
}

void TimeSeriesObserver::sample(const Simulation& sim) {
  std::vector<double> row{sim.time_s()};
  for (const auto& c : columns_) row.push_back(c(sim));
  rows_.push_back(std::move(row));
}

void TimeSeriesObserver::on_step(const Simulation& sim) {
  if (sim.step_count() % interval_ == 0) sample(sim);
}

void TimeSeriesObserver::on_finish(const Simulation& sim) {
  (void)sim;
  if (!path_.empty()) write_file_atomic(path_, csv());
}

std::string TimeSeriesObserver::csv() const {
  std::string out;
  for (std::size_t k = 0; k < names_.size(); ++k) out += (k ? "," : "") + names_[k];
  out += "\n";
  for (const auto& row : rows_) {
    for (std::size_t k = 0; k < row.size(); ++k) out += fmt::format("{}{:.9g}", k ? "," : "", row[k]);
    out += "\n";
  }
  return out;
}

}  // namespace pumpsim::dem
