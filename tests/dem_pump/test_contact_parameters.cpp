// data/contact_parameters.csv: the paper's B1 values where it prints them, the stated orders.
#include <catch2/catch.hpp>
#include <string>
#include <unistd.h>
#include <cstdio>
#include <fstream>

#include "models/dem/mix/contact_parameters.hpp"
#include "models/dem/pump/pump_setup.hpp"
#include "src/core/errors.hpp"
#include "src/io/tables.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim;
using namespace pumpsim::dem;

TEST_CASE("Contact parameters: B1 friction and every surface energy are the paper's section 3.3", "[dem_pump]") {
  const auto b1 = load_contact_parameters(data_path("contact_parameters.csv"), "B1");
  CHECK(b1[PairType::CapWall].static_friction == 0.178);
  CHECK(b1[PairType::MpCap].static_friction == 0.163);
  CHECK(b1[PairType::CapCap].static_friction == 0.162);
  CHECK(b1[PairType::MpWall].static_friction == 0.181);
  CHECK(b1[PairType::MpMp].static_friction == 0.182);
  CHECK(b1[PairType::CapWall].rolling_friction == 0.083);
  CHECK(b1[PairType::MpCap].rolling_friction == 0.063);
  CHECK(b1[PairType::CapCap].rolling_friction == 0.062);
  CHECK(b1[PairType::MpWall].rolling_friction == 0.086);
  CHECK(b1[PairType::MpMp].rolling_friction == 0.084);
  const std::vector<std::pair<std::string, double>> gamma = {
      {"A1", 0.368}, {"A2", 0.368}, {"A3", 0.369}, {"B1", 0.374}, {"B2", 0.374},
      {"B3", 0.373}, {"C1", 0.383}, {"C2", 0.384}, {"C3", 0.383}};
  for (const auto& [mix, g] : gamma) {
    const auto p = load_contact_parameters(data_path("contact_parameters.csv"), mix);
    for (PairType t : kPairTypes) CHECK(p[t].surface_energy_J_m2 == g);
  }
}

TEST_CASE("Contact parameters: assumed values keep the stated orders A > B > C and A < B < C", "[dem_pump]") {
  for (const char* n : {"1", "2", "3"}) {
    const auto a = load_contact_parameters(data_path("contact_parameters.csv"), std::string("A") + n);
    const auto b = load_contact_parameters(data_path("contact_parameters.csv"), std::string("B") + n);
    const auto c = load_contact_parameters(data_path("contact_parameters.csv"), std::string("C") + n);
    for (PairType t : kPairTypes) {
      CHECK(a[t].restitution > b[t].restitution);  // section 3.3.1
      CHECK(b[t].restitution > c[t].restitution);
      CHECK(a[t].static_friction < b[t].static_friction);  // section 3.3.3
      CHECK(b[t].static_friction < c[t].static_friction);
      CHECK(a[t].rolling_friction < b[t].rolling_friction);  // section 3.3.2
      CHECK(b[t].rolling_friction < c[t].rolling_friction);
    }
  }
}

TEST_CASE("Contact parameters: every value not from the paper is labelled assumed", "[dem_pump]") {
  std::ifstream in(data_path("contact_parameters.csv"));
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("mix_id", 0) == 0) continue;
    ++rows;
    CHECK(line.find("restitution assumed") != std::string::npos);  // Figure 12 only
    if (line.rfind("B1,", 0) != 0) CHECK(line.find("friction assumed") != std::string::npos);
  }
  CHECK(rows == 45);
}

TEST_CASE("Contact parameters: a missing pair and a bad value are reported with file and place", "[dem_pump]") {
  const std::string path = "/tmp/pumpsim-dem-pump-contact-test-" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream out(path);
    out << "mix_id,pair,restitution,static_friction,rolling_friction,surface_energy_J_m2,source\n"
           "B1,MP-MP,0.3,0.18,0.08,0.37,x\n";
  }
  try {
    load_contact_parameters(path, "B1");
    FAIL("accepted a mix with one pair");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("MP-CAP") != std::string::npos);
  }
  {
    std::ofstream out(path);
    out << "mix_id,pair,restitution,static_friction,rolling_friction,surface_energy_J_m2,source\n"
           "B1,MP-MP,1.3,0.18,0.08,0.37,x\n";
  }
  try {
    load_contact_parameters(path, "B1");
    FAIL("accepted a restitution of 1.3");
  } catch (const InputError& e) {
    REQUIRE(!e.diagnostics().empty());
    CHECK(e.diagnostics().front().line == 2);
    CHECK(e.diagnostics().front().column == 10);
  }
  std::remove(path.c_str());
}

TEST_CASE("Pump setup: --wall-surface-energy-scale scales only the two wall pairs' surface energy", "[dem_pump]") {
  PumpSetupSpec spec;
  spec.tables = pumpsim::testing::bundled_dem_tables();
  spec.plug_length_m = 0.1;  // the CI case's plug: the set-up only
  const PumpSetup table = make_pump_setup(spec);
  spec.wall_surface_energy_scale = 0.5;
  const PumpSetup half = make_pump_setup(spec);
  for (PairType t : kPairTypes) {
    const bool wall = t == PairType::MpWall || t == PairType::CapWall;
    CHECK(half.contacts[t].surface_energy_J_m2 == (wall ? 0.5 * 0.374 : 0.374));
    CHECK(half.contacts[t].static_friction == table.contacts[t].static_friction);
  }
  spec.wall_surface_energy_scale = 0;
  CHECK(make_pump_setup(spec).contacts[PairType::CapWall].surface_energy_J_m2 == 0);
}
