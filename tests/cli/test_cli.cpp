// End to end: the pumpsim executable as a user runs it (PUMPSIM_BINARY), its exit codes, its
// JSON, and that a refused run writes nothing.
#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/run_program.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

#include "tests/cli/run_pumpsim.hpp"

namespace {
using pumpsim_test::cli_run;
using pumpsim_test::read_text;
using pumpsim_test::Run;
using pumpsim_test::write_text;
// A fresh scratch folder name (not created) under the system's temporary folder.
fs::path scratch(const std::string& name) { return pumpsim_test::scratch("pumpsim-cli-", name); }
// Copies a text file line by line; `edit` may change a line, or return false to drop it.
void copy_lines(const fs::path& from, const fs::path& to, const std::function<bool(std::string&)>& edit) {
  std::ifstream in(from);
  std::ofstream out(to);
  std::string line;
  while (std::getline(in, line))
    if (edit(line)) out << line << "\n";
}
// The required columns of a measurement table (data/README.md), for one-row test tables.
const std::string kMeasurementHeader =
    "test_id,mix_id,section,diameter_mm,flow_m3h,tau0_Pa,mu_Pas,tau0_ll_Pa,mu_ll_Pas,measured_MPa_per_m\n";
}  // namespace

TEST_CASE("CLI predict: --json parses and carries the breakdown", "[cli]") {
  const Run r = cli_run("predict --mix B1 --flow-m3h 15 --diameter-mm 100 --length-m 50 --json", false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["model"] == "kaplan");
  // 50 m x 11490.55 Pa/m (hand calculation of tests/analytical)
  CHECK(j["total_pressure_Pa"].get<double>() == Approx(50 * 11490.55).epsilon(1e-5));
  REQUIRE(j["sections"].size() == 1);
  const auto& s = j["sections"][0];
  CHECK(s["kind"] == "straight");
  CHECK(s["length_m"].get<double>() == 50.0);
  CHECK(s["regime"] == "sheared");
  CHECK(s["pressure_Pa"].get<double>() == Approx(j["total_pressure_Pa"].get<double>()));
  CHECK(s["pressure_loss_Pa_per_m"].get<double>() == Approx(11490.55).epsilon(1e-5));
}

TEST_CASE("CLI predict: a circuit with every model and the pump check", "[cli]") {
  const Run r = cli_run("predict --mix B1 --flow-m3h 15 --circuit data/circuits/pumping_test.csv "
                        "--model all --pump-max-mpa 7 --json", false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["models"].size() >= 2);
  for (const auto& m : j["models"]) {
    CHECK(m["sections"].size() == 4);
    CHECK(m["sections"][1]["kind"] == "bend");
    CHECK(m["sections"][1]["bend_Pa"].get<double>() == Approx(0.2e6));  // 180 deg by the table
    // The reach: what the pump has left after the circuit, in horizontal pipe of the main diameter.
    const double extra = m["pump"]["extra_horizontal_length_m"].get<double>();
    const double total = m["total_pressure_Pa"].get<double>();
    CHECK(extra == Approx((7e6 - total) / m["pump"]["horizontal_loss_Pa_per_m"].get<double>()));
    CHECK(m["pump"]["total_length_at_main_diameter_m"].get<double>() == Approx(extra + 59.65 + 1.0996 + 0.5498 + 3));
    CHECK(m["pump"]["enough"] == (total <= 7e6));
  }
  // The readable table names the regime and the pump's answer.
  const Run table = cli_run("predict --mix B1 --flow-m3h 15 --circuit data/circuits/pumping_test.csv --pump-max-mpa 7");
  CHECK(table.exit_code == 0);
  CHECK_THAT(table.out, Contains("sheared"));
  CHECK_THAT(table.out, Contains("more of horizontal 100 mm pipe"));
}

