// End to end: the engineering estimates of docs/estimates.md (issue 18) as a user runs them: the
// band, the guidance, the domain, slump-only concretes, the circuit kinds and the reach, the
// feasibility checks, the DEM gate, and the small things of the command line.
#include <catch2/catch.hpp>
#include <sstream>

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "src/io/tables.hpp"
#include "tests/cli/run_pumpsim.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using pumpsim_test::cli_run;
using pumpsim_test::read_text;
using pumpsim_test::Run;
using pumpsim_test::write_text;

namespace {
fs::path est_scratch(const std::string& name) { return pumpsim_test::scratch("pumpsim-est-", name); }

const std::string kSiteJob = "--circuit data/circuits/site_job.csv --flow-m3h 40 --pump-max-mpa 8.5";
const std::string kStiff = "--tau0-pa 600 --mu-pas 40 --tau0-ll-pa 60 --mu-ll-pas 4 --slump-mm 180 --density-kg-m3 2400";

// A corrected model written once by `pumpsim diagnose` (kaplan + yield_wall_stress on the bundled data).
const fs::path& corrected_model() {
  static const fs::path dir = [] {
    const fs::path d = est_scratch("diag");
    const Run r = cli_run("diagnose --model kaplan --permutations 99 --out " + d.string(), false);
    REQUIRE(r.exit_code == 0);
    return d;
  }();
  static const fs::path file = dir / "corrected_model.json";
  return file;
}
}  // namespace

TEST_CASE("Estimates: every prediction carries a P5/P50/P95 band of the total and the pump share", "[cli][band]") {
  const Run r = cli_run("predict --model jgj --slump-mm 180 --density-kg-m3 2400 " + kSiteJob + " --json", false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto& band = j["band"];
  const double p5 = band["total_Pa"]["p5"], p50 = band["total_Pa"]["p50"], p95 = band["total_Pa"]["p95"];
  CHECK(p5 < p50);
  CHECK(p50 < p95);
  CHECK(band["pump_share_percent"]["p95"].get<double>() == Approx(100 * p95 / 8.5e6));
  // jgj is low on the measured data: its band lies above its raw total.
  CHECK(p50 > j["total_pressure_Pa"].get<double>());
  CHECK_THAT(band["sources"]["model error"]["method"].get<std::string>(), Contains("sqrt(1 + 1/n)"));
  CHECK(band["samples"] == 2000);
  // Seeded: the same again, another seed another band.
  const auto again = nlohmann::json::parse(
      cli_run("predict --model jgj --slump-mm 180 --density-kg-m3 2400 " + kSiteJob + " --json", false).out);
  CHECK(again["band"]["total_Pa"]["p95"].get<double>() == p95);
  const auto other = nlohmann::json::parse(
      cli_run("predict --model jgj --slump-mm 180 --density-kg-m3 2400 " + kSiteJob + " --seed 2 --json", false).out);
  CHECK(other["band"]["total_Pa"]["p95"].get<double>() != p95);
  // The text says where each part comes from.
  const Run text = cli_run("predict --model jgj --slump-mm 180+-20 --density-kg-m3 2400 " + kSiteJob);
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.out, Contains("band P5 / P50 / P95") && Contains("pump share"));
  CHECK_THAT(text.out, Contains("from model error alone") && Contains("from inputs") && Contains("log-normal"));
}

TEST_CASE("Estimates: input uncertainty as VALUE+-SD or a percent widens the band", "[cli][band]") {
  const std::string base = "predict --model kaplan --tau0-pa 600 --mu-pas 40 --mu-ll-pas 4 "
                           "--flow-m3h 40 --diameter-mm 125 --length-m 100 --json";
  const auto plain = nlohmann::json::parse(cli_run(base + " --tau0-ll-pa 60", false).out);
  CHECK_FALSE(plain["band"]["sources"].contains("inputs"));
  const auto pm = nlohmann::json::parse(cli_run(base + " --tau0-ll-pa 60+-6", false).out);
  REQUIRE(pm["band"]["sources"].contains("inputs"));
  const auto& inputs = pm["band"]["sources"]["inputs"]["total_Pa"];
  CHECK(inputs["p5"].get<double>() < plain["total_pressure_Pa"].get<double>());
  CHECK(inputs["p95"].get<double>() > plain["total_pressure_Pa"].get<double>());
  const auto pct = nlohmann::json::parse(cli_run(base + " --tau0-ll-pa 60 --rheology-sd-percent 10", false).out);
  CHECK(pct["band"]["sources"].contains("inputs"));
  CHECK(cli_run(base + " --tau0-ll-pa 60+-x").exit_code == 2);
}

