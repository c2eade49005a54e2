// `pumpsim export liggghts`: the deck runs under Debian's LIGGGHTS 3.8 at small size and moves.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "models/dem/export/deck_parts.hpp"
#include "models/dem/export/liggghts.hpp"
#include "src/core/errors.hpp"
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
  // Travel until the front tops the vertical pipe: 3.2 + 0.5498 + 1.2 - 0.1 = 4.8498 m at 0.53 m/s = 9.1505 s,
  // plus half the 0.1 s start-up ramp
  CHECK(deck.find("to t = 9.201 s") != std::string::npos);
  CHECK(deck.find("linear/variable v_vpx v_vp0 v_vp0") != std::string::npos);
  // The lubricating layer by default: the pipe is type 4 without sliding friction, the piston keeps it
  CHECK(deck.find("fix pipe   all mesh/surface/stress file pipe.stl type 4") != std::string::npos);
  CHECK(deck.find("fix layer all addforce v_lfx v_lfy v_lfz") != std::string::npos);
  // B1: the layer's yield stress tau0_LL + c tau0 = 12.2 Pa + 33.7 x 28 Pa = 955.8 Pa (c the pump case's default),
  // eta = 2.2 Pa.s / 0.003 m = 733.333 Pa.s/m, for both classes
  CHECK(deck.find("variable tau0 atom (type==1)*955.8+(type==2)*955.8") != std::string::npos);
  CHECK(deck.find("variable eta atom (type==1)*733.333333+(type==2)*733.333333") != std::string::npos);
  // c = 0: the tribometer's layer alone
  const std::string dir0 = dir + "-c0";
  REQUIRE(run_pumpsim("export liggghts --mix B1 --speed-m-s 0.53 --plug-length-m 0.1 --bulk-yield-factor 0 --out " + dir0)
              .exit_code == 0);
  CHECK(read_text(dir0 + "/in.pump").find("variable tau0 atom (type==1)*12.2+(type==2)*12.2") != std::string::npos);
  std::filesystem::remove_all(dir0);
  const auto friction_row = [&](const std::string& text, int row) {
    const auto at = text.find("coefficientFriction peratomtypepair 4");
    std::istringstream in(text.substr(at));
    std::string line;
    for (int i = 0; i <= row; ++i) std::getline(in, line);
    return line;
  };
  CHECK(friction_row(deck, 1) == "    0.162 0.163 0.178 0 &");  // CAP: CAP-CAP, MP-CAP, piston, pipe
  CHECK(friction_row(deck, 4) == "    0 0 0 0.178");       // the pipe (with itself: never used)
  std::filesystem::remove_all(dir);
  // --wall-law coulomb: no layer, the pipe's friction is the wall's
  const auto coulomb = run_pumpsim("export liggghts --mix B1 --speed-m-s 0.53 --plug-length-m 0.1 --wall-law coulomb --out " + dir);
  REQUIRE(coulomb.exit_code == 0);
  const std::string cdeck = read_text(dir + "/in.pump");
  CHECK(cdeck.find("addforce") == std::string::npos);
  CHECK(friction_row(cdeck, 1) == "    0.162 0.163 0.178 0.178 &");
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
  std::vector<std::string> argv = {"/usr/bin/liggghts", "-in", "in.pump"};
  if (access("/usr/bin/mpirun", X_OK) == 0)
    argv.insert(argv.begin(), {"/usr/bin/mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"});
  const ProgramRun liggghts = run_program(argv, true, dir);
  const int rc = liggghts.exit_code;
  const std::string log = liggghts.out;
  INFO(log.substr(log.size() > 3000 ? log.size() - 3000 : 0));
  REQUIRE(rc == 0);
  CHECK(log.find("ERROR") == std::string::npos);
  CHECK(log.find("pumpsim: stage 1 (horizontal), 81 steps") != std::string::npos);
  const auto rows = thermo_rows(log);
  REQUIRE(rows.size() >= 3);
  // columns: step time progress atoms ke cnsum fpx fpy fpz pressure ...
  const double atoms = rows.front()[3];
  CHECK(atoms > 1000);
  CHECK(rows.back()[3] == atoms);         // nobody left the pipe
  CHECK(rows.front()[4] == 0.0);          // generated at rest
  CHECK(rows.back()[4] > 1e-3);           // ... and moving at the end (J)
  CHECK(rows.back()[0] == 81);            // all steps ran: 0.002 s / 2.49e-5 s
  CHECK(rows.back()[2] == Approx(100));   // the progress column
  CHECK(rows.back()[9] > 0);              // the particles push on the piston
  // The record the deck writes as it goes: the layer acts on the band at the wall
  const std::string rec = read_text(dir + "/post/pump.txt");
  std::istringstream rin(rec);
  std::string line, last;
  while (std::getline(rin, line))
    if (!line.empty() && line[0] != '#') last = line;
  std::istringstream cells(last);
  std::vector<double> x;
  for (double v; cells >> v;) x.push_back(v);
  REQUIRE(x.size() == 19);  // step + 18 columns (pumpsim_case.json)
  CHECK(x[0] == 80);                      // the last multiple of the 40-step record interval
  CHECK(x[11] > 100);                     // particles in the band
  // wetted area 2 pi R (s_max - s_min + patch): the 0.15 m plug, its band within a particle of its ends
  CHECK(x[12] == Approx(2 * M_PI * 0.05 * (0.15 + 0.016)).epsilon(0.08));
  CHECK(x[17] > 0);                       // the layer's viscous force (N)
  CHECK(x[13] < 0);                       // and its axial force opposes the motion (+x)
  // and back into pumpsim's summary
  const auto imp = run_pumpsim("import liggghts " + dir);
  INFO(imp.output);
  CHECK(imp.exit_code == 0);
  CHECK(read_text(dir + "/summary.json").find("\"engine\": \"LIGGGHTS 3.8\"") != std::string::npos);
  std::filesystem::remove_all(dir);
}

