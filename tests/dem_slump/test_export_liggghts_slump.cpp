// `pumpsim export liggghts-slump` / `import liggghts-slump`: the deck's contents against closed
// forms, its filling against pumpsim's generator, a tiny deck run under Debian's LIGGGHTS 3.8, and
// the import's measures and refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "models/dem/slump/slump_case.hpp"
#include "tests/dem_pump/run_pumpsim.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim::dem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<Vec3> stl_vertices(const std::string& text) {
  std::vector<Vec3> v;
  std::istringstream in(text);
  std::string word;
  while (in >> word)
    if (word == "vertex") {
      Vec3 p;
      in >> p.x >> p.y >> p.z;
      v.push_back(p);
    }
  return v;
}

// The last line of `columns` numbers in a LIGGGHTS log (its thermo table's last row).
std::vector<double> last_thermo_row(const std::string& log, std::size_t columns) {
  std::vector<double> last;
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::vector<double> row;
    for (double v; cells >> v;) row.push_back(v);
    if (row.size() == columns) last = row;
  }
  return last;
}

// The reduced case of these tests: a 0.4-scale cone (40/80/120 mm), 8 mm MP.
const std::string kSmall = "--mix B1 --cone-scale 0.4 --mp-diameter-mm 8 --shear-modulus-scale 0.01";

std::string temp_dir(const std::string& what) {
  return "/tmp/pumpsim-test-slumpdeck-" + what + "-" + std::to_string(getpid());
}

}  // namespace