TEST_CASE("Estimates: a corrected model records its domain and covariance; outside it warns, --strict-domain "
          "refuses", "[cli][domain][band]") {
  const auto saved = nlohmann::json::parse(read_text(corrected_model()));
  REQUIRE(saved.contains("domain"));
  for (const char* input : {"tau0_Pa", "mu_Pas", "tau0_ll_Pa", "mu_ll_Pas", "slump_mm", "diameter_mm", "flow_m3h",
                            "velocity_m_s"})
    CHECK(saved["domain"].contains(input));
  CHECK(saved["domain"]["diameter_mm"]["min"].get<double>() == Approx(100));
  REQUIRE(saved.contains("parameter_covariance"));
  CHECK(saved["parameter_covariance"]["matrix"][0][0].get<double>() > 0);

  const std::string model = " --model " + corrected_model().string();
  Run r = cli_run("predict" + model + " " + kStiff + " " + kSiteJob + " --json", false);
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  std::string warnings = j["warnings"].dump();
  CHECK_THAT(warnings, Contains("tau0_Pa = 600 Pa is outside"));
  CHECK_THAT(warnings, Contains("diameter_mm = 125 mm"));
  CHECK(j["domain_violations"].size() >= 5);
  CHECK(j["band"]["sources"].contains("parameters"));
  r = cli_run("predict" + model + " " + kStiff + " " + kSiteJob + " --strict-domain");
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Contains("outside its domain") && Contains("tau0_Pa"));
  // Inside: mix B1 at 15 m3/h in the test's 100 mm pipe.
  r = cli_run("predict" + model + " --mix B1 --flow-m3h 15 --diameter-mm 100 --length-m 50 --strict-domain --json", false);
  REQUIRE(r.exit_code == 0);
  j = nlohmann::json::parse(r.out);
  CHECK(j["domain_violations"].empty());
  // A file without a domain says so.
  auto old = saved;
  old.erase("domain");
  const fs::path old_file = est_scratch("old.json");
  write_text(old_file, old.dump());
  r = cli_run("predict --model " + old_file.string() + " --mix B1 --flow-m3h 15 --diameter-mm 100");
  CHECK_THAT(r.out, Contains("records no domain"));
}

TEST_CASE("Estimates: --model all ends with a summary and a recommendation", "[cli][guidance]") {
  Run r = cli_run("predict --model all " + kStiff + " " + kSiteJob);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("summary") && Contains("recommendation: "));
  CHECK_THAT(r.out, Contains("bias %") && Contains("MAPE %"));
  r = cli_run("predict --model all " + kStiff + " " + kSiteJob + " --json", false);
  auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["guidance"]["summary"].size() == 2);
  // kaplan has the lower MAPE on the bundled data (69 % against 81 %).
  CHECK(j["guidance"]["recommended"] == "kaplan");
  CHECK_THAT(j["guidance"]["reason"].get<std::string>(), Contains("bias"));
  // With the corrected model inside its domain, it is the one recommended; outside, not.
  const std::string listed = "kaplan,jgj," + corrected_model().string();
  j = nlohmann::json::parse(
      cli_run("predict --model " + listed + " --mix B1 --flow-m3h 15 --diameter-mm 100 --length-m 50 --json", false).out);
  CHECK(j["guidance"]["recommended"] == nlohmann::json(j["models"][2]["model"]));
  j = nlohmann::json::parse(cli_run("predict --model " + listed + " " + kStiff + " " + kSiteJob + " --json", false).out);
  CHECK(j["guidance"]["recommended"] == "kaplan");
  CHECK_THAT(j["guidance"]["reason"].get<std::string>(), Contains("outside its domain"));
}