TEST_CASE("CLI predict: bad flags exit 2 with the reason", "[cli]") {
  Run r = cli_run("predict --mix B1 --flow-m3h fifteen --diameter-mm 100");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("--flow-m3h: expected a number"));
  r = cli_run("predict --tau0-pa 28 --mu-pas 20.1 --tau0-ll-pa 12.2 --mu-ll-pas 2.2 --flow-m3h 15 "
              "--diameter-mm 100 --model jgj");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("needs the slump"));
  r = cli_run("predict --mix Z9 --flow-m3h 15 --diameter-mm 100");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("unknown mix 'Z9'"));
  r = cli_run("predict --mix B1 --flow-m3h 15 --diameter-mm 100 --model nosuch");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("unknown model 'nosuch'"));
}

TEST_CASE("CLI validate: the main job writes the report, JSON with every model and the references", "[cli]") {
  const fs::path out = scratch("report");
  const Run r = cli_run("validate --out " + out.string());
  REQUIRE(r.exit_code == 0);
  for (const char* name : {"report.md", "report.csv", "report.json", "parity.svg", "loss_vs_flow_B1.svg"})
    CHECK(fs::exists(out / name));
  std::ifstream in(out / "report.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["models"]["kaplan"]["n"] == 18);
  CHECK(j["models"]["jgj"]["n"] == 18);
  CHECK(j["references"]["paper_calculated"]["mape_percent"].get<double>() == Approx(152.71).margin(0.005));
  CHECK(j["references"]["paper_dem"]["mape_percent"].get<double>() == Approx(4.95).margin(0.005));
  fs::remove_all(out);
}

TEST_CASE("CLI validate: a bad data file exits 3 and leaves no output folder", "[cli]") {
  const fs::path out = scratch("bad-out");
  const fs::path bad = scratch("bad.csv");
  write_text(bad, kMeasurementHeader + "T1,B1,horizontal,100,15,28,-20.1,12.2,2.2,0.0419\n");
  const Run r = cli_run("validate --data " + bad.string() + " --out " + out.string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Contains(bad.string() + ":2:"));
  CHECK_THAT(r.out, Contains("mu_Pas"));
  CHECK_FALSE(fs::exists(out));

  // A row the jgj model cannot predict (no slump) is reported as refused for jgj; the report is written.
  write_text(bad, kMeasurementHeader + "T1,B1,horizontal,100,15,28,20.1,12.2,2.2,0.0419\n");
  const Run no_slump = cli_run("validate --data " + bad.string() + " --models kaplan,jgj --out " + out.string());
  CHECK(no_slump.exit_code == 0);
  CHECK_THAT(no_slump.out, Contains("model `jgj` refused 1 of 1 rows (T1)"));
  CHECK(fs::exists(out / "report.md"));
  fs::remove_all(out);
  fs::remove(bad);
}

TEST_CASE("CLI validate: an unknown model or an --out that is a file exits 2 and writes nothing", "[cli]") {
  const fs::path out = scratch("no-model");
  Run r = cli_run("validate --models kaplan,nosuch --out " + out.string());
  CHECK(r.exit_code == 2);
  CHECK_FALSE(fs::exists(out));
  const fs::path file = scratch("a-file");
  write_text(file, "x");
  r = cli_run("validate --out " + file.string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("is not a folder"));
  fs::remove(file);
}

TEST_CASE("CLI sweep: a table over flow, and CSV plus plot with --out", "[cli]") {
  const fs::path out = scratch("sweep");
  const Run r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 40 --steps 8 --models kaplan,jgj --out " +
                        out.string(), false);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("0.01149"));  // B1 at 15 m3/h, eq. (13) in SI
  std::ifstream in(out / "sweep.csv");
  std::string header, line;
  std::getline(in, header);
  CHECK(header == "flow_m3h,kaplan_MPa_per_m,kaplan_regime,jgj_MPa_per_m");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  CHECK(rows == 8);
  CHECK(fs::exists(out / "sweep.svg"));
  fs::remove_all(out);
  const Run bad = cli_run("sweep --mix B1 --vary colour --from 1 --to 2");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.out, Contains("unknown input 'colour'"));
}

TEST_CASE("CLI help: every command of this area shows a worked example", "[cli]") {
  for (const char* command : {"predict", "validate", "sweep"}) {
    const Run r = cli_run(std::string(command) + " --help");
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Contains("examples:"));
    CHECK_THAT(r.out, Contains(std::string("pumpsim ") + command + " --"));
  }
}