TEST_CASE("LIGGGHTS slump export: materials, the strike-off at the rim, the lift at 0.06 m/s, the stop rules",
          "[dem_slump]") {
  const std::string dir = temp_dir("deck");
  const auto run = run_pumpsim("export liggghts-slump " + kSmall + " --out " + dir);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const std::string deck = read_text(dir + "/in.slump");
  const auto cj = nlohmann::json::parse(read_text(dir + "/pumpsim_case.json"));
  CHECK(deck.find("MP 8.0 mm, modulus x 0.01, seed 1") != std::string::npos);
  // E = 2 G (1 + nu) x 0.01: CAP 2 x 1.97 GPa x 1.25, MP 2 x 1.93 GPa x 1.26, steel 2 x 72.797 GPa x 1.305
  CHECK(deck.find("youngsModulus peratomtype 4.925e+07 4.8636e+07 1.9e+09\n") != std::string::npos);
  CHECK(deck.find("poissonsRatio peratomtype 0.25 0.26 0.305\n") != std::string::npos);
  // B1's friction (data/contact_parameters.csv): CAP-CAP, MP-CAP, CAP-steel; the pump deck's contact model
  CHECK(deck.find("coefficientFriction peratomtypepair 3 &\n    0.162 0.163 0.178 &\n") != std::string::npos);
  CHECK(deck.find("pair_style gran model hertz tangential history cohesion sjkr rolling_friction cdt\n") !=
        std::string::npos);
  CHECK(deck.find("meshes plate cone") != std::string::npos);
  // the strike-off: the centres above the 0.4 x 300 mm = 120 mm rim
  CHECK(deck.find("region above block INF INF INF INF 0.12 INF units box\ndelete_atoms region above\n") !=
        std::string::npos);
  // the lift: 0.06 m/s for (h + d_max) / v, d_max the gauge's column (the largest diameter)
  const double d_max = cj["gauge"]["column_m"].get<double>();
  CHECK(d_max > 0.008);
  const double t_lift = (0.12 + d_max) / 0.06;
  CHECK(cj["lift_time_s"].get<double>() == Approx(t_lift).epsilon(1e-12));
  CHECK(deck.find(fmt::format("variable vcone equal 0.06*(v_dlift>=0)*(v_dlift<{:.9g})\n", t_lift)) !=
        std::string::npos);
  CHECK(deck.find("fix lift all move/mesh mesh cone linear/variable v_vzero v_vzero v_vcone\n") != std::string::npos);
  // the stop rules, sampled every 0.01 s: settle below 0.01 m/s for 0.05 s (5 intervals) from 0.1 s;
  // flow below 0.005 m/s for 0.1 s (10 intervals)
  CHECK(deck.find("variable settle_slow equal (v_vrms<0.01)*(time>=0.09") != std::string::npos);
  CHECK(deck.find("if \"${settle_below} > 5\" then \"jump SELF settle_done\"") != std::string::npos);
  CHECK(deck.find("variable flow_slow equal (v_vrms<0.005)*(time>=0)") != std::string::npos);
  CHECK(deck.find("if \"${flow_below} > 10\" then \"jump SELF flow_done\"") != std::string::npos);
  CHECK(deck.find("thermo_modify lost ignore norm no flush yes") != std::string::npos);
  CHECK(deck.find("dump d1 all custom") != std::string::npos);
  CHECK(deck.find("write_dump all custom post/final.txt id type radius x y z\n") != std::string::npos);
  for (const char* stage : {"pumpsim: stage 1 (settle)", "pumpsim: stage 2 (strike-off at z = 0.12 m)",
                            "pumpsim: stage 3 (lift)", "pumpsim: stage 4 (flow)", "pumpsim: done"})
    CHECK(deck.find(stage) != std::string::npos);

  // cone.stl: every vertex on the frustum r(z) = R_b + (R_t - R_b) z / h, from the plate to the collar's
  // top 1.3 h, with a ring at the rim; open at both ends (no vertex on the axis)
  const auto cone = stl_vertices(read_text(dir + "/cone.stl"));
  REQUIRE(cone.size() > 100);
  double z_min = 1, z_max = -1;
  int at_rim = 0;
  for (const auto& v : cone) {
    const double r = std::hypot(v.x, v.y);
    CHECK(r == Approx(0.04 + (0.02 - 0.04) * v.z / 0.12).epsilon(1e-7));
    CHECK(r > 0.013);
    z_min = std::min(z_min, v.z);
    z_max = std::max(z_max, v.z);
    if (std::fabs(v.z - 0.12) < 1e-9) ++at_rim;
  }
  CHECK(z_min == Approx(0).margin(1e-12));
  CHECK(z_max == Approx(1.3 * 0.12).epsilon(1e-9));
  CHECK(at_rim > 0);
  CHECK(cj["fill_height_m"].get<double>() == Approx(0.156));
  // plate.stl: the 1500 mm plate at z = 0
  for (const auto& v : stl_vertices(read_text(dir + "/plate.stl"))) {
    CHECK(std::fabs(v.x) == Approx(0.75));
    CHECK(std::fabs(v.y) == Approx(0.75));
    CHECK(v.z == 0.0);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("LIGGGHTS slump export: fill.data holds pumpsim's own filling, particle for particle", "[dem_slump]") {
  const std::string dir = temp_dir("fill");
  REQUIRE(run_pumpsim("export liggghts-slump " + kSmall + " --seed 7 --out " + dir).exit_code == 0);
  SlumpSpec spec;
  spec.tables = pumpsim::testing::bundled_dem_tables();
  spec.mix_id = "B1";
  spec.reduction.mp_diameter_m = 0.008;
  spec.reduction.shear_modulus_scale = 0.01;
  spec.reduction.seed = 7;
  spec.cone = SlumpCone{}.scaled(0.4);
  const SlumpFilling filling = make_slump_filling(spec);
  const auto& spheres = filling.packing.spheres;
  REQUIRE(!spheres.empty());
  const std::string data = read_text(dir + "/fill.data");
  CHECK(data.find(fmt::format("\n{} atoms\n3 atom types\n", spheres.size())) != std::string::npos);
  const auto atoms = data.find("Atoms\n\n");
  REQUIRE(atoms != std::string::npos);
  std::istringstream in(data.substr(atoms + 7));
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream cells(line);
    long id = 0;
    int type = 0;
    double d = 0, rho = 0, x = 0, y = 0, z = 0;
    cells >> id >> type >> d >> rho >> x >> y >> z;
    REQUIRE(n < spheres.size());
    const auto& s = spheres[n];
    CHECK(id == static_cast<long>(n + 1));
    CHECK(type == (s.kind == ParticleKind::CAP ? 1 : 2));
    CHECK(d == Approx(2 * s.radius_m).epsilon(1e-8));
    CHECK(rho == Approx(s.kind == ParticleKind::CAP ? filling.ept.cap_density_kg_m3 : filling.ept.mp_density_kg_m3)
                     .epsilon(1e-5));
    CHECK(x == Approx(s.position.x).margin(1e-9));
    CHECK(z == Approx(s.position.z).margin(1e-9));
    ++n;
  }
  CHECK(n == spheres.size());
  std::filesystem::remove_all(dir);
}

TEST_CASE("LIGGGHTS slump export: a tiny deck runs under /usr/bin/liggghts, lifts the cone and imports", "[dem_slump]") {
  if (access("/usr/bin/liggghts", X_OK) != 0) {
    WARN("skipped: /usr/bin/liggghts is not installed (apt-get install liggghts)");
    return;
  }
  const std::string dir = temp_dir("run");
  // G x 1e-4 (a 10x larger step), the lift at 1 m/s, 0.05 s of settling, 0.2 s in all: about 1100 steps
  const auto exp = run_pumpsim("export liggghts-slump --mix B1 --cone-scale 0.4 --mp-diameter-mm 8 "
                               "--shear-modulus-scale 0.0001 --lift-speed-m-s 1 --settle-max-s 0.05 "
                               "--max-flow-time-s 0.2 --dump-interval-s 0.05 --out " + dir);
  INFO(exp.output);
  REQUIRE(exp.exit_code == 0);
  const auto cj = nlohmann::json::parse(read_text(dir + "/pumpsim_case.json"));
  const long generated = cj["particles"].get<long>();
  const double lift_m = 0.12 + cj["gauge"]["column_m"].get<double>();
  std::vector<std::string> argv = {"/usr/bin/liggghts", "-in", "in.slump"};
  if (access("/usr/bin/mpirun", X_OK) == 0)
    argv.insert(argv.begin(), {"/usr/bin/mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"});
  const ProgramRun liggghts = run_program(argv, true, dir);
  const std::string& log = liggghts.out;
  INFO(log.substr(log.size() > 3000 ? log.size() - 3000 : 0));
  REQUIRE(liggghts.exit_code == 0);
  CHECK(log.find("ERROR") == std::string::npos);
  CHECK(log.find("pumpsim: done") != std::string::npos);
  CHECK(log.find(fmt::format("{} atoms", generated)) != std::string::npos);  // read_data: all of the filling
  // the strike-off, and no particle lost after it
  const auto del = log.find("Deleted ");
  REQUIRE(del != std::string::npos);
  long deleted = 0, kept = 0;
  REQUIRE(std::sscanf(log.c_str() + del, "Deleted %ld atoms, new total = %ld", &deleted, &kept) == 2);
  CHECK(deleted > 0);
  CHECK(deleted + kept == generated);
  // the last thermo row: step time progress atoms ke erot vrms cone_lift ...
  const std::vector<double> last = last_thermo_row(log, 11);
  REQUIRE(last.size() == 11);
  CHECK(last[3] == kept);
  CHECK(last[7] == Approx(lift_m).epsilon(1e-6));  // the lift's distance
  CHECK(last[6] > 0);                              // the rms speed: the heap still moves a little
  // the cone's mesh as LIGGGHTS moved it (the last dump, at a multiple of the dump interval after the lift): the last cone*.stl's lowest vertex at the lift's distance
  std::int64_t best = -1;
  std::string best_path;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/post")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("cone", 0) == 0 && name.size() > 8) {
      const std::int64_t step = std::stoll(name.substr(4, name.size() - 8));
      if (step > best) best = step, best_path = e.path().string();
    }
  }
  REQUIRE(best > 0);
  double z_low = 1e9;
  for (const auto& v : stl_vertices(read_text(best_path))) z_low = std::min(z_low, v.z);
  // (within one step's travel at 1 m/s: the speed variable switches at a step)
  CHECK(z_low == Approx(lift_m).margin(1.01 * 1.0 * cj["time_step_s"].get<double>()));
  // the import: pumpsim's gauge on the final dump
  const auto imp = run_pumpsim("import liggghts-slump " + dir);
  INFO(imp.output);
  REQUIRE(imp.exit_code == 0);
  const auto j = nlohmann::json::parse(read_text(dir + "/slump_summary.json"));
  const double slump = j["slump_mm"].get<double>(), flow = j["slump_flow_mm"].get<double>();
  CHECK(std::isfinite(slump));
  CHECK(std::isfinite(flow));
  CHECK(slump > 0);
  CHECK(slump < 125);      // below the fill height
  CHECK(flow > 80);        // spread beyond the cone's 80 mm base
  CHECK(j["particles"].get<long>() == kept);
  CHECK(j["source"]["run_finished"].get<bool>());
  CHECK(j["measured"]["slump_mm"].get<double>() == 219);  // B1, Table 5
  std::filesystem::remove_all(dir);
}