namespace {
// The run's record of an exported case, by hand.
void write_record(const std::string& dir, const std::string& rows) {
  std::filesystem::create_directories(dir + "/post");
  std::ofstream(dir + "/post/pump.txt") << "# Time-averaged data for fix record\n# TimeStep v_t ...\n" << rows;
}
// An exported case (no run) with a hand-made record: the piston force -F x at every row.
std::string imported_case(const std::string& dir, const std::string& rows) {
  const auto run = run_pumpsim("export liggghts --mix B1 --speed-m-s 0.5 --plug-length-m 0.1 --piston-start-m 1 "
                               "--piston-ramp-s 0 --out " + dir);
  REQUIRE(run.exit_code == 0);
  write_record(dir, rows);
  return dir;
}
// A row: step, time, piston force (fx, 0, 0), front and minus tail, contacts, pipe force, layer columns.
std::string row(int step, double t, double fx, double front) {
  return fmt::format("{} {} {} 0 0 {} -1 100 0 0 0 50 0.01 -0.5 0 0 0.6 0.2 0\n", step, t, fx, front);
}
}  // namespace

TEST_CASE("LIGGGHTS import: stage means of a hand-made record, by the piston force and the plug's position", "[dem_pump]") {
  const std::string dir = "/tmp/pumpsim-test-import-" + std::to_string(getpid());
  // pipe area pi 0.05^2 = 7.853982e-3 m2. Rows: t 0.1 start-up (excluded), 0.3 and 0.4 horizontal
  // (front 2 m < 3.2 m), 0.5 front past the bend's start with the tail still in the bend: bend stage.
  imported_case(dir, row(10, 0.1, -100, 1.2) + row(30, 0.3, -78.53982, 1.3) + row(40, 0.4, -157.07963, 1.4) +
                         row(50, 0.5, -10, 3.3));
  const auto run = run_pumpsim("import liggghts " + dir);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(read_text(dir + "/summary.json"));
  // (10000 + 20000) / 2 Pa = 0.015 MPa over the 0.1 m plug: 0.15 MPa/m
  CHECK(j["stage_mean_pressure_MPa"]["horizontal"].get<double>() == Approx(0.015).epsilon(1e-6));
  CHECK(j["horizontal_loss_MPa_per_m"].get<double>() == Approx(0.15).epsilon(1e-6));
  CHECK(j["stage_samples"]["horizontal"].get<double>() == 2);
  CHECK(j["stage_samples"]["bend"].get<double>() == 1);
  CHECK(j["contacts_particle_particle"]["horizontal"].get<double>() == 50);  // 100 / 2
  CHECK(j["peak_pressure"]["pressure_MPa"].get<double>() == Approx(0.02).epsilon(1e-6));
  CHECK(j["wall_law"]["by_stage"]["horizontal"]["yield_force_N"].get<double>() == Approx(0.6));
  std::filesystem::remove_all(dir);
}