TEST_CASE("CLI sweep and predict: a failing point or a bad circuit file writes nothing", "[cli]") {
  const fs::path out = scratch("sweep-bad");
  // jgj refuses slumps of 300 mm and more: the sweep stops before printing or writing anything.
  const Run r = cli_run("sweep --mix B1 --vary slump-mm --from 200 --to 320 --steps 4 --models jgj --out " +
                        out.string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("outside the formula's range"));
  CHECK_THAT(r.out, !Contains("MPa/m"));
  CHECK_FALSE(fs::exists(out));

  const fs::path circuit = scratch("circuit.csv");
  write_text(circuit,
             "section_id,kind,length_m,bend_angle_deg,bend_radius_m,rise_m,diameter_mm,label,source\n"
             "1,straight,10,,,0,100,run,test\n"
             "2,bend,5,90,0.35,0,100,elbow,test\n");  // arc of 90 deg at 0.35 m is 0.5498 m, not 5 m
  const Run p = cli_run("predict --mix B1 --flow-m3h 15 --circuit " + circuit.string());
  CHECK(p.exit_code == 3);
  CHECK_THAT(p.out, Contains(circuit.string() + ":3:"));
  CHECK_THAT(p.out, Contains("centreline arc"));
  fs::remove(circuit);
}

TEST_CASE("CLI validate: a reference at another flow than its row is located and refused", "[cli]") {
  const fs::path refs = scratch("refs.csv");
  const fs::path out = scratch("refs-out");
  copy_lines("data/reference_predictions.csv", refs, [](std::string& line) {
    if (line.rfind("B1-20,B1,20,paper_dem", 0) == 0) line.replace(0, 21, "B1-20,B1,25,paper_dem");
    return true;
  });
  const Run r = cli_run("validate --references " + refs.string() + " --out " + out.string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Contains(refs.string() + ":26:10: error: reference 'paper_dem' for test_id 'B1-20' is at 25 m3/h"));
  CHECK_FALSE(fs::exists(out));
  fs::remove(refs);
}

TEST_CASE("CLI predict: flags override the mix, and --e-mm/--k reach the model", "[cli]") {
  // B1 with tau0 = 500 Pa: tau0_LL + eta U = 401.25 Pa <= 500 Pa, plug: 40 x 401.245 = 16049.8 Pa/m
  Run r = cli_run("predict --mix B1 --tau0-pa 500 --flow-m3h 15 --diameter-mm 100 --json", false);
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["sections"][0]["regime"] == "plug");
  CHECK(j["sections"][0]["pressure_loss_Pa_per_m"].get<double>() == Approx(16049.8).epsilon(1e-5));
  // e = 1 mm: 20783 Pa/m (tests/analytical); k = 0.5 doubles U to 1.06103 m/s
  r = cli_run("predict --mix B1 --flow-m3h 15 --diameter-mm 100 --e-mm 1 --k 0.5 --json", false);
  REQUIRE(r.exit_code == 0);
  j = nlohmann::json::parse(r.out);
  CHECK(j["sections"][0]["velocity_m_s"].get<double>() == Approx(1.061033).epsilon(1e-5));
  r = cli_run("predict --mix B1 --flow-m3h 15 --diameter-mm 100 --e-mm 1 --json", false);
  j = nlohmann::json::parse(r.out);
  CHECK(j["sections"][0]["pressure_loss_Pa_per_m"].get<double>() == Approx(20783.0).epsilon(1e-4));
}

