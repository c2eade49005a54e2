// Determinism: the same small pump and slump cases run twice with the same seed and thread count
// (pump: 1 and 2 threads; slump: 2) write the same outputs bit for bit (particle states in the VTK
// snapshots, the time series, the plot data, the summary without its wall-clock figures). The
// engine's binary state is compared bit for bit by the checkpoint tests (test_checkpoint*.cpp).
#include <catch2/catch.hpp>
#include <filesystem>

#include "tests/dem/test_checkpoint_compare.hpp"

using namespace output_compare;

namespace {

const std::string kPump =
    "dem pump --mix B1 --speed-m-s 0.53 --plug-length-m 0.05 --piston-start-m 3.0 --end-time-s 0.03";
const std::string kSlump =
    "dem slump --mix B1 --fills 1 --cone-scale 0.3 --shear-modulus-scale 0.001 --max-flow-time-s 0.2 --lift-speed-m-s 0.12 "
    "--snapshot-interval-s 0.1 --quiet";

void check_twice(const std::string& command, const std::string& name, int threads) {
  const std::string one = fresh(name + "-1"), two = fresh(name + "-2");
  const std::string t = " --threads " + std::to_string(threads);
  REQUIRE(run_pumpsim(command + t + " --out " + one).exit_code == 0);
  REQUIRE(run_pumpsim(command + t + " --out " + two).exit_code == 0);
  CHECK(difference(one, two) == "");
  CHECK(compared_files(one).size() >= 5);
  std::filesystem::remove_all(one);
  std::filesystem::remove_all(two);
}

}  // namespace

TEST_CASE("Determinism: dem pump twice, same seed, 1 thread: the same outputs bit for bit, another seed differs",
          "[dem][determinism]") {
  const std::string one = fresh("det-pump-1"), two = fresh("det-pump-2"), other = fresh("det-pump-seed-2");
  const std::string command = kPump + " --threads 1 --seed 1";
  REQUIRE(run_pumpsim(command + " --out " + one).exit_code == 0);
  REQUIRE(run_pumpsim(command + " --out " + two).exit_code == 0);
  CHECK(difference(one, two) == "");
  CHECK(compared_files(one).size() >= 5);
  // Another seed gives another plug: the comparison can fail.
  REQUIRE(run_pumpsim(kPump + " --threads 1 --seed 2 --out " + other).exit_code == 0);
  CHECK(difference(one, other) != "");
  for (const auto& d : {one, two, other}) std::filesystem::remove_all(d);
}

TEST_CASE("Determinism: dem pump twice, same seed, 2 threads: the same outputs bit for bit", "[dem][determinism]") {
  check_twice(kPump, "det-pump2", 2);
}

TEST_CASE("Determinism: dem slump twice, same seed, 2 threads: the same outputs bit for bit", "[dem][determinism]") {
  // Two threads (the parallel reduction is where an order could slip); one thread is what the
  // checkpoint tests run (test_checkpoint_runs.cpp compares such runs bit for bit).
  check_twice(kSlump, "det-slump2", 2);
}