TEST_CASE("Estimates: a slump-only concrete runs with jgj, kaplan refuses it with what it needs", "[cli][slump]") {
  Run r = cli_run("predict --model jgj --slump-mm 180 " + kSiteJob);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("assumed 2400 kg/m3"));  // no density: an assumed one, said
  r = cli_run("predict --model kaplan --slump-mm 180 " + kSiteJob);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("needs the concrete's rheology"));
  r = cli_run("predict --model all --slump-mm 180 --density-kg-m3 2350 " + kSiteJob + " --json", false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["models"][0]["refused"].get<std::string>().find("rheology") != std::string::npos);
  CHECK(j["models"][1].contains("total_pressure_Pa"));
  // --mix with a changed slump: the density is the mix's, and the warning says so.
  r = cli_run("predict --model jgj --mix B1 --slump-mm 180 " + kSiteJob);
  CHECK_THAT(r.out, Contains("is mix B1's") && Contains("--density-kg-m3"));
}

TEST_CASE("Estimates: the site job's circuit, its fitting rows in MPa, and the reach at the main diameter",
          "[cli][circuit]") {
  Run r = cli_run("predict --model jgj --slump-mm 180 --density-kg-m3 2400 " + kSiteJob + " --json", false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["sections"].size() == 10);
  double lift = 0, length = 0;
  for (const auto& s : j["sections"]) {
    lift += s["lift_Pa"].get<double>();
    length += s["length_m"].get<double>();
  }
  CHECK(lift == Approx(2400 * 9.81 * 35));
  CHECK(length == Approx(120 + 33 + 5 + 4 * 3.14159265 / 2));
  const auto& hose = j["sections"][9];
  CHECK(hose["kind"] == "hose");
  CHECK(hose["fitting_Pa"].get<double>() == Approx(15 * hose["friction_loss_Pa_per_m"].get<double>()));
  const auto& pump = j["pump"];
  CHECK(pump["main_diameter_m"].get<double>() == Approx(0.125));
  const double extra = pump["extra_horizontal_length_m"];
  CHECK(extra == Approx((8.5e6 - j["total_pressure_Pa"].get<double>()) / pump["horizontal_loss_Pa_per_m"].get<double>()));
  CHECK(pump["total_length_at_main_diameter_m"].get<double>() == Approx(length + extra));
  // The table keeps labels whole and shows a bend's extra loss in MPa.
  r = cli_run("predict --model jgj --slump-mm 180 --density-kg-m3 2400 " + kSiteJob);
  CHECK_THAT(r.out, Contains("90 deg bend at the top of the riser"));
  CHECK_THAT(r.out, Contains("0.1000"));  // the table's 0.1 MPa per 90 deg bend, not 0.1 / 1.57 MPa/m
  CHECK_THAT(r.out, Contains("m more of horizontal 125 mm pipe"));
}

