// A batch of slump runs (`pumpsim dem slump --mix B1,A2`) stopped in its second mix and continued by
// `pumpsim dem resume`: the finished first mix is read back from slump_table.csv, not run again,
// the second continues from its checkpoint, and the batch's outputs (the rows of slump_table.csv,
// each mix's folder) are the uninterrupted batch's bit for bit (a row read back keeps the errors
// the table stored). And a mix of two fills (the default): its outputs, and stopped in its second
// fill, the first read back from its summary.json. The smallest cone the slump tests use.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <utility>
#include <vector>

#include "models/dem/output/checkpoint.hpp"
#include "models/dem/slump/comparison.hpp"
#include "src/core/errors.hpp"
#include "tests/dem/test_checkpoint_compare.hpp"

using namespace output_compare;

namespace {

// The settings of the checkpoint and determinism tests (a 0.3-scale cone, a soft material, a short
// flow), for two mixes: A2 settles longer than B1, so it runs more steps.
const std::string kBatch =
    "dem slump --mix B1,A2 --fills 1 --cone-scale 0.3 --shear-modulus-scale 0.001 --max-flow-time-s 0.2 "
    "--lift-speed-m-s 0.12 --snapshot-interval-s 0.1 --quiet --threads 1";

std::int64_t steps_of(const std::string& mix_dir) {
  return nlohmann::json::parse(read_file(mix_dir + "/summary.json")).at("steps").get<std::int64_t>();
}

// A step the run in `first_dir` never reaches (it ends before) and the one in `second_dir` does:
// half-way between their last steps.
std::int64_t step_only_second_reaches(const std::string& first_dir, const std::string& second_dir) {
  const std::int64_t first = steps_of(first_dir), second = steps_of(second_dir);
  REQUIRE(second > first + 100);
  return (first + second) / 2;
}

// The first session: `command` into `dir`, stopped at `step` (exit: interrupted).
PumpsimRun stopped_at(const std::string& command, const std::string& dir, std::int64_t step) {
  auto r = run_pumpsim(command + " --out " + dir + " --stop-at-step " + std::to_string(step));
  REQUIRE(r.exit_code == pumpsim::kExitInterrupted);
  return r;
}

// The outputs of a mix of two fills in `out`: each fill's files in seed-1 and seed-2 (their seeds,
// their own heaps), fills.json and the table holding their mean and range.
void check_two_fills(const std::string& out) {
  for (const char* f : {"slump_table.csv", "slump_table.md", "fills.json"})
    CHECK(std::filesystem::exists(out + "/" + f));
  std::vector<nlohmann::json> summaries;
  for (const char* fill : {"/seed-1/", "/seed-2/"}) {
    for (const char* f : {"summary.json", "history.csv", "profile.csv", "profile.svg", "history.svg", "energy.svg",
                          "spread.csv", "spread.svg", "vtk/slump_final.vtk"})
      CHECK(std::filesystem::exists(out + fill + f));
    summaries.push_back(nlohmann::json::parse(read_file(out + fill + "summary.json")));
  }
  CHECK(summaries[0]["reduction"]["seed"] == 1);
  CHECK(summaries[1]["reduction"]["seed"] == 2);
  // Two packings: different fills, so different heaps.
  CHECK(summaries[0]["slump_mm"].get<double>() != summaries[1]["slump_mm"].get<double>());
  const auto rows = pumpsim::dem::load_slump_comparison(out + "/slump_table.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].mix_id == "B1");
  CHECK(rows[0].fills == 2);
  CHECK(rows[0].seed == 1);
  CHECK_THAT(rows[0].source, Catch::Contains("the mean of 2 fills, seeds 1-2"));
  // The table's value (to its 0.1 mm) is the mean of the fills', its range their difference.
  const auto fills = nlohmann::json::parse(read_file(out + "/fills.json"));
  REQUIRE(fills["fills"].size() == 2);
  for (const auto& [row, key] : {std::pair{0, "slump_mm"}, std::pair{1, "slump_flow_mm"}}) {
    const double a = summaries[0][key].get<double>(), b = summaries[1][key].get<double>();
    CHECK(1e3 * rows[row].pumpsim_dem_m == Approx(0.5 * (a + b)).margin(0.05));
    CHECK(1e3 * rows[row].fill_range_m == Approx(std::fabs(a - b)).margin(0.05));
    CHECK(fills[key].get<double>() == Approx(0.5 * (a + b)));
    CHECK(fills["fills"][1][key].get<double>() == b);
  }
  for (const char* key : {"largest_diameter_mm", "perpendicular_diameter_mm", "diameters_within_50_mm"})
    CHECK(fills["fills"][0][key] == summaries[0][key]);
}

// The rows of a slump table (comment and header lines left out), the output folder's name replaced.
std::vector<std::string> table_rows(const std::string& dir) {
  std::vector<std::string> rows;
  std::istringstream in(read_file(dir + "/slump_table.csv"));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("mix_id,", 0) == 0) continue;
    for (auto at = line.find(dir); at != std::string::npos; at = line.find(dir)) line.replace(at, dir.size(), "OUT");
    rows.push_back(line);
  }
  return rows;
}

}  // namespace

