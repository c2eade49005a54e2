// The stop criterion and the three stages of the flow (flow_stop.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "models/dem/slump/flow_stop.hpp"

using namespace pumpsim::dem;

TEST_CASE("Flow stop: rms speed from the kinetic energy", "[dem_slump]") {
  // 2 kg all at 3 m/s: E = 9 J, v = sqrt(2 * 9 / 2) = 3
  CHECK(rms_speed_m_s(9.0, 2.0) == Approx(3.0).epsilon(1e-15));
  CHECK(rms_speed_m_s(0.0, 2.0) == 0.0);
  CHECK(rms_speed_m_s(1.0, 0.0) == 0.0);
}

TEST_CASE("Flow stop: stops after the hold time below the speed, only when armed, and restarts the wait",
          "[dem_slump]") {
  FlowStopMonitor m({0.005, 0.1});
  double t = 0;
  // Slow but not armed (cone not cleared): never stops.
  for (; t < 0.5; t += 0.01) CHECK_FALSE(m.update(t, 0.001, false));
  // Armed, slow from t = 0.5: stops at the first sample at least 0.1 s later.
  bool stopped = false;
  double when = -1;
  for (; t < 1.0 && !stopped; t += 0.01) {
    stopped = m.update(t, t < 0.6 ? 0.004 : (t < 0.65 ? 0.02 : 0.001), true);
    if (stopped) when = t;
  }
  // 0.5 .. 0.6 below, 0.6 .. 0.65 above (the wait restarts), below again from 0.65: stop at 0.75.
  REQUIRE(stopped);
  CHECK(when == Approx(0.75).margin(0.011));
  CHECK(m.stopped_at_s() == when);
  CHECK(m.update(when + 1, 1.0, true));  // stays stopped
}

TEST_CASE("Flow stages: half-peak span of a Gaussian energy pulse", "[dem_slump]") {
  // E = exp(-(t - 1)^2 / (2 s^2)): E >= E_max / 2 for |t - 1| <= s sqrt(2 ln 2)
  const double s = 0.2, half = s * std::sqrt(2 * std::log(2.0));
  std::vector<double> t, e;
  for (double x = 0; x <= 3.0 + 1e-12; x += 0.001) {
    t.push_back(x);
    e.push_back(std::exp(-(x - 1) * (x - 1) / (2 * s * s)));
  }
  const FlowStages st = flow_stages(t, e, 0.2);
  REQUIRE(st.found);
  CHECK(st.peak_time_s == Approx(1.0).margin(1e-9));
  CHECK(st.peak_kinetic_energy_J == Approx(1.0));
  CHECK(st.rapid_start_s == Approx(1 - half).margin(0.0011));
  CHECK(st.rapid_end_s == Approx(1 + half).margin(0.0011));
  CHECK(st.end_s == Approx(3.0));
  CHECK(st.lift_start_s == 0.2);
  // Energy before the lift does not count: a bigger pulse at t < lift start is ignored.
  std::vector<double> e2 = e;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] < 0.1) e2[i] = 5;
  CHECK(flow_stages(t, e2, 0.2).peak_time_s == Approx(1.0).margin(1e-9));
  CHECK_FALSE(flow_stages(t, e, 5.0).found);
}
