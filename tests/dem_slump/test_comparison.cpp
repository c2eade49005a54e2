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
        "particles,mp_diameter_mm,shear_modulus_scale,seed,fills,fill_range_mm,cone_scale,flow_stopped,"
        "coarse_aggregate_kg_m3,binder_kg_m3,water_kg_m3,w_c,surface_energy_J_m2,source\n"
        "B1,slump,219,220,abc,1,0.46,8000,8,0.01,1,1,0,1,1,1122,450,180,0.4,0.374,x\n");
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

TEST_CASE("Slump comparison: the figures over fills are their mean and range, by hand", "[dem_slump]") {
  SlumpRunFigures base;
  base.mix_id = "B1";
  base.mp_diameter_m = 0.008;
  base.shear_modulus_scale = 0.01;
  // Three fills at seeds 4, 5, 6: slump 210, 220, 236 mm; slump-flow 540, 531, 555 mm.
  const std::vector<SlumpFill> fills = {{4, 0.210, 0.540, 9000, true}, {5, 0.220, 0.531, 9001, true},
                                        {6, 0.236, 0.555, 9005, false}};
  const SlumpRunFigures f = figures_over_fills(fills, base);
  CHECK(f.slump_m == Approx((0.210 + 0.220 + 0.236) / 3));  // 222 mm
  CHECK(f.slump_flow_m == Approx((0.540 + 0.531 + 0.555) / 3));  // 542 mm
  CHECK(f.slump_range_m == Approx(0.026));
  CHECK(f.slump_flow_range_m == Approx(0.024));
  CHECK(f.particles == 9002);
  CHECK(f.seed == 4);
  CHECK(f.fills == 3);
  CHECK_FALSE(f.flow_stopped);  // one fill's flow did not stop
  CHECK(f.mix_id == "B1");
  CHECK(f.mp_diameter_m == 0.008);
  // One fill: its own figures, a range of 0.
  const SlumpRunFigures one = figures_over_fills({fills[0]}, base);
  CHECK(one.slump_m == 0.210);
  CHECK(one.slump_range_m == 0);
  CHECK(one.fills == 1);
  // The rows carry the fills and each quantity's own range.
  const auto mixes = load_mixes(data_path("mixes.csv"));
  const auto paper = load_slump_references(data_path("reference_slump.csv"));
  const auto rows = comparison_rows(f, find_mix(mixes, "B1"), "mixes.csv", paper);
  CHECK(rows[0].fills == 3);
  CHECK(rows[0].fill_range_m == Approx(0.026));
  CHECK(rows[1].fill_range_m == Approx(0.024));
  CHECK(rows[0].pumpsim_error_percent() == Approx(100.0 * (222 - 219) / 219));
  // Refused: no fill, and seeds that do not follow on (a fill missing).
  CHECK_THROWS_AS(figures_over_fills({}, base), UsageError);
  CHECK_THROWS_WITH(figures_over_fills({fills[0], fills[2]}, base), Catch::Contains("fill 2 has seed 6, expected 5"));
}

TEST_CASE("Slump comparison: a row of several fills reads back; fills not whole, or a range with one fill, are refused",
          "[dem_slump]") {
  SlumpRunFigures base;
  base.mix_id = "B1";
  base.mp_diameter_m = 0.008;
  base.shear_modulus_scale = 0.01;
  const auto mixes = load_mixes(data_path("mixes.csv"));
  const auto paper = load_slump_references(data_path("reference_slump.csv"));
  const auto rows = comparison_rows(figures_over_fills({{1, 0.2, 0.5, 9000, true}, {2, 0.21, 0.52, 9000, true}}, base),
                                    find_mix(mixes, "B1"), "mixes.csv", paper);
  const std::string path = "/tmp/pumpsim_test_slump_fills-" + std::to_string(::getpid()) + ".csv";
  write(path, comparison_csv(rows));
  const auto back = load_slump_comparison(path);
  REQUIRE(back.size() == 2);
  CHECK(back[0].fills == 2);
  CHECK(back[0].fill_range_m == Approx(0.010).margin(1e-4));
  CHECK(back[1].fill_range_m == Approx(0.020).margin(1e-4));
  CHECK(back[0].pumpsim_dem_m == Approx(0.205).margin(1e-4));
  const std::string header =
      "mix_id,quantity,measured_mm,paper_dem_mm,pumpsim_dem_mm,pumpsim_error_percent,paper_dem_error_percent,"
      "particles,mp_diameter_mm,shear_modulus_scale,seed,fills,fill_range_mm,cone_scale,flow_stopped,"
      "coarse_aggregate_kg_m3,binder_kg_m3,water_kg_m3,w_c,surface_energy_J_m2,source\n";
  const auto refused = [&](const std::string& fills_cells, const std::string& expected) {
    write(path, header + "B1,slump,219,220,205,-6.39,0.46,9000,8,0.01,1," + fills_cells + ",1,1,1122,450,180,0.4,0.374,x\n");
    CHECK_THROWS_WITH(load_slump_comparison(path), Catch::Contains(expected) && Catch::Contains(path + ":2:"));
  };
  refused("1.5,10", "fills must be a whole number of fills, got 1.5");
  refused("1,10", "fill_range_mm must be 0 for a row of one fill");
  refused("0,0", "fills");  // below 1
  refused(",0", "fills");   // blank
  // A table written before fills (neither column): one fill a row.
  write(path,
        "mix_id,quantity,measured_mm,paper_dem_mm,pumpsim_dem_mm,pumpsim_error_percent,paper_dem_error_percent,"
        "particles,mp_diameter_mm,shear_modulus_scale,seed,cone_scale,flow_stopped,coarse_aggregate_kg_m3,binder_kg_m3,"
        "water_kg_m3,w_c,surface_energy_J_m2,source\n"
        "B1,slump,219,220,205,-6.39,0.46,9000,8,0.01,1,1,1,1122,450,180,0.4,0.374,x\n");
  const auto old = load_slump_comparison(path);
  REQUIRE(old.size() == 1);
  CHECK(old[0].fills == 1);
  CHECK(old[0].fill_range_m == 0);
  std::remove(path.c_str());
}
