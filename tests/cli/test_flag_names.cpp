// The library names parameters, the CLI its flags (src/core/errors.hpp param(), src/cli/flag_names.hpp).
#include <catch2/catch.hpp>
#include <string>

#include "src/cli/flag_names.hpp"
#include "src/core/errors.hpp"
#include "tests/cli/run_pumpsim.hpp"

using namespace pumpsim;
using pumpsim_test::cli_run;

TEST_CASE("Flag names: a library parameter in backquotes becomes the CLI's flag, other words stay", "[cli]") {
  CHECK(param("mp_diameter_m") == "`mp_diameter_m`");
  CHECK(cli::with_flag_names("use a larger `mp_diameter_m`, or fewer `threads`") ==
        "use a larger --mp-diameter-mm, or fewer --threads");
  // A command in backquotes is not a parameter: kept as written.
  CHECK(cli::with_flag_names("run `pumpsim dem resume DIR` to go on") == "run `pumpsim dem resume DIR` to go on");
  // An unpaired backquote, an empty pair, no backquote at all.
  CHECK(cli::with_flag_names("a ` alone") == "a ` alone");
  CHECK(cli::with_flag_names("``") == "``");
  CHECK(cli::with_flag_names("plain text") == "plain text");
  CHECK(cli::with_flag_names("`out_dir`: 'x' is a symbolic link") == "--out: 'x' is a symbolic link");
  CHECK(cli::flag_of_parameter("slump_m") == "--slump-mm");
  CHECK(cli::flag_of_parameter("no_such_parameter").empty());
}

TEST_CASE("Flag names: a refusal from the library reaches the user with the flag to change", "[cli]") {
  // The pump case refuses a start-up ramp longer than the start-up (pump_case.cpp names piston_ramp_s).
  const auto r = cli_run("dem pump --mix B1 --speed-m-s 0.53 --startup-s 0.05 --piston-ramp-s 0.1 --out /tmp/pumpsim-flag-names-test");
  CHECK(r.exit_code == kExitUsage);
  CHECK_THAT(r.out, Catch::Contains("--piston-ramp-s") && Catch::Contains("--startup-s"));
  CHECK(r.out.find("`piston_ramp_s`") == std::string::npos);
}