namespace {
// An exported case (not run) with hand-made dumps.
std::string dump(std::int64_t step, const std::string& atoms, int n) {
  return fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n-0.77 0.77\n-0.77 0.77\n"
                     "-0.02 0.3\nITEM: ATOMS id type radius x y z \n{}",
                     step, n, atoms);
}
void write_run(const std::string& dir, const std::string& start, const std::string& final_dump) {
  std::filesystem::create_directories(dir + "/post");
  std::ofstream(dir + "/post/lift_start.txt") << start;
  if (final_dump.empty()) std::filesystem::remove(dir + "/post/final.txt");
  else std::ofstream(dir + "/post/final.txt") << final_dump;
}
}  // namespace

TEST_CASE("LIGGGHTS slump import: a hand-made run's slump, and its refusals with file:line, nothing written",
          "[dem_slump]") {
  const std::string dir = temp_dir("import");
  REQUIRE(run_pumpsim("export liggghts-slump " + kSmall + " --out " + dir).exit_code == 0);
  // one particle at the axis: its top at 0.12 m at the lift's start, 0.05 m at the end: slump 70 mm
  write_run(dir, dump(100, "1 1 0.01 0 0 0.11\n", 1), dump(900, "1 1 0.01 0 0 0.04\n", 1));
  auto run = run_pumpsim("import liggghts-slump " + dir + " --out " + dir + "/o");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto j = nlohmann::json::parse(read_text(dir + "/o/slump_summary.json"));
  CHECK(j["slump_mm"].get<double>() == Approx(70).epsilon(1e-9));
  CHECK(j["fill_height_mm"].get<double>() == Approx(120).epsilon(1e-9));
  CHECK(j["step"].get<int>() == 900);
  std::filesystem::remove_all(dir + "/o");

  const auto refused = [&](const std::string& expected_where, const std::string& expected_what) {
    const auto r = run_pumpsim("import liggghts-slump " + dir + " --out " + dir + "/o");
    INFO(r.output);
    CHECK(r.exit_code == 3);
    CHECK(r.output.find(expected_where) != std::string::npos);
    CHECK(r.output.find(expected_what) != std::string::npos);
    CHECK(access((dir + "/o/slump_summary.json").c_str(), F_OK) != 0);
  };
  const std::string good = dump(100, "1 1 0.01 0 0 0.11\n", 1);
  write_run(dir, good, dump(900, "1 1 0.01 0 0 0.04\n2 2 0.004 0.01 0", 2));  // cut mid-line
  refused("post/final.txt:11", "the last line is cut");
  write_run(dir, good, dump(900, "1 1 0.01 0 0 0.04\n2 2 0.004 0.01 0\n", 2));  // a column short
  refused("post/final.txt:11", "expected 6 numbers");
  write_run(dir, good, dump(900, "1 1 0.01 0 0 0.04\n2 2 0.004 0.0x1 0 0.01\n", 2));  // not a number
  refused("post/final.txt:11", "expected a number, got '0.0x1'");
  write_run(dir, good, dump(900, "1 1 0.01 0 0 0.04\n", 2));  // fewer atoms than announced
  refused("post/final.txt", "expected 2 atom lines");
  write_run(dir, "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n", dump(900, "1 1 0.01 0 0 0.04\n", 1));  // truncated
  refused("post/lift_start.txt:4", "expected the number of atoms");
  std::filesystem::remove(dir + "/post/lift_start.txt");  // missing
  refused("post/lift_start.txt", "cannot open the file");
  write_run(dir, good, "");  // the deck has not run: no final dump, no interval dump
  refused("post/final.txt", "the deck has not run");
  std::ofstream(dir + "/pumpsim_case.json") << "{\"format\": \"pumpsim liggghts slump export 1\",\n \"mix\": ";
  refused("pumpsim_case.json:2", "expected JSON");
  std::filesystem::remove_all(dir);
}
