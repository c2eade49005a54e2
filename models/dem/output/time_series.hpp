// A time series of named columns sampled from a running simulation, written as CSV (header names
// carry the unit, e.g. "time_s", "piston_force_N"), atomically, at finish or on demand.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "models/dem/engine/simulation.hpp"

namespace pumpsim::dem {

class TimeSeriesObserver : public Observer {
 public:
  using Column = std::function<double(const Simulation&)>;
  // Samples every `interval_steps` steps; `path` empty: keep in memory only.
  TimeSeriesObserver(std::string path, std::int64_t interval_steps);
  // Adds a column (before the first sample). "time_s" is always the first column.
  void add_column(std::string name_with_unit, Column column);
  void on_step(const Simulation& sim) override;
  bool reads_particles_after(std::int64_t step) const override { return step % interval_ == 0; }  // its samples
  void on_finish(const Simulation& sim) override;  // writes the CSV when path is set
  void sample(const Simulation& sim);               // one row now
  std::string csv() const;
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }

 private:
  std::string path_;
  std::int64_t interval_;
  std::vector<std::string> names_{"time_s"};
  std::vector<Column> columns_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace pumpsim::dem
