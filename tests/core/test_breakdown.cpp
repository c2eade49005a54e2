// PressureBreakdown: what impossible_result (the refusal of a corrected model's result) calls
// impossible, component by component, and what it leaves alone.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "src/core/breakdown.hpp"

using namespace pumpsim;
using Catch::Matchers::Contains;

namespace {
// One 10 m section of 100 kPa friction, 20 kPa of fitting and 5 kPa of lift, finalized.
PressureBreakdown one_section() {
  PressureBreakdown b;
  SectionResult s;
  s.label = "hose";
  s.length_m = 10;
  s.friction_Pa = 1e5;
  s.fitting_Pa = 2e4;
  s.lift_Pa = 5e3;
  b.sections.push_back(s);
  b.finalize();
  return b;
}
}  // namespace

TEST_CASE("Breakdown: impossible_result passes a possible one, a downhill lift included", "[core][breakdown]") {
  PressureBreakdown b = one_section();
  CHECK(b.total_pressure_Pa == Approx(1.25e5));
  CHECK(impossible_result(b).empty());
  b.sections[0].lift_Pa = -5e4;  // a pipe going down
  b.finalize();
  CHECK(impossible_result(b).empty());
}

TEST_CASE("Breakdown: impossible_result names a fitting loss that is negative or not finite", "[core][breakdown]") {
  PressureBreakdown b = one_section();
  b.sections[0].fitting_Pa = -2e4;
  b.finalize();
  CHECK_THAT(impossible_result(b), Contains("section 1 (hose): fitting loss -20000 Pa is negative"));
  b.sections[0].fitting_Pa = std::numeric_limits<double>::quiet_NaN();
  b.total_pressure_Pa = 0;  // a total that hides it: the component itself is checked
  CHECK_THAT(impossible_result(b), Contains("section 1 (hose): fitting loss nan Pa is not a finite number"));
}

TEST_CASE("Breakdown: impossible_result names a negative friction or bend loss and an infinite total",
          "[core][breakdown]") {
  PressureBreakdown b = one_section();
  b.sections[0].friction_Pa = -1;
  b.finalize();
  CHECK_THAT(impossible_result(b), Contains("wall friction -1 Pa is negative"));
  b = one_section();
  b.sections[0].bend_Pa = -3;
  b.finalize();
  CHECK_THAT(impossible_result(b), Contains("bend loss -3 Pa is negative"));
  b = one_section();
  b.total_pressure_Pa = std::numeric_limits<double>::infinity();
  CHECK_THAT(impossible_result(b), Contains("total pressure inf Pa is not a finite number"));
}
