// Requests a DEM run cannot satisfy are refused before it starts, with exit code 4 and a message
// naming the number that was wrong and the limit it broke (models/dem/engine/limits.hpp): memory
// beyond the machine's, a time step above 0.4 x the Rayleigh time step, a particle wider than the
// pipe or the slump cone's top opening. Nothing is written.
#include <catch2/catch.hpp>
#include <filesystem>

#include "models/dem/engine/limits.hpp"
#include "models/dem/mix/mix_inputs.hpp"
#include "models/dem/mix/particle_classes.hpp"
#include "models/dem/pump/plug.hpp"
#include "src/core/errors.hpp"
#include "tests/dem_pump/run_pumpsim.hpp"

#include "tests/dem/test_checkpoint_compare.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim;
using output_compare::scratch_name;
using namespace pumpsim::dem;

namespace {
std::string fresh(const std::string& name) {
  const std::string dir = scratch_name("limits-" + name);
  std::filesystem::remove_all(dir);
  return dir;
}
const std::string kPump = "dem pump --mix B1 --speed-m-s 0.53 --plug-length-m 0.05 --piston-start-m 3.0 --end-time-s 0.002";
}  // namespace

TEST_CASE("Limits: the memory estimate counts the engine's arrays per particle and per neighbour entry", "[limits]") {
  // Hand count: 161 (Particles) + 24 (position at build) + 4 (row) + 4 walls x 48 + 24 (rebuild
  // scratch) = 405 B a particle with 1 thread; 8 entries x 2 x 52 B = 832 B; 1237 B in all.
  const MemoryEstimate one = estimate_memory(1000000, 4, 1);
  CHECK(one.per_particle_bytes == 405);
  CHECK(one.total_bytes == Approx(1.237e9).epsilon(1e-12));
  // Two threads add a force, torque and count per particle and thread: 2 x 52 B.
  CHECK(estimate_memory(1000000, 4, 2).per_particle_bytes == 405 + 104);
  CHECK_NOTHROW(check_memory(1000000, 4, 1, "the plug", "use larger particles", 1'300'000'000));
  CHECK_THROWS_WITH(check_memory(1000000, 4, 1, "the plug", "use larger particles", 1'000'000'000),
                    Catch::Contains("the plug needs 1000000 particles, about 1.2 GB") &&
                        Catch::Contains("more than this machine's memory of 1.0 GB") &&
                        Catch::Contains("use larger particles"));
  CHECK(machine_memory_bytes() > 100'000'000);  // /proc/meminfo was read
}

TEST_CASE("Limits: dem slump with more particles than the machine's memory holds is refused, exit 4", "[limits]") {
  // A 3-scale cone of 1 mm mortar particles: about 1.6e8 particles, some 180 GB.
  const std::string dir = fresh("slump-memory");
  const auto r = run_pumpsim("dem slump --mix B1 --cone-scale 3 --mp-diameter-mm 1 --quiet --out " + dir);
  CHECK(r.exit_code == kExitInfeasible);
  CHECK_THAT(r.output, Catch::Contains("refused: the slump cone's filling needs") &&
                           Catch::Contains("more than this machine's memory of"));
  CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("Limits: dem pump whose plug does not fit in memory is refused, exit 4", "[limits]") {
  // The longest plug of 1 mm mortar particles (about 1.7e7) with 256 threads' arrays: over 200 GB.
  const std::string dir = fresh("pump-memory");
  const auto r = run_pumpsim("dem pump --mix B1 --speed-m-s 0.53 --plug-length-m 3.2 --piston-start-m 0 "
                             "--mp-diameter-mm 1 --threads 256 --out " + dir);
  CHECK(r.exit_code == kExitInfeasible);
  CHECK_THAT(r.output, Catch::Contains("refused: the plug needs") && Catch::Contains("GB"));
  CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("Limits: a time step above 0.4 x the Rayleigh time step is refused with both numbers, exit 4", "[limits]") {
  const std::string dir = fresh("pump-dt");
  const auto r = run_pumpsim(kPump + " --time-step-s 1e-3 --out " + dir);
  CHECK(r.exit_code == kExitInfeasible);
  CHECK_THAT(r.output, Catch::Contains("the time step 0.001 s (--time-step-s) is above the stability limit") &&
                           Catch::Contains("x the Rayleigh time step"));
  CHECK_FALSE(std::filesystem::exists(dir + "/summary.json"));
  // Below the limit it runs, at that step.
  const auto ok = run_pumpsim(kPump + " --time-step-s 1e-5 --out " + dir);
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.output, Catch::Contains("dt 1e-05 s"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("Limits: an automatic time step with a safety factor above 0.4 is refused too", "[limits]") {
  // (`dem pump --rayleigh-safety` stops at 0.4 already; the engine-level check covers every case.)
  MaterialSet m;
  m.phases = {{"glass", 2500, 5e7, 0.25}};
  m.walls = {{"steel", 7750, 2e11, 0.3}};
  m.set_pair(0, 0, {});
  m.set_wall_pair(0, 0, {});
  for (const double safety : {0.4, 0.5}) {
    SimulationConfig cfg;
    cfg.rayleigh_safety = safety;
    Simulation sim(m, ContactModel{}, cfg);
    sim.add_particle({0, 0, 0.01}, {}, 0.004, 0);
    sim.initialize();
    CHECK(sim.time_step_s() == Approx(safety * sim.rayleigh_time_step_s()).epsilon(1e-12));
    if (safety <= kMaxTimeStepRayleighFraction) {
      CHECK_NOTHROW(check_time_step(sim));
    } else {
      CHECK_THROWS_WITH(check_time_step(sim),
                        Catch::Contains("(the automatic step, safety factor 0.5) is above the stability limit") &&
                            Catch::Contains("(50 % of it") && Catch::Contains("use a safety factor of at most 0.4"));
    }
  }
}

TEST_CASE("Limits: dem slump with a time step above the stability limit is refused, exit 4", "[limits]") {
  const std::string dir = fresh("slump-dt");
  const auto r = run_pumpsim("dem slump --mix B1 --fills 1 --cone-scale 0.3 --time-step-s 5e-3 --quiet --out " + dir);
  CHECK(r.exit_code == kExitInfeasible);
  CHECK_THAT(r.output, Catch::Contains("the time step 0.005 s (--time-step-s) is above the stability limit"));
  CHECK_FALSE(std::filesystem::exists(dir + "/summary.json"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("Limits: a slump cone whose top opening is narrower than the largest CAP is refused, exit 4", "[limits]") {
  // Scale 0.1: a 10 mm top opening; B1's largest CAP (aggregate with its paste layer) is 17.9 mm.
  const std::string dir = fresh("slump-opening");
  const auto r = run_pumpsim("dem slump --mix B1 --cone-scale 0.1 --quiet --out " + dir);
  CHECK(r.exit_code == kExitInfeasible);
  CHECK_THAT(r.output, Catch::Contains("does not pass the slump cone's top opening of 10.0 mm") &&
                           Catch::Contains("CAP"));
  CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("Limits: a pipe narrower than the largest CAP with its paste layer is refused by the plug generator",
          "[limits]") {
  const auto classes = particle_classes(excess_paste_of(pumpsim::testing::bundled_dem_tables()->mix_inputs("B1")), 0.008);
  std::size_t k_largest = 0;
  for (std::size_t k = 0; k < classes.size(); ++k)
    if (classes[k].diameter_m > classes[k_largest].diameter_m) k_largest = k;
  const double largest = classes[k_largest].diameter_m;
  PlugSpec spec;
  spec.classes = classes;
  spec.length_m = 0.3;
  spec.pipe_radius_m = 0.45 * largest;  // the pipe's diameter is 0.9 x the largest particle
  spec.counts = particle_counts(classes, 0.3 * 3.14159 * spec.pipe_radius_m * spec.pipe_radius_m * 0.3);
  spec.counts[k_largest] = std::max(1L, spec.counts[k_largest]);
  CHECK_THROWS_AS(generate_plug(spec), InfeasibleError);
  CHECK_THROWS_WITH(generate_plug(spec), Catch::Contains("particle does not fit a plug of"));
  // And the named check the cases use for openings gives both diameters.
  CHECK_THROWS_WITH(check_fits_opening(0.0179, "a CAP", 0.0160, "the pipe"),
                    Catch::Contains("a CAP of 17.9 mm does not pass the pipe of 16.0 mm"));
  CHECK_NOTHROW(check_fits_opening(0.0179, "a CAP", 0.100, "the pipe"));
}
