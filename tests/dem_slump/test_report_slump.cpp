// The slump rows in the validation report ("Slump test (DEM)") and in diagnose (residual rows):
// metrics by hand, a residual built linear in one mix column found in that column, the two
// commands reading a table, and a bad table refused with nothing written.
#include <catch2/catch.hpp>
#include <string>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "models/dem/slump/comparison.hpp"
#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"
#include "validation/report_slump.hpp"

using namespace pumpsim;
using namespace pumpsim::dem;
using Catch::Matchers::Contains;

namespace {

// Nine mixes whose DEM result is measured x slump_factor (slump) and measured x flow_factor(mix)
// (slump-flow).
template <class FlowFactor>
std::vector<SlumpComparisonRow> nine_mix_rows(double slump_factor, FlowFactor flow_factor) {
  const auto mixes = load_mixes(data_path("mixes.csv"));
  const auto paper = load_slump_references(data_path("reference_slump.csv"));
  std::vector<SlumpComparisonRow> rows;
  for (const auto& m : mixes) {
    SlumpRunFigures run;
    run.mix_id = m.id;
    run.slump_m = *m.slump_m * slump_factor;
    run.slump_flow_m = *m.slump_flow_m * flow_factor(m);
    run.particles = 9000;
    run.mp_diameter_m = 0.008;
    run.shear_modulus_scale = 0.01;
    run.seed = 1;
    run.flow_stopped = true;
    run.provenance = "test rows";
    const auto two = comparison_rows(run, m, "mixes.csv", paper);
    rows.insert(rows.end(), two.begin(), two.end());
  }
  return rows;
}

std::vector<SlumpComparisonRow> ten_percent_high() {
  return nine_mix_rows(1.1, [](const Mix&) { return 1.0; });
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("Slump report: metrics of both DEM columns by hand", "[dem_slump]") {
  // pumpsim: every slump 10 % high, every slump-flow exact. The paper (Table 8 against Table 5):
  // slump errors +1/222, 0, -1/226, +1/219, 0, -2/224, 0, -1/215, +1/217; MAPE = mean |.|.
  const auto summary = summarize_errors(ten_percent_high());
  REQUIRE(summary.size() == 2);
  CHECK(summary[0].quantity == "slump");
  CHECK(summary[0].n == 9);
  CHECK(summary[0].pumpsim_mape_percent == Approx(10.0).epsilon(1e-9));
  CHECK(summary[0].pumpsim_bias_percent == Approx(10.0).epsilon(1e-9));
  CHECK(summary[0].pumpsim_max_abs_percent == Approx(10.0).epsilon(1e-9));
  const double paper_abs = 100.0 / 222 + 100.0 / 226 + 100.0 / 219 + 200.0 / 224 + 100.0 / 215 + 100.0 / 217;
  const double paper_signed = 100.0 / 222 - 100.0 / 226 + 100.0 / 219 - 200.0 / 224 - 100.0 / 215 + 100.0 / 217;
  CHECK(summary[0].paper_n == 9);
  CHECK(summary[0].paper_mape_percent == Approx(paper_abs / 9).epsilon(1e-9));
  CHECK(summary[0].paper_bias_percent == Approx(paper_signed / 9).epsilon(1e-9));
  CHECK(summary[0].paper_max_abs_percent == Approx(200.0 / 224).epsilon(1e-9));
  CHECK(summary[0].paper_max_mix == "B3");
  CHECK(summary[1].pumpsim_mape_percent == Approx(0.0).margin(1e-12));
}

TEST_CASE("Slump report: the section shows measured, the paper's DEM and pumpsim's DEM with errors", "[dem_slump]") {
  const std::string path = "/tmp/pumpsim_test_slump_section-" + std::to_string(::getpid()) + ".csv";
  write_file_atomic(path, comparison_csv(ten_percent_high()));
  const SlumpSection s = load_slump_section(path);
  const std::string md = slump_section_markdown(s);
  CHECK_THAT(md, Contains("## Slump test (DEM)"));
  // B1: measured 219, paper 220 (+0.457 %), pumpsim 240.9 (+10.0 %); slump-flow 549, 550, 549.
  CHECK_THAT(md, Contains("| B1 | 219 | 220 | +0.5 % | 241 | +10.0 % | 549 | 550 | +0.2 % | 549 | +0.0 % |"));
  CHECK_THAT(md, Contains("| slump | 9 | 10.00 | +10.00 | 10.0 ("));
  CHECK_THAT(md, Contains("computed by pumpsim: test rows"));
  const auto j = slump_section_json(s);
  CHECK(j["rows"].size() == 18);
  CHECK(j["rows"][0]["fills"] == 1);  // one fill a row: no range
  CHECK(j["rows"][0]["fill_range_mm"] == 0.0);
  CHECK(j["metrics"]["slump"]["pumpsim_dem"]["mape_percent"].get<double>() == Approx(10.0).margin(0.01));
  std::remove(path.c_str());
}

TEST_CASE("Slump table: a hand-edited error, a scaled cone alone and a blank paper value", "[dem_slump]") {
  const std::string path = "/tmp/pumpsim_test_slump_checks-" + std::to_string(::getpid()) + ".csv";
  std::string text = comparison_csv(ten_percent_high());
  // B1's slump error is +10.00 (240.9 against 219); claim +1.00 instead.
  const std::string b1 = "B1,slump,219.0,220.0,240.9,10.00,";
  REQUIRE(text.find(b1) != std::string::npos);
  std::string edited = text;
  edited.replace(edited.find(b1), b1.size(), "B1,slump,219.0,220.0,240.9,1.00,");
  write_file_atomic(path, edited);
  try {
    load_slump_comparison(path);
    FAIL("no error for an error column that disagrees with its row");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains(path));
    CHECK_THAT(std::string(e.what()), Contains("pumpsim_error_percent"));
    CHECK_THAT(std::string(e.what()), Contains(":10:"));  // header on line 3, B1's slump row (the 7th) on line 10
  }
  // A mix the paper has no DEM result for: blank paper cells are read as absent.
  std::string blank = text;
  blank.replace(blank.find(b1), b1.size(), "B1,slump,219.0,,240.9,10.00,");
  const std::string b1_paper_error = "10.00,0.46,";
  blank.replace(blank.find(b1_paper_error, blank.find("B1,slump")), b1_paper_error.size(), "10.00,,");
  write_file_atomic(path, blank);
  const auto rows = load_slump_comparison(path);
  CHECK_FALSE(rows[6].paper_dem_m.has_value());
  CHECK(summarize_errors(rows)[0].paper_n == 8);
  // A table of a scaled cone only is not comparable with Table 5.
  auto scaled = ten_percent_high();
  for (auto& r : scaled) r.cone_scale = 0.3;
  write_file_atomic(path, comparison_csv(scaled));
  CHECK_THROWS_AS(load_slump_section(path), InputError);
  std::remove(path.c_str());
}

TEST_CASE("Slump residuals: a residual linear in the coarse aggregate is found in that column", "[dem_slump]") {
  // slump-flow = measured x (1 - 0.0005 (coarse - 1036)): the residual (measured - DEM) / measured
  // is exactly 0.0005 (coarse - 1036), r = 1 against coarse_aggregate_kg_m3.
  const auto rows = nine_mix_rows(1.1, [](const Mix& m) { return 1 - 0.0005 * (m.kg_per_m3.coarse_aggregate - 1036); });
  const SlumpResidualAnalysis a = analyse_slump_residuals("rows", rows, 999, 1);
  REQUIRE(a.quantities.size() == 2);
  const auto& slump = a.quantities[0];
  const auto& flow = a.quantities[1];
  CHECK(slump.quantity == "slump");
  CHECK(slump.bias_percent == Approx(10.0).epsilon(1e-9));
  CHECK(slump.mape_percent == Approx(10.0).epsilon(1e-9));
  REQUIRE(flow.structure.ranked.size() >= 5);  // 5 mix columns + the series
  CHECK(flow.structure.ranked.front().name == "coarse_aggregate_kg_m3");
  CHECK(flow.structure.ranked.front().statistic == Approx(1.0).epsilon(1e-9));
  CHECK(flow.structure.ranked.front().p_adjusted < 0.01);
  REQUIRE(flow.mix_ids.front() == "A1");
  CHECK(flow.residual.front() == Approx(0.0005 * (1367 - 1036)).epsilon(1e-9));  // 0.1655
  const std::string md = slump_residual_markdown(a);
  CHECK_THAT(md, Contains("## Slump test (DEM) residuals"));
  CHECK_THAT(md, Contains("| coarse_aggregate_kg_m3 | r = +1.000 |"));
}

TEST_CASE("Slump CLI: validate and diagnose read a slump table, a bad one stops both with nothing written",
          "[dem_slump]") {
  const std::string table = "/tmp/pumpsim_test_slump_cli_table-" + std::to_string(::getpid()) + ".csv";
  const std::string out = "/tmp/pumpsim_test_slump_cli_report-" + std::to_string(::getpid()), diag = "/tmp/pumpsim_test_slump_cli_diag-" + std::to_string(::getpid());
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(diag);
  write_file_atomic(table, comparison_csv(ten_percent_high()));
  REQUIRE(cli::run({"validate", "--models", "kaplan", "--slump-table", table, "--out", out}) == kExitOk);
  const std::string md = read(out + "/report.md");
  CHECK_THAT(md, Contains("## Slump test (DEM)"));
  CHECK_THAT(md, Contains("| C3 | 217 | 218 |"));
  const auto j = nlohmann::json::parse(read(out + "/report.json"));
  CHECK(j["slump_test_dem"]["rows"].size() == 18);
  // Left out on request.
  std::filesystem::remove_all(out);
  REQUIRE(cli::run({"validate", "--models", "kaplan", "--slump-table", "none", "--out", out}) == kExitOk);
  CHECK(read(out + "/report.md").find("Slump test (DEM)") == std::string::npos);

  REQUIRE(cli::run({"diagnose", "--quiet", "--permutations", "99", "--no-pairs", "--covariate-columns", "0",
                    "--effects", "yield_wall_stress", "--slump-table", table, "--out", diag}) == kExitOk);
  CHECK_THAT(read(diag + "/diagnosis.md"), Contains("## Slump test (DEM) residuals"));
  const auto dj = nlohmann::json::parse(read(diag + "/diagnosis.json"));
  CHECK(dj["slump_test_dem"]["quantities"].size() == 2);
  CHECK(dj["slump_test_dem"]["quantities"][0]["mape_percent"].get<double>() == Approx(10.0).margin(1e-6));

  // A header without the cone_scale column: exit 3, and neither command writes its folder.
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(diag);
  std::string text = comparison_csv(ten_percent_high());
  text.replace(text.find(",cone_scale"), std::string(",cone_scale").size(), "");
  write_file_atomic(table, text);
  CHECK(cli::run({"validate", "--models", "kaplan", "--slump-table", table, "--out", out}) == kExitInput);
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(cli::run({"diagnose", "--quiet", "--slump-table", table, "--out", diag}) == kExitInput);
  CHECK_FALSE(std::filesystem::exists(diag));
  std::remove(table.c_str());
}