TEST_CASE("CLI predict: the lift of --mix B1 uses batch mass / absolute volume, 2325.3 kg/m3", "[cli]") {
  // The pumping-test circuit's 3 m vertical pipe: 2325.317 x 9.81 x 3 = 68434.1 Pa (not the
  // 79593 Pa of the summed Table 4 masses, 2704.5 kg/m3)
  Run r = cli_run("predict --mix B1 --flow-m3h 15 --circuit data/circuits/pumping_test.csv --json", false);
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["sections"][3]["lift_Pa"].get<double>() == Approx(68434.1).epsilon(1e-5));
  CHECK(j["warnings"].dump().find("density") == std::string::npos);  // no assumed density
  const Run table = cli_run("predict --mix B1 --flow-m3h 15 --diameter-mm 100");
  CHECK_THAT(table.out, Contains("density 2325.3 kg/m3 (Table 4 batch mass / absolute volume"));
  // --density-kg-m3 replaces it: 2400 x 9.81 x 3 = 70632 Pa
  r = cli_run("predict --mix B1 --density-kg-m3 2400 --flow-m3h 15 --circuit data/circuits/pumping_test.csv "
              "--json", false);
  REQUIRE(r.exit_code == 0);
  j = nlohmann::json::parse(r.out);
  CHECK(j["sections"][3]["lift_Pa"].get<double>() == Approx(70632.0).epsilon(1e-6));
  // A material table without the slag B1 holds is refused, naming the file.
  const fs::path materials = scratch("materials.csv");
  copy_lines("data/materials.csv", materials, [](const std::string& line) { return line.rfind("slag,", 0) != 0; });
  const Run bad = cli_run("predict --mix B1 --materials " + materials.string() +
                          " --flow-m3h 15 --diameter-mm 100");
  CHECK(bad.exit_code == 3);
  CHECK_THAT(bad.out, Contains(materials.string()));
  CHECK_THAT(bad.out, Contains("material 'slag'"));
  fs::remove(materials);
}

TEST_CASE("CLI validate: a vertical row without a density takes its mix's, with --mixes", "[cli]") {
  const fs::path data = scratch("vertical.csv");
  const fs::path out = scratch("vertical-out");
  write_text(data, kMeasurementHeader + "V1,B1,vertical,100,15,28,20.1,12.2,2.2,0.06\n");
  // One metre rising one metre: friction 11490.55 Pa + 2325.317 x 9.81 = 22811.2 Pa -> 0.034302 MPa/m
  Run r = cli_run("validate --data " + data.string() + " --models kaplan --mixes data/mixes.csv --out " +
                  out.string(), false);
  REQUIRE(r.exit_code == 0);
  const std::string md = read_text(out / "report.md");
  CHECK_THAT(md, Contains("1 vertical row(s) without density_kg_m3 (first: V1) take their mix's density"));
  CHECK_THAT(md, Contains("| V1 | B1 | vertical | 15 | 0.0600 | 0.0343 |"));
  fs::remove_all(out);
  // Without --mixes (other data than the bundled file): the assumed 2400 kg/m3, noted.
  r = cli_run("validate --data " + data.string() + " --models kaplan --out " + out.string(), false);
  REQUIRE(r.exit_code == 0);
  const std::string md2 = read_text(out / "report.md");
  CHECK_THAT(md2, Contains("assumed 2400 kg/m3"));
  CHECK_THAT(md2, Contains("| V1 | B1 | vertical | 15 | 0.0600 | 0.0350 |"));  // 11490.55 + 23544 Pa
  fs::remove_all(out);
  // --materials alone has nothing to apply to.
  r = cli_run("validate --data " + data.string() + " --materials data/materials.csv --out " + out.string());
  CHECK(r.exit_code == 2);
  CHECK_FALSE(fs::exists(out));
  fs::remove(data);
}

TEST_CASE("CLI: a stray word, an empty sweep or an empty model list exits 2 with the reason", "[cli]") {
  Run r = cli_run("predict --mix B1 --flow-m3h 15 m3/h --diameter-mm 100");  // the unit as a word
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("unexpected word 'm3/h'"));
  r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 5");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("nothing to sweep"));
  r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 40 --flow-m3h 10");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("--flow-m3h is the input being swept"));
  r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 40 --steps 2.5");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("whole number"));
  r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 40 --length-m 5");  // no length in a sweep
  CHECK(r.exit_code == 2);
  const fs::path out = scratch("no-models");
  r = cli_run("validate --models , --out " + out.string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("no model named"));
  CHECK_FALSE(fs::exists(out));
}
