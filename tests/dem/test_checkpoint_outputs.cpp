// Outputs are never half-written (docs/reliability.md): every file goes through write_file_atomic
// (temporary name + rename) and gnuplot renders to a temporary name renamed once it succeeded, so
// a failed or interrupted plot leaves the earlier good image and no temporaries.
#include <catch2/catch.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "src/io/output.hpp"
#include "src/io/plot.hpp"

#include "tests/dem/test_checkpoint_compare.hpp"

using namespace pumpsim;
using output_compare::read_file;
using output_compare::scratch_name;

namespace {
std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}
}  // namespace

TEST_CASE("Outputs: a plot gnuplot fails on keeps the earlier image and leaves no temporary file",
          "[checkpoint][outputs]") {
  if (!gnuplot_available()) return;  // the plot tool is an installed dependency (scripts/setup.sh)
  const std::string dir = scratch_name("plot");
  std::filesystem::remove_all(dir);
  ensure_directory(dir);
  PlotSpec good;
  good.title = "a line";
  good.series = {{"y = 2x", {0, 1, 2}, {0, 2, 4}, "lines", 7}};
  REQUIRE(render_plot(good, join_path(dir, "p")));
  CHECK(names_in(dir) == std::vector<std::string>{"p.gp", "p.png", "p.svg"});
  const std::string png = read_file(join_path(dir, "p.png")), svg = read_file(join_path(dir, "p.svg"));
  CHECK(png.size() > 1000);
  CHECK(png.substr(1, 3) == "PNG");
  PlotSpec bad = good;
  bad.series[0].style = "no-such-style";  // gnuplot stops with an error on this script
  CHECK_FALSE(render_plot(bad, join_path(dir, "p")));
  CHECK(read_file(join_path(dir, "p.png")) == png);
  CHECK(read_file(join_path(dir, "p.svg")) == svg);
  CHECK(names_in(dir) == std::vector<std::string>{"p.gp", "p.png", "p.svg"});
  std::filesystem::remove_all(dir);
}

TEST_CASE("Outputs: write_file_atomic replaces a file whole and leaves no temporary", "[checkpoint][outputs]") {
  const std::string dir = scratch_name("atomic-write");
  std::filesystem::remove_all(dir);
  ensure_directory(dir);
  const std::string path = join_path(dir, "summary.json");
  write_file_atomic(path, "{\"old\": 1}\n");
  write_file_atomic(path, std::string(1 << 20, 'x'));
  CHECK(read_file(path) == std::string(1 << 20, 'x'));
  CHECK(names_in(dir) == std::vector<std::string>{"summary.json"});
  // A folder that cannot be written: the error names the file, and the old content stays.
  std::filesystem::permissions(dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  if (::access(dir.c_str(), W_OK) != 0) {  // (root may write anyway)
    CHECK_THROWS_WITH(write_file_atomic(path, "new"), Catch::Contains("summary.json"));
    CHECK(read_file(path) == std::string(1 << 20, 'x'));
  }
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Outputs: write_file_atomic for a power loss (fsync) writes the same bytes, mode and no temporary",
          "[checkpoint][outputs]") {
  const std::string dir = scratch_name("durable-write");
  std::filesystem::remove_all(dir);
  ensure_directory(dir);
  const std::string durable = join_path(dir, "checkpoint.json"), plain = join_path(dir, "summary.json");
  const std::string content = std::string(300000, 'c') + "\n";  // more than one write(2) may take
  write_file_atomic(durable, content, Durability::power_loss);
  write_file_atomic(plain, content);
  CHECK(read_file(durable) == content);
  CHECK(names_in(dir) == std::vector<std::string>{"checkpoint.json", "summary.json"});
  // The mode a std::ofstream would give: 0666 less the umask.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  const auto mode = std::filesystem::status(durable).permissions();
  CHECK(static_cast<unsigned>(mode) == (0666u & ~static_cast<unsigned>(mask)));
  CHECK(std::filesystem::status(plain).permissions() == mode);
  // A file written earlier, flushed afterwards (Simulation::save's files in a checkpoint).
  CHECK_NOTHROW(sync_to_disk(plain));
  CHECK_THROWS_WITH(sync_to_disk(join_path(dir, "missing.bin")), Catch::Contains("missing.bin"));
  CHECK_THROWS_WITH(write_file_atomic(join_path(dir, "no-folder/x.csv"), "x", Durability::power_loss),
                    Catch::Contains("no-folder/x.csv"));
  std::filesystem::remove_all(dir);
}
