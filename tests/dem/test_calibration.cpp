// The paper's mesocalibration tests (section 2.3) in the DEM give their inputs back.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "models/dem/cases/calibration.hpp"
#include "tests/run_program.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim::dem;

namespace {
// All with the paper's glass sphere (12 mm) on its stainless-steel plate. The tilt tests' CDT
// torque flips sign at rest, which lets the sphere creep at about mu_r g dt / 0.4; with the
// paper's stiff glass (dt = 4.7e-6 s) that creep stays far below the detection threshold.
CalibrationInput paper(CalibrationTest test) {
  CalibrationInput in;
  in.particle = paper_glass(*pumpsim::testing::bundled_dem_tables());
  in.plate = paper_steel(*pumpsim::testing::bundled_dem_tables());
  in.test = test;
  return in;
}

std::string run_command(const std::string& args) { return run_pumpsim_args(words(args), false).out; }
}  // namespace

TEST_CASE("Calibration eq. 1: free fall and rebound give back e = sqrt(h/H) (paper's glass on steel)", "[dem][calibration]") {
  for (double e : {0.3, 0.6, 0.9}) {
    CalibrationInput in;  // the paper's glass and steel, 12 mm, H = 100 mm
    in.particle = paper_glass(*pumpsim::testing::bundled_dem_tables());
    in.plate = paper_steel(*pumpsim::testing::bundled_dem_tables());
    in.restitution = e;
    const auto r = run_calibration(in);
    INFO("e = " << e << ", measured " << r.measured);
    CHECK(r.measured == Approx(e).epsilon(0.02));
  }
}

TEST_CASE("Calibration eq. 2: a sphere on a slowly tilting plate rolls at tan(theta) = mu_r", "[dem][calibration]") {
  for (double mu_r : {0.05, 0.083}) {
    auto in = paper(CalibrationTest::Roll);
    in.rolling_friction = mu_r;
    const auto r = run_calibration(in);
    INFO("mu_r = " << mu_r << ", measured " << r.measured);
    CHECK(r.measured == Approx(mu_r).epsilon(0.02));
  }
}

TEST_CASE("Calibration eq. 3: a bonded triplet on a slowly tilting plate slides at tan(theta) = mu_s", "[dem][calibration]") {
  auto in = paper(CalibrationTest::Slide);
  in.static_friction = 0.178;
  const auto r = run_calibration(in);
  CHECK(r.measured == Approx(0.178).epsilon(0.02));
}

TEST_CASE("Calibration: the cohesive rolling test gives back the surface energy", "[dem][calibration]") {
  auto in = paper(CalibrationTest::Cohesion);
  in.surface_energy_J_m2 = 0.374;
  const auto r = run_calibration(in);
  CHECK(r.measured == Approx(0.374).epsilon(0.02));
}

TEST_CASE("CLI: pumpsim dem calibrate --json prints test, input and measured", "[dem][cli]") {
  const auto j = nlohmann::json::parse(run_command("dem calibrate --test drop --restitution 0.5 --json"));
  CHECK(j.at("test") == "drop");
  CHECK(j.at("input").get<double>() == Approx(0.5));
  CHECK(j.at("measured").get<double>() == Approx(0.5).epsilon(0.02));
}

TEST_CASE("CLI: pumpsim dem impact --json prints the contact figures", "[dem][cli]") {
  const auto j = nlohmann::json::parse(run_command(
      "dem impact --radius-m 0.005 --density-kg-m3 2500 --youngs-modulus-pa 5e7 --poisson 0.25 "
      "--velocity-m-s 1 --restitution 0.5 --json"));
  for (const char* key : {"contact_duration_s", "max_overlap_m", "max_force_N", "rebound_velocity_m_s", "restitution"})
    CHECK(j.contains(key));
  CHECK(j.at("restitution").get<double>() == Approx(0.5).epsilon(0.02));
  CHECK(j.at("rebound_velocity_m_s").get<double>() == Approx(0.5).epsilon(0.02));
}

TEST_CASE("CLI: bad dem input exits 2 and names the flag", "[dem][cli]") {
  CHECK(run_pumpsim_args(words("dem impact --restitution 1.5")).exit_code == 2);
  CHECK(run_pumpsim_args(words("dem calibrate --test jump")).exit_code == 2);
}

TEST_CASE("CLI: pumpsim dem impact --wall --angle-deg --json: gross sliding recoil Psi2 = Psi1 - 4 chi", "[dem][cli][oblique]") {
  // 70 deg, mu 0.3, nu 0.25: Psi1 = (6/7) tan 70 / 0.3 = 7.85, beyond gross sliding (5.33).
  const auto j = nlohmann::json::parse(run_command(
      "dem impact --wall --angle-deg 70 --friction 0.3 --youngs-modulus-pa 7e10 --velocity-m-s 0.5 --json"));
  const double chi = j.at("chi").get<double>(), psi1 = j.at("normalised_incident_angle").get<double>();
  CHECK(chi == Approx(1.5));
  CHECK(psi1 == Approx(6.0 / 7.0 * std::tan(70 * 3.14159265358979 / 180) / 0.3).epsilon(1e-9));
  CHECK(j.at("gross_sliding").get<bool>());
  CHECK(j.at("normalised_recoil_angle").get<double>() == Approx(psi1 - 4 * chi).margin(0.012));
}

TEST_CASE("CLI: pumpsim dem oblique writes the sweep table and refuses a bad flag", "[dem][cli][oblique]") {
  const std::string dir = "/tmp/pumpsim-dem-oblique-" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const std::string out = run_command("dem oblique --points 4 --out " + dir);
  CHECK_THAT(out, Catch::Contains("gross sliding from Psi1"));
  std::ifstream csv(dir + "/oblique_impact.csv");
  REQUIRE(csv.good());
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  CHECK(rows == 5);  // Psi1 = 0, 1/4, 2/4, 3/4, 4/4 of 1.6 x 4 chi
  std::filesystem::remove_all(dir);
  CHECK(run_pumpsim_args(words("dem impact --angle-deg 30")).exit_code == 2);  // --angle-deg needs --wall
}

TEST_CASE("Materials: the paper's glass, fine glass and steel come from data/materials.csv, as sections 2.1.2 and 2.3 give them",
          "[dem][calibration]") {
  // The rows' values to the last bit of the paper's numbers (E = 2 G (1 + nu)).
  const auto& tables = *pumpsim::testing::bundled_dem_tables();
  const ElasticMaterial glass = paper_glass(tables), fine = paper_fine_glass(tables), steel = paper_steel(tables);
  CHECK(glass.density_kg_m3 == 2530);
  CHECK(glass.youngs_modulus_Pa == 2 * 1.97e9 * (1 + 0.25));
  CHECK(glass.poisson_ratio == 0.25);
  CHECK(fine.density_kg_m3 == 2487);
  CHECK(fine.youngs_modulus_Pa == 2 * 1.93e9 * (1 + 0.26));
  CHECK(fine.poisson_ratio == 0.26);
  CHECK(steel.density_kg_m3 == 7750);
  CHECK(steel.youngs_modulus_Pa == 2 * 72.797e9 * (1 + 0.305));
  CHECK(steel.poisson_ratio == 0.305);
}
