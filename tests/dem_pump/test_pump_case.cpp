// The reduced pump case end to end, short (a 0.1 m plug of ~1250 spheres, 0.25 s): the pressure
// is positive and settles, mass is conserved, nobody leaves the pipe, the piston's push equals
// the pipe's reaction over a window, the stages follow the plug, the piston follows its start-up
// ramp; and a run the engine stops leaves its last state and partial samples, not a summary.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <filesystem>
#include <unistd.h>

#include "models/dem/pump/pump_case.hpp"
#include "tests/dem_pump/run_pumpsim.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim::dem;

namespace {
constexpr double kShortRampS = 0.02;
const PumpResult& short_run() {
  static const PumpResult result = [] {
    PumpCaseSpec spec = default_pump_case();
    spec.setup.tables = pumpsim::testing::bundled_dem_tables();
    // The Coulomb wall (the paper's): the control beside the layer's case (test_pump_layer.cpp).
    spec.setup.layer.enabled = false;
    spec.setup.reduction.shear_modulus_scale = kCoulombHorizontalShearModulusScale;  // a short plug: G x 0.03 carries it
    spec.setup.plug_length_m = 0.1;
    spec.setup.piston_start_m = 3.0;  // front at 3.1 m: reaches the bend at 0.1 / 0.53 = 0.189 s
    spec.startup_s = 0.05;
    spec.piston_ramp_s = kShortRampS;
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

// One short run, checked six ways: each check a SECTION of one test case, so ctest runs the
// 0.25 s case once (in a process of its own, the static result above is computed once).
TEST_CASE("Pump case: one short horizontal run, checked end to end", "[dem_pump]") {
  SECTION("the pressure on the piston is positive and settles in the horizontal pipe") {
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
  SECTION("mass is conserved and no particle leaves the pipe") {
    const PumpResult& r = short_run();
    CHECK(r.particles > 1000);
    CHECK(r.particles_final == r.particles);
    long outside = 0;
    for (const auto& s : r.samples) outside = std::max(outside, s.particles_outside);
    CHECK(outside == 0);
  }
  SECTION("the piston's push equals the pipe wall's reaction over a window") {
    // At constant piston speed the plug's momentum does not change on average, so the axial force
    // the piston puts in equals what the (horizontal) pipe takes out.
    const Window w = mean_over(short_run(), 0.05, 0.185);
    INFO("piston " << w.piston << " N, pipe " << w.pipe << " N");
    CHECK(w.piston > 0);
    CHECK(w.pipe == Approx(w.piston).epsilon(0.25));
  }
  SECTION("the stages follow the plug, not the clock") {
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
    // the geometry's 0.1 m / 0.53 m/s plus the ramp's lag T/2
    CHECK(r.front_at_bend_s == Approx(0.1 / 0.53 + 0.5 * kShortRampS).epsilon(1e-12));
  }
  SECTION("summary.json has the fields the issue asks for") {
    PumpCaseSpec spec = default_pump_case();
    spec.setup.tables = pumpsim::testing::bundled_dem_tables();
    spec.setup.layer.enabled = false;
    spec.setup.reduction.shear_modulus_scale = kCoulombHorizontalShearModulusScale;  // as short_run()
    spec.setup.plug_length_m = 0.1;
    spec.setup.piston_start_m = 3.0;
    const auto j = nlohmann::json::parse(pump_summary_json(spec, short_run()));
    for (const char* key : {"horizontal_loss_MPa_per_m", "stage_mean_pressure_MPa", "contacts", "particles", "steps",
                            "wall_time_s", "cpu_time_s", "velocity_profile_axial_over_piston_speed",
                            "wall_normal_force_share_CAP"})
      CHECK(j.contains(key));
    for (const char* stage : {"horizontal", "bend", "vertical"}) CHECK(j["stage_mean_pressure_MPa"].contains(stage));
    CHECK(j["contacts"]["horizontal"].contains("CAP-CAP"));
    CHECK(j["contacts"]["horizontal"]["CAP-wall"].get<double>() > 0);  // the inputs' pair names
  }
  SECTION("the piston in the simulation follows its start-up ramp") {
    const PumpResult& r = short_run();
    int in_ramp = 0;
    for (const auto& s : r.samples) {
      const double expected = s.time_s < kShortRampS ? 3.0 + 0.53 * s.time_s * s.time_s / (2 * kShortRampS)
                                                     : 3.0 + 0.53 * (s.time_s - 0.5 * kShortRampS);
      CHECK(s.piston_travel_m == Approx(expected).margin(1e-9));
      if (s.time_s > 0 && s.time_s < kShortRampS) ++in_ramp;
    }
    CHECK(in_ramp >= 5);  // samples every 2 ms inside the 20 ms ramp
  }
}

TEST_CASE("Pump case: the ramped piston travel is the integral of the ramped speed", "[dem_pump]") {
  const double v = 0.53, ramp = 0.1;
  // closed form: V t^2 / (2T) during the ramp, V (t - T/2) after it
  CHECK(ramped_piston_travel_m(0.05, v, ramp) == Approx(0.53 * 0.05 * 0.05 / 0.2).epsilon(1e-12));
  CHECK(ramped_piston_travel_m(0.1, v, ramp) == Approx(0.53 * 0.05).epsilon(1e-12));
  CHECK(ramped_piston_travel_m(0.3, v, ramp) == Approx(0.53 * 0.25).epsilon(1e-12));
  CHECK(ramped_piston_speed_m_s(0.025, v, ramp) == Approx(0.1325).epsilon(1e-12));
  CHECK(ramped_piston_speed_m_s(0.2, v, ramp) == v);
  CHECK(ramped_piston_travel_m(0.2, v, 0.0) == Approx(0.106).epsilon(1e-12));  // no ramp: V t
  // trapezoidal integral of the speed (exact for a piecewise linear speed with a node at T)
  double travel = 0;
  const int n = 3000;
  const double dt = 0.3 / n;
  for (int i = 0; i < n; ++i)
    travel += 0.5 * dt * (ramped_piston_speed_m_s(i * dt, v, ramp) + ramped_piston_speed_m_s((i + 1) * dt, v, ramp));
  CHECK(travel == Approx(ramped_piston_travel_m(0.3, v, ramp)).epsilon(1e-9));
  for (double d : {0.001, 0.0265, 0.2}) CHECK(ramped_piston_travel_m(time_to_travel_s(d, v, ramp), v, ramp) == Approx(d));
}

TEST_CASE("Pump case: a start-up ramp longer than the start-up is refused", "[dem_pump]") {
  PumpCaseSpec spec = default_pump_case();
  spec.setup.tables = pumpsim::testing::bundled_dem_tables();
  spec.startup_s = 0.05;
  spec.piston_ramp_s = 0.1;
  // The library names its parameters (`piston_ramp_s`); the CLI shows its flag (src/cli/flag_names.hpp).
  CHECK_THROWS_WITH(run_pump_case(spec), Catch::Contains("`piston_ramp_s`") && Catch::Contains("`startup_s`"));
}

TEST_CASE("Pump case: a failed run leaves the last state and partial samples, and says which flag to change",
          "[dem_pump]") {
  // Absurdly soft spheres (G x 1e-5) hit at full speed: the overlap guard stops the run at once.
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("pumpsim-dem-pump-failure-" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // outputs of an earlier (complete) run in the same folder must not survive the failure
  for (const char* stale : {"pressure.csv", "summary.json"}) std::ofstream(dir + "/" + stale) << "stale\n";
  const PumpsimRun run = run_pumpsim(
      "dem pump --mix B1 --speed-m-s 0.53 --plug-length-m 0.05 --piston-start-m 3.0 --end-time-s 0.5 "
      "--shear-modulus-scale 1e-5 --piston-ramp-s 0 --out " + dir);
  INFO(run.output);
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Catch::Contains("an overlap reached"));
  CHECK_THAT(run.output, Catch::Contains("ahead of the piston face"));
  CHECK_THAT(run.output, Catch::Contains("--shear-modulus-scale (now 1e-05"));
  CHECK_THAT(run.output, Catch::Contains("pressure.partial.csv"));
  std::ifstream vtk(dir + "/vtk/plug_failed.vtk");
  REQUIRE(vtk.good());
  std::string first_line;
  std::getline(vtk, first_line);
  CHECK_THAT(first_line, Catch::StartsWith("# vtk DataFile"));
  std::ifstream partial(dir + "/pressure.partial.csv");
  REQUIRE(partial.good());
  std::string header, row;
  std::getline(partial, header);
  CHECK_THAT(header, Catch::StartsWith("time_s,piston_travel_m,piston_pressure_Pa"));
  CHECK(static_cast<bool>(std::getline(partial, row)));  // at least the sample at t = 0
  CHECK_FALSE(std::filesystem::exists(dir + "/pressure.csv"));
  CHECK_FALSE(std::filesystem::exists(dir + "/summary.json"));
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    CHECK(entry.path().filename().string().find(".tmp-") == std::string::npos);  // no temporaries left
  std::filesystem::remove_all(dir);
}
