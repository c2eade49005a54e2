// `pumpsim export liggghts`: the deck runs under Debian's LIGGGHTS 3.8 at small size and moves.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "models/dem/export/liggghts.hpp"
#include "tests/dem_pump/run_pumpsim.hpp"

using namespace pumpsim::dem;

namespace {
std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
// Rows of the thermo table: lines that start with a step number after "Step" headers.
std::vector<std::vector<double>> thermo_rows(const std::string& log) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(log);
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.find("Step") != std::string::npos && line.find("Atoms") != std::string::npos) {
      in_table = true;
      continue;
    }
    if (line.rfind("Loop time", 0) == 0) in_table = false;
    if (!in_table) continue;
    std::istringstream cells(line);
    std::vector<double> row;
    double v;
    while (cells >> v) row.push_back(v);
    if (row.size() >= 5) rows.push_back(row);
  }
  return rows;
}
}  // namespace

TEST_CASE("LIGGGHTS export: sjkr energy density matches EDEM's pull-off at the JKR zero-load radius", "[dem_pump]") {
  // a0^3 = 9 pi gamma R*^2 / E*; k pi a0^2 = 1.5 pi gamma R*
  const double gamma = 0.374, rs = 0.002, es = 5e7;
  const double a0 = std::cbrt(9 * M_PI * gamma * rs * rs / es);
  const double k = sjkr_energy_density_matching_jkr(gamma, rs, es);
  CHECK(k * M_PI * a0 * a0 == Approx(1.5 * M_PI * gamma * rs).epsilon(1e-12));
  CHECK(sjkr_energy_density_matching_jkr(0.0, rs, es) == 0.0);
}

TEST_CASE("LIGGGHTS export: the default deck has the paper's 4 mm MP, real modulus and whole path", "[dem_pump]") {
  // Written, not run; a 0.1 m plug keeps the test short (the full 0.935 m plug packs ~64k spheres).
  const std::string dir = "/tmp/pumpsim-test-export-full-" + std::to_string(getpid());
  const auto run = run_pumpsim("export liggghts --mix B1 --speed-m-s 0.53 --plug-length-m 0.1 --out " + dir);
  REQUIRE(run.exit_code == 0);
  const std::string deck = read_text(dir + "/in.pump");
  CHECK(deck.find("MP 4.0 mm, modulus x 1") != std::string::npos);
  CHECK(deck.find("youngsModulus peratomtype 4.925e+09") != std::string::npos);  // 2 x 1.97 GPa x 1.25
  CHECK(deck.find("stage 2: piston turning about the bend centre") != std::string::npos);
  CHECK(deck.find("stage 3: piston up the vertical pipe") != std::string::npos);
  // Travel until the front tops the vertical pipe: 3.2 + 0.5498 + 1.2 - 0.1 = 4.8498 m at 0.53 m/s = 9.1505 s
  CHECK(deck.find("to t = 9.151 s") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("LIGGGHTS export: a small deck runs under /usr/bin/liggghts, keeps its particles and moves", "[dem_pump]") {
  if (access("/usr/bin/liggghts", X_OK) != 0) {
    WARN("skipped: /usr/bin/liggghts is not installed (apt-get install liggghts)");
    return;
  }
  const std::string dir = "/tmp/pumpsim-test-export-small-" + std::to_string(getpid());
  const auto run = run_pumpsim("export liggghts --mix B1 --speed-m-s 0.53 --out " + dir +
                               " --mp-diameter-mm 8 --shear-modulus-scale 0.01 --plug-length-m 0.15 "
                               "--end-time-s 0.002");
  REQUIRE(run.exit_code == 0);
  const ProgramRun liggghts = run_program({"/usr/bin/liggghts", "-in", "in.pump"}, true, dir);
  const int rc = liggghts.exit_code;
  const std::string log = liggghts.out;
  INFO(log.substr(log.size() > 3000 ? log.size() - 3000 : 0));
  REQUIRE(rc == 0);
  CHECK(log.find("ERROR") == std::string::npos);
  const auto rows = thermo_rows(log);
  REQUIRE(rows.size() >= 3);
  // columns: step time atoms ke cnsum fpx fpy fpz pressure ...
  const double atoms = rows.front()[2];
  CHECK(atoms > 1000);
  CHECK(rows.back()[2] == atoms);         // nobody left the pipe
  CHECK(rows.front()[3] == 0.0);          // generated at rest
  CHECK(rows.back()[3] > 1e-3);           // ... and moving at the end (J)
  CHECK(rows.back()[0] == 81);            // all steps ran: 0.002 s / 2.49e-5 s
  CHECK(rows.back()[8] > 0);              // the particles push on the piston
  std::filesystem::remove_all(dir);
}
