// Golden outputs (issue 17, item 1): each case runs one pumpsim command with this build and compares
// the numbers it writes with the stored ones in tests/golden/<case>/ (tests/golden/README.md: what
// is compared, the tolerances and why). A change that moves results regenerates the stored files
// with scripts/update_golden.sh, in a commit of its own that says what moved and why.
//
// PUMPSIM_GOLDEN_UPDATE=1 (what scripts/update_golden.sh sets) writes the new outputs as the stored
// ones instead of comparing.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <fmt/format.h>
#include <unistd.h>

#include "src/io/output.hpp"
#include "tests/golden/golden.hpp"

using namespace pumpsim::golden;
namespace fs = std::filesystem;

namespace {

// The DEM runs: 1 OpenMP thread (the engine gives the same bits for the same input, build, CPU
// variant of the contact laws and thread count; a second thread sums the forces in another order).
const char* const kDemWhy =
    "1 thread: the run is bit for bit repeatable on one build and CPU variant of the contact laws "
    "(bench's kernel names the variant the stored files were made with). "
    "The tolerance admits the last-bit changes of a refactor that reorders no sum and changes no "
    "formula (measured: the batched against the scalar contact loop moves the bench by at most 1.2e-11 "
    "relative); a change that reorders a sum or rewrites a force formula moves a granular run by "
    "far more (chaos: 2 threads against 1 move the pump's loss by 0.5 %, its bend contact rise by 66 %) "
    "and must regenerate the stored files in its own commit";
const char* const kFormulaWhy =
    "closed-form and fitted results of a deterministic program: equal to the last bits on one build; "
    "1e-9 relative leaves room only for a change of summation order in a formula";

const std::vector<GoldenCase>& golden_cases() {
  static const std::vector<GoldenCase> cases = {
      {"bench",
       {"dem", "bench", "--particles", "2000", "--settle-steps", "20000", "--steps", "2000", "--threads", "1", "--json"},
       {"stdout.json"},
       {1e-9, 0},
       kDemWhy},
      {"pump",
       {"dem", "pump", "--mix", "B1", "--speed-m-s", "0.53", "--plug-length-m", "0.1", "--piston-start-m", "3.0",
        "--startup-s", "0.05", "--piston-ramp-s", "0.02", "--end-time-s", "0.25", "--shear-modulus-scale", "0.03",
        "--wall-law", "coulomb", "--threads", "1", "--checkpoint-minutes", "0", "--out", "{out}"},
       {"summary.json", "pressure.csv"},
       {1e-9, 0},
       kDemWhy},
      {"pump_layer",
       {"dem", "pump", "--mix", "B1", "--speed-m-s", "0.53", "--plug-length-m", "0.2", "--piston-start-m", "2.8",
        "--startup-s", "0.1", "--piston-ramp-s", "0.05", "--end-time-s", "0.3", "--threads", "1",
        "--checkpoint-minutes", "0", "--out", "{out}"},
       {"summary.json", "pressure.csv"},
       {1e-9, 0},
       kDemWhy},
      {"slump",
       {"dem", "slump", "--mix", "B1", "--fills", "1", "--cone-scale", "0.3", "--shear-modulus-scale", "0.001", "--lift-speed-m-s",
        "0.15", "--max-flow-time-s", "2", "--threads", "1", "--checkpoint-minutes", "0", "--quiet", "--out", "{out}"},
       {"summary.json", "history.csv", "slump_table.csv"},
       {1e-9, 0},
       kDemWhy},
      {"validate",
       {"validate", "--models", "kaplan,jgj,dem", "--model-option", "dem.cached_only=1", "--out", "{out}"},
       {"report.json", "report.csv"},
       {1e-9, 0},
       kFormulaWhy},
      {"diagnose",
       {"diagnose", "--dem-summary", "none", "--quiet", "--out", "{out}"},
       {"diagnosis.json", "rows.csv", "corrected_model.json"},
       {1e-9, 0},
       kFormulaWhy},
  };
  return cases;
}

const GoldenCase& golden_case(const std::string& name) {
  for (const auto& c : golden_cases())
    if (c.name == name) return c;
  throw std::logic_error("no golden case " + name);
}

std::string source_dir() { return PUMPSIM_SOURCE_DIR; }
std::string golden_dir(const GoldenCase& c) { return source_dir() + "/tests/golden/" + c.name; }

// The command line as a user types it, {out} shown as OUT.
std::string command_line(const GoldenCase& c) {
  std::string line = "pumpsim";
  for (const auto& a : c.arguments) line += " " + (a == "{out}" ? std::string("OUT") : a);
  return line;
}

void write_case_readme(const GoldenCase& c) {
  std::string files;
  for (const auto& f : c.files) files += (files.empty() ? "" : ", ") + f;
  pumpsim::write_file_atomic(
      golden_dir(c) + "/README.md",
      fmt::format("Made by `{}` (OUT: an empty folder; run by scripts/update_golden.sh, checked by "
                  "tests/golden/test_golden.cpp).\n\nCompared: {}{}, numbers within {:g} relative{}; {}.\n",
                  command_line(c), files,
                  files.find("stdout.json") != std::string::npos ? " (stdout.json: the command's standard output)" : "",
                  c.tolerance.relative,
                  c.tolerance.absolute > 0 ? fmt::format(" + {:g}", c.tolerance.absolute) : std::string(), c.why));
}

// Runs the case with this build and compares (or, when updating, stores) its files.
void check_golden(const std::string& name) {
  const GoldenCase& c = golden_case(name);
  const fs::path work = fs::temp_directory_path() / fmt::format("pumpsim-golden-{}-{}", c.name, ::getpid());
  fs::remove_all(work);
  fs::create_directories(work);
  const std::string out = (work / "out").string();
  const std::string stdout_path = (work / "stdout.json").string();
  std::vector<std::string> arguments;
  for (const auto& a : c.arguments) arguments.push_back(a == "{out}" ? out : a);
  // The bundled data and an empty DEM cache (a developer's cached runs must not stand in for the
  // bundled ones), sleeping OpenMP waits.
  const auto run = spawn(PUMPSIM_BINARY, arguments,
                         {"PUMPSIM_DATA_DIR=" + source_dir() + "/data", "PUMPSIM_CACHE_DIR=" + (work / "cache").string(),
                          "OMP_WAIT_POLICY=passive", "OMP_NUM_THREADS=1"},
                         stdout_path);
  INFO(command_line(c) << "\n" << run.output);
  REQUIRE(run.exit_code == 0);

  const bool update = std::getenv("PUMPSIM_GOLDEN_UPDATE") && std::string(std::getenv("PUMPSIM_GOLDEN_UPDATE")) == "1";
  std::vector<std::string> differences;
  for (const auto& file : c.files) {
    const std::string produced = file == "stdout.json" ? stdout_path : out + "/" + file;
    REQUIRE(fs::exists(produced));
    // Paths are written relative to the repository and the run's folder.
    const std::string now =
        replace_all(replace_all(read_file(produced), work.string(), "<work>"), source_dir(), "<repo>");
    const std::string stored_path = golden_dir(c) + "/" + file;
    if (update) {
      // A stored file that still agrees is left as it is (its timings would only churn the diff).
      if (!fs::exists(stored_path) ||
          !compare_text(file, read_file(stored_path), now, c.tolerance).empty()) {
        pumpsim::ensure_directory(golden_dir(c));
        pumpsim::write_file_atomic(stored_path, now);
      }
      continue;
    }
    REQUIRE(fs::exists(stored_path));
    for (auto& d : compare_text("tests/golden/" + c.name + "/" + file, read_file(stored_path), now, c.tolerance))
      differences.push_back(std::move(d));
  }
  if (update) {
    write_case_readme(c);
    WARN("stored the new outputs in " << golden_dir(c));
  }
  std::string report;
  for (const auto& d : differences) report += d + "\n";
  if (!differences.empty()) {
    // Also unwrapped on standard error and in a file kept beside the run's outputs.
    pumpsim::write_file_atomic((work / "differences.txt").string(), report);
    std::cerr << "golden case " << c.name << ": " << differences.size() << " difference(s) (all of them in "
              << (work / "differences.txt").string() << ", the run's outputs beside it):\n"
              << report;
  }
  std::string first;
  for (std::size_t i = 0; i < std::min<std::size_t>(differences.size(), 10); ++i) first += differences[i] + "\n";
  if (differences.size() > 10) first += fmt::format("... and {} more\n", differences.size() - 10);
  INFO("tolerance " << c.tolerance.relative << " relative (" << c.why << ")\n" << first
                    << "(a change meant to move results: scripts/update_golden.sh, in a commit of its own)");
  CHECK(differences.empty());
  if (differences.empty()) fs::remove_all(work);
}

}  // namespace

TEST_CASE("Golden: dem bench, 2000 spheres settled and timed, matches tests/golden/bench", "[golden][dem]") {
  check_golden("bench");
}
TEST_CASE("Golden: dem pump, a 0.1 m B1 plug for 0.25 s, Coulomb wall, matches tests/golden/pump", "[golden][dem]") {
  check_golden("pump");  // the paper's wall law: the control, as before the lubricating layer
}
TEST_CASE("Golden: dem pump, a 0.2 m B1 plug for 0.3 s on the layer, matches tests/golden/pump_layer", "[golden][dem]") {
  check_golden("pump_layer");
}
TEST_CASE("Golden: dem slump, a 0.3-scale B1 cone, matches tests/golden/slump", "[golden][dem]") {
  check_golden("slump");
}
TEST_CASE("Golden: validate, kaplan, jgj and the bundled dem, matches tests/golden/validate", "[golden]") {
  check_golden("validate");
}
TEST_CASE("Golden: diagnose on the bundled pumping test matches tests/golden/diagnose", "[golden]") {
  check_golden("diagnose");
}
