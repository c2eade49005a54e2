// The reduced pump case end to end, short (a 0.1 m plug of ~1250 spheres, 0.25 s): the pressure
// is positive and settles, mass is conserved, nobody leaves the pipe, the piston's push equals
// the pipe's reaction over a window, the stages follow the plug.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "models/dem/pump/pump_case.hpp"

using namespace pumpsim::dem;

namespace {
const PumpResult& short_run() {
  static const PumpResult result = [] {
    PumpCaseSpec spec = default_pump_case();
    spec.setup.plug_length_m = 0.1;
    spec.setup.piston_start_m = 3.0;  // front at 3.1 m: reaches the bend at 0.1 / 0.53 = 0.189 s
    spec.startup_s = 0.05;
    spec.end_time_s = 0.25;
    spec.vtk_snapshots = 0;
    return run_pump_case(spec);
  }();
  return result;
}
struct Window {
  double piston = 0, pipe = 0, pressure = 0;
  int n = 0;
};
Window mean_over(const PumpResult& r, double t0, double t1) {
  Window w;
  for (const auto& s : r.samples)
    if (s.time_s >= t0 && s.time_s < t1) {
      w.piston += s.piston_axial_force_N;
      w.pipe += s.pipe_axial_force_N;
      w.pressure += s.piston_pressure_Pa;
      ++w.n;
    }
  if (w.n) {
    w.piston /= w.n;
    w.pipe /= w.n;
    w.pressure /= w.n;
  }
  return w;
}
}  // namespace

TEST_CASE("Pump case: the pressure on the piston is positive and settles in the horizontal pipe", "[dem_pump]") {
  const PumpResult& r = short_run();
  const Window first = mean_over(r, 0.05, 0.12), second = mean_over(r, 0.12, 0.185);
  REQUIRE(first.n > 10);
  REQUIRE(second.n > 10);
  CHECK(first.pressure > 0);
  CHECK(second.pressure > 0);
  CHECK(second.pressure == Approx(first.pressure).epsilon(0.35));
  CHECK(r.stages.pressure_Pa[0] > 0);
  CHECK(r.horizontal_loss_Pa_per_m == Approx(r.stages.pressure_Pa[0] / 0.1).epsilon(1e-12));
}

TEST_CASE("Pump case: mass is conserved and no particle leaves the pipe", "[dem_pump]") {
  const PumpResult& r = short_run();
  CHECK(r.particles > 1000);
  CHECK(r.particles_final == r.particles);
  long outside = 0;
  for (const auto& s : r.samples) outside = std::max(outside, s.particles_outside);
  CHECK(outside == 0);
}

TEST_CASE("Pump case: the piston's push equals the pipe wall's reaction over a window", "[dem_pump]") {
  // At constant piston speed the plug's momentum does not change on average, so the axial force
  // the piston puts in equals what the (horizontal) pipe takes out.
  const Window w = mean_over(short_run(), 0.05, 0.185);
  INFO("piston " << w.piston << " N, pipe " << w.pipe << " N");
  CHECK(w.piston > 0);
  CHECK(w.pipe == Approx(w.piston).epsilon(0.25));
}

TEST_CASE("Pump case: the stages follow the plug, not the clock", "[dem_pump]") {
  const PumpResult& r = short_run();
  for (const auto& s : r.samples) {
    if (s.stage == 0) CHECK(s.front_m < 3.2);
    if (s.stage == 1) CHECK(s.front_m >= 3.2);
    // the tail rides on the piston (the free front slumps forward along the pipe's floor, so the
    // front runs ahead of piston + plug length: not checked)
    if (s.time_s > 0.05) {
      CHECK(s.tail_m >= s.piston_travel_m);
      CHECK(s.tail_m - s.piston_travel_m < 0.02);
    }
  }
  CHECK(r.stages.samples[0] > 10);
  CHECK(r.stages.samples[1] > 5);
  CHECK(r.front_at_bend_s == Approx(0.1 / 0.53).epsilon(1e-12));
}

TEST_CASE("Pump case: summary.json has the fields the issue asks for", "[dem_pump]") {
  PumpCaseSpec spec = default_pump_case();
  spec.setup.plug_length_m = 0.1;
  spec.setup.piston_start_m = 3.0;
  const auto j = nlohmann::json::parse(pump_summary_json(spec, short_run()));
  for (const char* key : {"horizontal_loss_MPa_per_m", "stage_mean_pressure_MPa", "contacts", "particles", "steps",
                          "wall_time_s", "velocity_profile_axial_over_piston_speed", "wall_normal_force_share_CAP"})
    CHECK(j.contains(key));
  for (const char* stage : {"horizontal", "bend", "vertical"}) CHECK(j["stage_mean_pressure_MPa"].contains(stage));
  CHECK(j["contacts"]["horizontal"].contains("CAP-CAP"));
  CHECK(j["contacts"]["horizontal"]["CAP-pipe"].get<double>() > 0);
}
