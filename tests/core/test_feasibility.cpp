// Blockage and feasibility checks (src/core/feasibility.hpp) against the rules' table rows.
#include <catch2/catch.hpp>

#include "src/core/feasibility.hpp"
#include "src/core/units.hpp"

using namespace pumpsim;
using namespace pumpsim::feasibility;
using Catch::Matchers::Contains;

namespace {
Circuit riser(double rise_m, double diameter_m = 0.125) {
  Circuit c = Circuit::single_straight(diameter_m, 50, 0, "ground");
  c.sections.push_back(Circuit::single_straight(diameter_m, rise_m, rise_m, "riser").sections[0]);
  c.sections.push_back(Circuit::single_straight(diameter_m, 5, -5, "down").sections[0]);
  return c;
}
}  // namespace

TEST_CASE("Feasibility: the pumping height is the highest point, not the net rise", "[feasibility]") {
  CHECK(pumping_height_m(riser(35)) == Approx(35));
}

TEST_CASE("Feasibility: largest aggregate against the pipe by the code's ratios", "[feasibility]") {
  CHECK(max_aggregate_ratio(Aggregate::Crushed, 35) == Approx(1 / 3.0));
  CHECK(max_aggregate_ratio(Aggregate::Crushed, 80) == Approx(1 / 4.0));
  CHECK(max_aggregate_ratio(Aggregate::Crushed, 120) == Approx(1 / 5.0));
  CHECK(max_aggregate_ratio(Aggregate::Gravel, 35) == Approx(1 / 2.5));
  CHECK(aggregate_check(riser(35), 0.040, Aggregate::Crushed).passed);    // 125 / 40 = 3.1 >= 3
  CHECK_FALSE(aggregate_check(riser(35), 0.045, Aggregate::Crushed).passed);  // 2.8 < 3
  CHECK(aggregate_check(riser(35), 0.045, Aggregate::Gravel).passed);    // 2.8 >= 2.5
  const Check c = aggregate_check(riser(80), 0.040, Aggregate::Crushed);  // 1:3.1 where 1:4 is asked
  CHECK_FALSE(c.passed);
  CHECK_THAT(c.message, Contains("blockage"));
  CHECK_THAT(c.rule, Contains("JGJ/T 10"));
}

TEST_CASE("Feasibility: pressure against 80 % of the pump, the band's P95 included", "[feasibility]") {
  CHECK(pump_share_check(6.0e6, std::nullopt, 8.5e6).passed);          // 71 %
  CHECK_FALSE(pump_share_check(7.0e6, std::nullopt, 8.5e6).passed);    // 82 %
  CHECK_FALSE(pump_share_check(6.0e6, 7.5e6, 8.5e6).passed);           // P95 88 %
  CHECK_THAT(pump_share_check(9.0e6, std::nullopt, 8.5e6).message, Contains("cannot push"));
  CHECK_THAT(pump_share_check(6.0e6, std::nullopt, 8.5e6).rule, Contains("assumed"));
}

TEST_CASE("Feasibility: slump against the code's range for the pumping height", "[feasibility]") {
  CHECK(recommended_slump(20).min_mm == 100);
  CHECK(recommended_slump(35).max_mm == 160);
  CHECK(recommended_slump(80).min_mm == 160);
  CHECK(recommended_slump(150).max_mm == 200);
  CHECK(slump_check(riser(35), 0.150).passed);
  const Check wet = slump_check(riser(35), 0.180);
  CHECK_FALSE(wet.passed);
  CHECK_THAT(wet.message, Contains("140-160 mm") && Contains("segregation"));
  CHECK_THAT(slump_check(riser(10), 0.080).message, Contains("not count the concrete as pumpable"));
}