TEST_CASE("Estimates: blockage and feasibility checks name their rule", "[cli][feasibility]") {
  Run r = cli_run("predict --model jgj --slump-mm 180 --density-kg-m3 2400 --max-aggregate-mm 45 " + kSiteJob + " --json",
                  false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  std::map<std::string, bool> passed;
  for (const auto& c : j["checks"]) {
    passed[c["name"]] = c["passed"];
    CHECK_FALSE(c["rule"].get<std::string>().empty());
  }
  CHECK_FALSE(passed.at("aggregate_size"));  // 125 / 45 = 2.8 < 3
  CHECK_FALSE(passed.at("slump_range"));     // 180 mm at 35 m: the code asks 140-160 mm
  CHECK(passed.count("pump_share") == 1);
  CHECK_THAT(j["warnings"].dump(), Contains("JGJ/T 10"));
}

namespace {
// A copy of a bundled table with B1's rows as the user's own mix Z1 (the comments and the header kept).
void write_b1_as_z1(const std::string& bundled_name, const fs::path& file) {
  std::istringstream bundled(pumpsim_test::read_text(pumpsim::data_path(bundled_name)));
  std::string line, text;
  while (std::getline(bundled, line))
    if (line.rfind("mix_id,", 0) == 0 || line.rfind("#", 0) == 0) text += line + "\n";
    else if (line.rfind("B1,", 0) == 0) text += "Z1," + line.substr(3) + "\n";
  pumpsim_test::write_text(file, text);
}
}  // namespace

TEST_CASE("Estimates: the dem model and the DEM commands are built from the user's tables, not the bundled ones",
          "[cli][dem]") {
  // Z1 exists only in the user's tables: found there, or refused saying which table lacks it.
  const fs::path dir = est_scratch("user_mixes"), mixes = dir / "mixes.csv", contacts = dir / "contacts.csv";
  fs::create_directories(dir);
  write_b1_as_z1("mixes.csv", mixes);
  write_b1_as_z1("contact_parameters.csv", contacts);
  const std::string predict = "predict --model dem --mixes " + mixes.string() + " --mix Z1 --flow-m3h 15 --diameter-mm 100";
  Run r = cli_run(predict);
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Contains("mix 'Z1' has no contact parameters"));
  // With its contact parameters the dem model takes the mix: it would run the DEM (no cached result).
  r = cli_run(predict + " --contact-parameters " + contacts.string());
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Contains("would start 1 DEM run"));
  // The DEM commands: the mix's particles from the user's table ...
  r = cli_run("mix volumes --mixes " + mixes.string() + " --mix Z1");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("Mix Z1: Excess Paste Theory"));
  // ... and a refusal naming the bundled contact table, which has no Z1.
  r = cli_run("dem pump --mixes " + mixes.string() + " --mix Z1 --speed-m-s 0.53 --out " + (dir / "pump").string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("mix 'Z1' has no rows in") && Contains("contact_parameters.csv"));
  CHECK_FALSE(fs::exists(dir / "pump"));
  fs::remove_all(dir);
}

TEST_CASE("Estimates: no surprise DEM runs; sweep takes --model-option", "[cli][dem]") {
  // B1 at 12 m3/h has no bundled result: the run is announced and refused without --run-dem.
  Run r = cli_run("predict --model dem --mix B1 --flow-m3h 12 --diameter-mm 100 --length-m 1");
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Contains("would start 1 DEM run") && Contains("--run-dem") && Contains("min"));
  r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 12 --steps 3 --models kaplan,dem");
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.out, Contains("would start 3 DEM runs"));
  r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 40 --steps 3 --models kaplan "
              "--model-option kaplan.layer_thickness_m=0.001");
  REQUIRE(r.exit_code == 0);
  const Run plain = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 40 --steps 3 --models kaplan");
  CHECK(r.out != plain.out);  // the option reached the model
  r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 40 --steps 3 --models kaplan --model-option kaplan.nosuch=1");
  CHECK(r.exit_code == 2);
}

TEST_CASE("Estimates: a sweep over flow shows the measured points the data hold", "[cli][plot]") {
  const fs::path out = est_scratch("sweep");
  Run r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 40 --steps 4 --models kaplan,jgj --out " + out.string());
  REQUIRE(r.exit_code == 0);
  const std::string gp = read_text(out / "sweep.gp");
  CHECK_THAT(gp, Contains("measured, mix B1") && Contains("pumping flow rate, m3/h"));
  CHECK_THAT(gp, Contains("0.0419"));  // B1 at 15 m3/h (Table 7)
  r = cli_run("sweep --mix B1 --vary flow-m3h --from 5 --to 40 --steps 4 --models kaplan --diameter-mm 125 --out " +
              out.string());
  REQUIRE(r.exit_code == 0);
  CHECK(read_text(out / "sweep.gp").find("measured") == std::string::npos);  // no data in a 125 mm pipe
}

TEST_CASE("Estimates: predict --out writes the circuit chart and the JSON", "[cli][plot]") {
  const fs::path out = est_scratch("chart");
  const Run r = cli_run("predict --model jgj --slump-mm 180 --density-kg-m3 2400 " + kSiteJob + " --out " + out.string());
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(out / "predict.json"));
  CHECK(fs::exists(out / "circuit_jgj.csv"));
  CHECK_THAT(read_text(out / "circuit_jgj.csv"), Contains("rubber end hose"));
  CHECK_THAT(r.out, Contains("wrote " + (out / "predict.json").string()) && !Contains(".tmp-"));
  // The folder is written whole (staged beside it, then swapped in): a file of an earlier run does not
  // survive beside the new one, and no staging folder is left.
  write_text(out / "stale.txt", "from an earlier run");
  REQUIRE(cli_run("predict --model jgj --slump-mm 180 --density-kg-m3 2400 " + kSiteJob + " --out " + out.string())
              .exit_code == 0);
  CHECK(fs::exists(out / "predict.json"));
  CHECK_FALSE(fs::exists(out / "stale.txt"));
  for (const auto& entry : fs::directory_iterator(out.parent_path()))
    CHECK(entry.path().filename().string().find("." + out.filename().string() + ".tmp-") == std::string::npos);
  fs::remove_all(out);
}

