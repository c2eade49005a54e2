// Synthetic measurement tables: loadable by load_measurements, exact without noise, noise of the
// asked size, reproducible by seed, and `pumpsim synth` refusing bad flags without writing.
#include <catch2/catch.hpp>
#include <string>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"
#include "tests/validation/test_diagnose_model.hpp"
#include "validation/effects/library.hpp"
#include "validation/stats.hpp"
#include "validation/synth.hpp"

using namespace pumpsim;

namespace {

SynthDesign small_design() {
  SynthDesign d;
  d.mixes = load_mixes(data_path("mixes.csv"));
  d.materials_file = data_path("materials.csv");
  d.materials = load_materials(d.materials_file);
  d.flows_m3_s = {units::m3h_to_m3s(10), units::m3h_to_m3s(20)};
  d.diameters_m = {0.1, 0.125};
  d.random_covariates = {{"fines_pct", 0.0, 10.0}};
  return d;
}

std::vector<MeasuredCase> write_and_load(const std::string& csv, const std::string& name) {
  const std::string path = "/tmp/pumpsim_test_" + name + "-" + std::to_string(::getpid()) + ".csv";
  write_file_atomic(path, csv);
  auto rows = load_measurements(path);
  std::remove(path.c_str());
  return rows;
}

}  // namespace

TEST_CASE("Synth: a noiseless table loads and reproduces the model's losses", "[synth]") {
  const testing::PlugLayerModel model;
  SynthOptions o;
  o.noise_relative = 0.0;
  o.description = "test";
  const auto rows = write_and_load(synth_measurements_csv(model, small_design(), o), "exact");
  REQUIRE(rows.size() == 9 * 2 * 2);
  for (const auto& r : rows) {
    CHECK(r.measured_Pa_per_m == Approx(first_section_loss_Pa_per_m(model, r.to_case())).epsilon(1e-8));
    CHECK(r.covariates.count("coarse_aggregate_kg_m3") == 1);
    CHECK(r.covariates.count("fines_pct") == 1);
    CHECK(r.covariates.at("fines_pct") >= 0.0);
    CHECK(r.covariates.at("fines_pct") <= 10.0);
  }
  // Row 1 is mix A1 at 10 m3/h in the 100 mm pipe, with A1's Table 4 coarse aggregate.
  CHECK(rows.front().mix_id == "A1");
  CHECK(rows.front().flow_m3_s == Approx(units::m3h_to_m3s(10)));
  CHECK(rows.front().covariates.at("coarse_aggregate_kg_m3") == Approx(1367));
}

TEST_CASE("Synth: the noise has the asked relative standard deviation", "[synth]") {
  const testing::PlugLayerModel model;
  SynthDesign d = small_design();
  d.rows = 3000;
  SynthOptions o;
  o.noise_relative = 0.05;
  o.seed = 9;
  const auto rows = write_and_load(synth_measurements_csv(model, d, o), "noise");
  REQUIRE(rows.size() == 3000);
  std::vector<double> relative;
  for (const auto& r : rows) relative.push_back(r.measured_Pa_per_m / first_section_loss_Pa_per_m(model, r.to_case()) - 1.0);
  // Standard error of a standard deviation over 3000 draws: 0.05 / sqrt(6000) = 0.00065.
  CHECK(stats::standard_deviation(relative) == Approx(0.05).margin(0.003));
  CHECK(stats::mean(relative) == Approx(0.0).margin(0.004));
}

TEST_CASE("Synth: the same seed gives the same table, another seed another", "[synth]") {
  const testing::PlugLayerModel model;
  SynthOptions a;
  a.seed = 4;
  SynthOptions b = a;
  b.seed = 5;
  CHECK(synth_measurements_csv(model, small_design(), a) == synth_measurements_csv(model, small_design(), a));
  CHECK(synth_measurements_csv(model, small_design(), a) != synth_measurements_csv(model, small_design(), b));
}

TEST_CASE("Synth: an injected effect shows in the table as its closed form", "[synth]") {
  const auto base = std::make_shared<testing::PlugLayerModel>();
  const EffectModel wall(base, make_effect("yield_wall_stress"), {5.0});
  SynthOptions o;
  o.noise_relative = 0.0;
  const auto rows = write_and_load(synth_measurements_csv(wall, small_design(), o), "wall");
  for (const auto& r : rows)
    CHECK(r.measured_Pa_per_m - first_section_loss_Pa_per_m(*base, r.to_case()) ==
          Approx(2.0 / (0.5 * r.diameter_m) * 5.0 * r.rheology.tau0_Pa).epsilon(1e-7));
}

TEST_CASE("Synth: the command refuses a wrong parameter without writing the table", "[synth]") {
  const std::string out = "/tmp/pumpsim_test_synth_refused-" + std::to_string(::getpid()) + ".csv";
  std::remove(out.c_str());
  CHECK(cli::run({"synth", "--effect", "yield_wall_stress", "--param", "cc=3", "--out", out}) == kExitUsage);
  CHECK(cli::run({"synth", "--effect", "covariate_linear", "--param", "a=0", "--param", "b=1", "--out", out}) ==
        kExitUsage);  // needs --covariate
  CHECK(cli::run({"synth", "--noise-percent", "-1", "--out", out}) == kExitUsage);
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(cli::run({"synth", "--effect", "yield_wall_stress", "--param", "c=3", "--mixes", "B1,C2", "--out", out}) ==
        kExitOk);
  CHECK(load_measurements(out).size() == 2 * 4);  // two mixes, the four default flows
  std::remove(out.c_str());
}
