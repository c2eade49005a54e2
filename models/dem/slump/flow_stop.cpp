#include "models/dem/slump/flow_stop.hpp"

#include <cmath>
#include <stdexcept>

namespace pumpsim::dem {

double rms_speed_m_s(double kinetic_energy_J, double total_mass_kg) {
  if (!(total_mass_kg > 0)) return 0;
  return std::sqrt(2 * std::fmax(kinetic_energy_J, 0.0) / total_mass_kg);
}

bool FlowStopMonitor::update(double time_s, double speed, bool armed) {
  if (stopped_) return true;
  if (!armed || speed >= criterion_.speed_m_s) {
    below_ = false;
    return false;
  }
  if (!below_) {
    below_ = true;
    below_since_ = time_s;
  }
  if (time_s - below_since_ >= criterion_.hold_s) {
    stopped_ = true;
    stopped_at_ = time_s;
  }
  return stopped_;
}

FlowStages flow_stages(const std::vector<double>& t, const std::vector<double>& e, double lift_start_s,
                       double fraction) {
  if (t.size() != e.size()) throw std::invalid_argument("flow_stages: one energy per time is needed");
  FlowStages s;
  s.lift_start_s = lift_start_s;
  std::size_t first = t.size();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= lift_start_s) {
      first = i;
      break;
    }
  if (first == t.size()) return s;
  for (std::size_t i = first; i < t.size(); ++i)
    if (e[i] > s.peak_kinetic_energy_J) {
      s.peak_kinetic_energy_J = e[i];
      s.peak_time_s = t[i];
    }
  s.found = true;
  s.end_s = t.back();
  const double level = fraction * s.peak_kinetic_energy_J;
  s.rapid_start_s = s.rapid_end_s = s.peak_time_s;
  for (std::size_t i = first; i < t.size(); ++i)
    if (e[i] >= level) {
      s.rapid_start_s = t[i];
      break;
    }
  for (std::size_t i = t.size(); i-- > first;)
    if (e[i] >= level) {
      s.rapid_end_s = t[i];
      break;
    }
  return s;
}

}  // namespace pumpsim::dem