TEST_CASE("LIGGGHTS import: a truncated or malformed record exits 3 with file:line, nothing written", "[dem_pump]") {
  const std::string dir = "/tmp/pumpsim-test-import-bad-" + std::to_string(getpid());
  imported_case(dir, row(10, 0.3, -100, 1.2) + "20 0.4 -100 0 0");  // cut mid-line
  auto run = run_pumpsim("import liggghts " + dir + " --out " + dir + "/o");
  CHECK(run.exit_code == 3);
  CHECK(run.output.find("post/pump.txt:4") != std::string::npos);
  CHECK(access((dir + "/o/summary.json").c_str(), F_OK) != 0);
  write_record(dir, row(10, 0.3, -100, 1.2) + "20 0.4 -100 0 0\n");  // too few columns (the same export)
  run = run_pumpsim("import liggghts " + dir + " --out " + dir + "/o");
  CHECK(run.exit_code == 3);
  CHECK(run.output.find("post/pump.txt:4") != std::string::npos);
  CHECK(run.output.find("expected 19 numbers") != std::string::npos);
  write_record(dir, row(10, 0.3, -100, 1.2) + "20 0.4 -1x0 0 0 2 -1 100 0 0 0 50 0.01 -0.5 0 0 0.6 0.2 0\n");
  run = run_pumpsim("import liggghts " + dir + " --out " + dir + "/o");
  CHECK(run.exit_code == 3);
  CHECK(run.output.find("expected a number, got '-1x0'") != std::string::npos);
  std::ofstream(dir + "/pumpsim_case.json") << "{\"format\": \"pumpsim liggghts export 1\",\n \"mix\": ";
  run = run_pumpsim("import liggghts " + dir + " --out " + dir + "/o");
  CHECK(run.exit_code == 3);
  CHECK(run.output.find("pumpsim_case.json:2") != std::string::npos);
  CHECK(access((dir + "/o/summary.json").c_str(), F_OK) != 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("LIGGGHTS imports: a record line's numbers are read strictly, a bad cell named with file:line", "[dem_pump]") {
  using pumpsim::InputError;
  using pumpsim::dem::numbers_of_line;
  const auto x = numbers_of_line("20 0.4 -1e-3\t7", "post/pump.txt", 4);
  REQUIRE(x.size() == 4);
  CHECK(x[0] == 20);
  CHECK(x[2] == -1e-3);
  for (const char* bad : {"20 nan 1", "20 inf 1", "20 -1x0 1", "20 0.4, 1"}) {
    INFO(bad);
    try {
      numbers_of_line(bad, "post/pump.txt", 4);
      FAIL("accepted");
    } catch (const InputError& e) {
      REQUIRE(e.diagnostics().size() == 1);
      CHECK(e.diagnostics()[0].file == "post/pump.txt");
      CHECK(e.diagnostics()[0].line == 4);
      CHECK(e.diagnostics()[0].message.find("expected a number") != std::string::npos);
    }
  }
}