TEST_CASE("Slump batch resume: stopped in the second mix and resumed, the batch writes the uninterrupted outputs",
          "[dem_slump][checkpoint]") {
  const std::string straight = fresh("batch-straight"), stopped = fresh("batch-stopped");
  REQUIRE(run_pumpsim(kBatch + " --out " + straight).exit_code == 0);
  const auto straight_rows = table_rows(straight);
  REQUIRE(straight_rows.size() == 4);  // slump and slump-flow of each mix
  // A step the first mix never reaches (its run ends before it) and the second does.
  const std::int64_t stop = step_only_second_reaches(straight + "/B1", straight + "/A2");
  const auto first_session = stopped_at(kBatch, stopped, stop);
  CHECK_THAT(first_session.output, Catch::Contains("B1: slump"));
  // The first mix is in the table (written after every mix), the second is not finished.
  const auto rows_after_stop = table_rows(stopped);
  REQUIRE(rows_after_stop.size() == 2);
  CHECK(rows_after_stop[0] == straight_rows[0]);
  CHECK(rows_after_stop[1] == straight_rows[1]);
  CHECK_FALSE(std::filesystem::exists(stopped + "/A2/summary.json"));
  const auto manifest = pumpsim::dem::read_checkpoint_manifest(pumpsim::dem::checkpoint_folder(stopped));
  CHECK(manifest.label == "A2");
  CHECK(manifest.step == stop);

  const auto resumed = run_pumpsim("dem resume " + stopped);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.output, Catch::Contains("resuming from step " + std::to_string(stop)));
  CHECK_THAT(resumed.output, Catch::Contains("A2: slump"));
  CHECK_THAT(resumed.output, !Catch::Contains("B1: slump"));  // read back, not run again
  CHECK_FALSE(std::filesystem::exists(pumpsim::dem::checkpoint_folder(stopped)));
  // The table: every row as the uninterrupted batch wrote it, those of the first mix read back
  // from the table and written again (their errors kept as read, not recomputed from the 0.1 mm
  // rounded values, which moved the last digit before).
  const auto rows = table_rows(stopped);
  REQUIRE(rows.size() == 4);
  for (int k = 0; k < 4; ++k) CHECK(rows[k] == straight_rows[k]);
  // Each mix's outputs (summary, history, profile, VTK, plot data): the uninterrupted batch's bytes.
  CHECK(difference(straight + "/B1", stopped + "/B1") == "");
  CHECK(difference(straight + "/A2", stopped + "/A2") == "");
  std::filesystem::remove_all(straight);
  std::filesystem::remove_all(stopped);
}

TEST_CASE("Slump fills: two fills write seed-1, seed-2 and their mean; stopped in the second fill and resumed, "
          "the fills and their mean are the uninterrupted run's", "[dem_slump][checkpoint]") {
  // The default: two fills, at seeds 1 and 2.
  const std::string fills_run =
      "dem slump --mix B1 --cone-scale 0.3 --shear-modulus-scale 0.001 --max-flow-time-s 0.2 "
      "--lift-speed-m-s 0.12 --snapshot-interval-s 0.1 --quiet --threads 1";
  const std::string straight = fresh("fills-straight"), stopped = fresh("fills-stopped");
  REQUIRE(run_pumpsim(fills_run + " --out " + straight).exit_code == 0);
  check_two_fills(straight);
  const auto straight_rows = table_rows(straight);
  REQUIRE(straight_rows.size() == 2);
  // Seed 2's fill settles longer than seed 1's: a step only the second fill reaches.
  const std::int64_t stop = step_only_second_reaches(straight + "/seed-1", straight + "/seed-2");
  const auto first_session = stopped_at(fills_run, stopped, stop);
  CHECK_THAT(first_session.output, Catch::Contains("B1 seed 1: slump"));
  CHECK(std::filesystem::exists(stopped + "/seed-1/summary.json"));
  CHECK_FALSE(std::filesystem::exists(stopped + "/seed-2/summary.json"));
  CHECK_FALSE(std::filesystem::exists(stopped + "/slump_table.csv"));  // the mix is not finished
  CHECK(pumpsim::dem::read_checkpoint_manifest(pumpsim::dem::checkpoint_folder(stopped)).label == "B1/seed-2");

  const auto resumed = run_pumpsim("dem resume " + stopped);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.output, Catch::Contains("resuming from step " + std::to_string(stop)));
  CHECK_THAT(resumed.output, Catch::Contains("B1 seed 2: slump"));
  CHECK_THAT(resumed.output, !Catch::Contains("B1 seed 1: slump"));  // read back from its summary.json
  // The mean and range (the table, fills.json) and each fill's outputs: the uninterrupted run's.
  const auto rows = table_rows(stopped);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0] == straight_rows[0]);
  CHECK(rows[1] == straight_rows[1]);
  CHECK(difference(straight + "/seed-1", stopped + "/seed-1") == "");
  CHECK(difference(straight + "/seed-2", stopped + "/seed-2") == "");
  // fills.json: the first fill's figures read back from its summary.json (mm, to 17 digits).
  const auto fills_of = [](const std::string& dir) { return nlohmann::json::parse(read_file(dir + "/fills.json")); };
  const auto a = fills_of(straight), b = fills_of(stopped);
  for (const char* key : {"slump_mm", "slump_flow_mm", "slump_range_mm", "slump_flow_range_mm"})
    CHECK(b[key].get<double>() == Approx(a[key].get<double>()).epsilon(1e-12));
  CHECK(b["fills"][0]["folder"] == "seed-1");
  std::filesystem::remove_all(straight);
  std::filesystem::remove_all(stopped);
}
