// The slump comparison table: rows, errors, the CSV and its checked loader.
#include <catch2/catch.hpp>
#include <string>
#include <unistd.h>
#include <cstdio>
#include <fstream>

#include "models/dem/slump/comparison.hpp"
#include "src/core/errors.hpp"
#include "src/io/tables.hpp"

using namespace pumpsim;
using namespace pumpsim::dem;

namespace {
std::vector<SlumpComparisonRow> b1_rows() {
  const auto mixes = load_mixes(data_path("mixes.csv"));
  const auto paper = load_slump_references(data_path("reference_slump.csv"));
  SlumpRunFigures run;
  run.mix_id = "B1";
  run.slump_m = 0.2;
  run.slump_flow_m = 0.5;
  run.particles = 8000;
  run.mp_diameter_m = 0.008;
  run.shear_modulus_scale = 0.01;
  run.seed = 1;
  run.flow_stopped = true;
  return comparison_rows(run, find_mix(mixes, "B1"), "mixes.csv", paper);
}
void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}
}  // namespace

TEST_CASE("Slump comparison: B1 rows hold Table 5, Table 8 and the run, with errors by hand", "[dem_slump]") {
  const auto rows = b1_rows();
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].quantity == "slump");
  CHECK(rows[0].measured_m == Approx(0.219));        // Table 5
  CHECK(*rows[0].paper_dem_m == Approx(0.220));      // Table 8
  CHECK(rows[0].pumpsim_error_percent() == Approx(100.0 * (200 - 219) / 219));  // -8.676 %
  CHECK(*rows[0].paper_dem_error_percent() == Approx(100.0 / 219));            // +0.457 %, the paper's 0.46
  CHECK(rows[1].quantity == "slump_flow");
  CHECK(rows[1].measured_m == Approx(0.549));
  CHECK(*rows[1].paper_dem_m == Approx(0.550));
  CHECK(rows[1].pumpsim_error_percent() == Approx(100.0 * (500 - 549) / 549));
  CHECK(rows[0].coarse_aggregate_kg_m3 > 0);
  CHECK(rows[0].binder_kg_m3 > 0);
  const auto summary = summarize_errors(rows);
  REQUIRE(summary.size() == 2);
  CHECK(summary[0].pumpsim_mape_percent == Approx(100.0 * 19 / 219));
  CHECK(summary[0].pumpsim_bias_percent == Approx(-100.0 * 19 / 219));
  CHECK(summary[1].paper_mape_percent == Approx(100.0 / 549));
}

TEST_CASE("Slump comparison: the CSV reads back through its schema", "[dem_slump]") {
  const auto rows = b1_rows();
  const std::string path = "/tmp/pumpsim_test_slump_table-" + std::to_string(::getpid()) + ".csv";
  write(path, comparison_csv(rows));
  const auto back = load_slump_comparison(path);
  REQUIRE(back.size() == rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CHECK(back[i].mix_id == rows[i].mix_id);
    CHECK(back[i].quantity == rows[i].quantity);
    CHECK(back[i].measured_m == Approx(rows[i].measured_m).margin(1e-4));
    CHECK(back[i].pumpsim_dem_m == Approx(rows[i].pumpsim_dem_m).margin(1e-4));
    CHECK(*back[i].paper_dem_m == Approx(*rows[i].paper_dem_m).margin(1e-4));
    CHECK(back[i].particles == rows[i].particles);
    CHECK(back[i].flow_stopped == rows[i].flow_stopped);
    CHECK(back[i].surface_energy_J_m2.value() == Approx(0.374));
  }
  std::remove(path.c_str());
}

TEST_CASE("Slump comparison: a bad cell is reported with file, line and column", "[dem_slump]") {
  const std::string path = "/tmp/pumpsim_test_slump_table_bad-" + std::to_string(::getpid()) + ".csv";
  write(path,
        "mix_id,quantity,measured_mm,paper_dem_mm,pumpsim_dem_mm,pumpsim_error_percent,paper_dem_error_percent,"
        "particles,mp_diameter_mm,shear_modulus_scale,seed,cone_scale,flow_stopped,coarse_aggregate_kg_m3,binder_kg_m3,"
        "water_kg_m3,w_c,surface_energy_J_m2,source\n"
        "B1,slump,219,220,abc,1,0.46,8000,8,0.01,1,1,1,1122,450,180,0.4,0.374,x\n");
  try {
    load_slump_comparison(path);
    FAIL("no error for a bad cell");
  } catch (const InputError& e) {
    const std::string what = e.what();
    CHECK(what.find(path) != std::string::npos);
    CHECK(what.find("pumpsim_dem_mm") != std::string::npos);
    CHECK(what.find(":2:") != std::string::npos);  // line 2
  }
  std::remove(path.c_str());
}
