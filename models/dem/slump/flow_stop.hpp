// When the slump flow has stopped, and the three stages of the flow (Hao et al. 2021, section 4.1:
// a slow start held back by inertia and cohesion, a rapid flow as the potential energy turns into
// kinetic energy, and a slowing down by the plate's friction and the cohesion until it is stable).
#pragma once
#include <vector>

namespace pumpsim::dem {

// rms speed of the particles, v = sqrt(2 E_k / M) (E_k translational + rotational).
double rms_speed_m_s(double kinetic_energy_J, double total_mass_kg);

// The flow has stopped when, once armed (the cone has cleared the concrete), the rms speed has
// stayed below `speed_m_s` for `hold_s` of simulated time.
struct FlowStopCriterion {
  double speed_m_s = 0.005;
  double hold_s = 0.1;
};

class FlowStopMonitor {
 public:
  explicit FlowStopMonitor(FlowStopCriterion criterion) : criterion_(criterion) {}
  // Feeds one sample; returns true once the flow has stopped (and stays true).
  bool update(double time_s, double rms_speed_m_s, bool armed);
  bool stopped() const { return stopped_; }
  double stopped_at_s() const { return stopped_at_; }  // time of the sample that decided it

 private:
  FlowStopCriterion criterion_;
  bool below_ = false, stopped_ = false;
  double below_since_ = 0, stopped_at_ = 0;
};

// The stages from the kinetic-energy history after the lift starts: the rapid flow is the span
// where E_k is at least `fraction` of its peak (first to last such sample); before it the slow
// start, after it the slowing down. Times are absolute (as in the history).
struct FlowStages {
  bool found = false;         // false when the history has no sample after lift_start_s
  double lift_start_s = 0;
  double rapid_start_s = 0;   // end of stage 1
  double rapid_end_s = 0;     // end of stage 2
  double end_s = 0;           // last sample (end of stage 3)
  double peak_time_s = 0;
  double peak_kinetic_energy_J = 0;
};
FlowStages flow_stages(const std::vector<double>& time_s, const std::vector<double>& kinetic_energy_J,
                       double lift_start_s, double fraction = 0.5);

}  // namespace pumpsim::dem