TEST_CASE("Estimates: the small things of the command line", "[cli]") {
  Run r = cli_run("--help");
  CHECK_THAT(r.out, Contains("--version"));
  r = cli_run("predict --help");
  CHECK_THAT(r.out, Contains("4 refused"));
  for (const char* command : {"predict", "validate", "sweep", "diagnose", "synth", "dem impact", "dem pump", "export liggghts",
                              "mix volumes"}) {
    r = cli_run(std::string(command) + " --help");
    CHECK(r.out.find(" arg ") == std::string::npos);
    CHECK(r.out.find(" arg (=") == std::string::npos);
  }
  r = cli_run("validate --help");
  CHECK_THAT(r.out, Contains("but dem"));
  // A prefix of a flag is not a flag.
  r = cli_run("predict --mix B1 --flow 15 --diameter-mm 100");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("unknown flag '--flow'") && Contains("--flow-m3h"));
  r = cli_run("validate --model kaplan --out /tmp/none");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Contains("did you mean --models"));
  // A ';'-separated table, a decimal comma.
  const fs::path semi = est_scratch("semi.csv");
  write_text(semi, "section_id;kind;length_m;rise_m;diameter_mm;source\n1;straight;10;0;125;x\n");
  r = cli_run("predict --model jgj --slump-mm 180 --flow-m3h 40 --circuit " + semi.string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Contains("';'-separated"));
  const fs::path comma = est_scratch("comma.csv");
  write_text(comma, "section_id,kind,length_m,rise_m,diameter_mm,source\n1,straight,10,5,0,125,x\n");
  r = cli_run("predict --model jgj --slump-mm 180 --flow-m3h 40 --circuit " + comma.string());
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Contains("decimal comma"));
}

TEST_CASE("Estimates: validate reports a row a model refuses and writes the rest", "[cli]") {
  const fs::path data = est_scratch("noslump.csv"), out = est_scratch("noslump-report");
  write_text(data, "test_id,mix_id,section,diameter_mm,flow_m3h,tau0_Pa,mu_Pas,tau0_ll_Pa,mu_ll_Pas,measured_MPa_per_m,"
                   "slump_mm,source\n"
                   "t1,B1,horizontal,100,15,28,20.1,12.2,2.2,0.0419,219,x\n"
                   "t2,B1,horizontal,100,20,28,20.1,12.2,2.2,0.0491,,x\n");
  const Run r = cli_run("validate --data " + data.string() + " --models kaplan,jgj --out " + out.string());
  REQUIRE(r.exit_code == 0);
  const std::string md = read_text(out / "report.md");
  CHECK_THAT(md, Contains("`jgj` refused 1 of 2 rows (t2)"));
}

TEST_CASE("Estimates: validate and diagnose write a self-contained report.html; plots in words, parity on log axes",
          "[cli][plot]") {
  const fs::path out = est_scratch("html");
  const Run r = cli_run("validate --models kaplan,jgj --out " + out.string());
  REQUIRE(r.exit_code == 0);
  const std::string html = read_text(out / "report.html");
  CHECK_THAT(html, Contains("<table>") && Contains("<h1>"));
  CHECK(html.find("<img") == std::string::npos);  // nothing to fetch: the plots are inline
  const std::string parity = read_text(out / "parity.gp");
  CHECK_THAT(parity, Contains("set logscale x") && Contains("measured pressure loss per metre of pipe, MPa/m"));
  if (fs::exists(out / "parity.svg")) CHECK_THAT(html, Contains("<svg"));
  const fs::path diag = corrected_model().parent_path();
  CHECK_THAT(read_text(diag / "report.html"), Contains("<h1>"));
}
