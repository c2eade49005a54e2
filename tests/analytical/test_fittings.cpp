// Fittings (hose, reducer, valve) of a circuit: their rules against the JGJ/T 10 table rows, their
// use in a circuit prediction, and the circuit table's new kinds and blank bend lengths.
#include <catch2/catch.hpp>

#include "models/analytical/circuit_terms.hpp"
#include "models/analytical/jgj_model.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/tables.hpp"

using namespace pumpsim;
using Catch::Matchers::Contains;

namespace {
PipeSection section(SectionKind kind, double length_m, double diameter_m, double diameter_in_m = 0) {
  PipeSection s;
  s.kind = kind;
  s.length_m = length_m;
  s.diameter_m = diameter_m;
  s.diameter_in_m = diameter_in_m;
  s.label = to_string(kind);
  return s;
}
Case jgj_case(Circuit circuit) {
  Case c;
  c.id = "fittings";
  c.concrete.slump_m = 0.18;
  c.operating.flow_m3_s = units::m3h_to_m3s(40);
  c.circuit = std::move(circuit);
  return c;
}
const char* kHeader = "section_id,kind,length_m,bend_angle_deg,bend_radius_m,rise_m,diameter_mm,diameter_in_mm,label,source\n";
}  // namespace

TEST_CASE("Fittings: the hose counts as 20 m for 5-8 m, in proportion outside", "[analytical][fittings]") {
  CHECK(circuit_terms::hose_equivalent_length_m(5.0) == Approx(20.0));
  CHECK(circuit_terms::hose_equivalent_length_m(8.0) == Approx(20.0));
  CHECK(circuit_terms::hose_equivalent_length_m(6.5) == Approx(20.0));
  CHECK(circuit_terms::hose_equivalent_length_m(3.0) == Approx(12.0));   // 4 L
  CHECK(circuit_terms::hose_equivalent_length_m(10.0) == Approx(25.0));  // 2.5 L
}

TEST_CASE("Fittings: the reducer law gives the code's 16 / 8 / 4 m rows and sums steps", "[analytical][fittings]") {
  const auto mm = units::mm_to_m;
  CHECK(circuit_terms::reducer_equivalent_length_m(mm(125), mm(100)) == Approx(16.0));
  CHECK(circuit_terms::reducer_equivalent_length_m(mm(150), mm(125)) == Approx(8.0));
  CHECK(circuit_terms::reducer_equivalent_length_m(mm(175), mm(150)) == Approx(4.0));
  CHECK(circuit_terms::reducer_equivalent_length_m(mm(150), mm(100)) == Approx(24.0));  // 8 + 16
  // Half a step from 125 mm: 32 (2^(-0.5) - 2^(-1)) m.
  CHECK(circuit_terms::reducer_equivalent_length_m(mm(137.5), mm(125)) == Approx(32 * (std::exp2(-1) - std::exp2(-1.5))));
}

TEST_CASE("Fittings: hose, reducer and valve losses in a jgj circuit prediction, in Pa", "[analytical][fittings]") {
  const auto model = JgjModel::make({});
  Circuit circuit;
  circuit.sections = {section(SectionKind::Straight, 10, 0.125), section(SectionKind::Reducer, 1, 0.1, 0.125),
                      section(SectionKind::Valve, 0.5, 0.1), section(SectionKind::Hose, 5, 0.1)};
  const PressureBreakdown b = model->predict(jgj_case(circuit));
  REQUIRE(b.sections.size() == 4);
  const double loss100 = b.sections[3].friction_Pa / 5.0;  // jgj's loss per metre of 100 mm pipe
  CHECK(b.sections[0].fitting_Pa == 0);
  CHECK(b.sections[1].fitting_Pa == Approx((16.0 - 1.0) * loss100));  // 16 m equivalent, 1 m of its own
  CHECK(b.sections[2].fitting_Pa == Approx(0.80e6));
  CHECK(b.sections[3].fitting_Pa == Approx((20.0 - 5.0) * loss100));
  CHECK(b.sections[3].pressure_Pa == Approx(20.0 * loss100));  // the hose: 20 m of pipe in all
  CHECK(b.sections[3].friction_loss_Pa_per_m() == Approx(loss100));
  double sum = 0;
  for (const auto& s : b.sections) sum += s.pressure_Pa;
  CHECK(b.total_pressure_Pa == Approx(sum));
}

TEST_CASE("Fittings: the circuit table reads hose, reducer and valve rows and a bend's blank length",
          "[analytical][fittings][io]") {
  const std::string text = std::string(kHeader) +
                           "1,straight,10,,,0,125,,ground line from the pump to the long riser,site\n"
                           "2,bend,,90,1.0,1.0,125,,bend up,site\n"
                           "3,reducer,1,,,0,100,125,taper,site\n"
                           "4,valve,0.5,,,0,100,,shut-off valve,site\n"
                           "5,hose,5,,,0,100,,end hose,site\n";
  const Circuit c = load_circuit_from_text(text, "site.csv");
  REQUIRE(c.sections.size() == 5);
  CHECK(c.sections[0].label == "ground line from the pump to the long riser");  // kept whole
  CHECK(c.sections[1].length_m == Approx(units::pi / 2));  // radius x angle
  CHECK(c.sections[2].kind == SectionKind::Reducer);
  CHECK(c.sections[2].diameter_in_m == Approx(0.125));
  CHECK(c.sections[3].kind == SectionKind::Valve);
  CHECK(c.sections[4].kind == SectionKind::Hose);
  CHECK(main_diameter_m(c) == Approx(0.125));  // 10 + 1.57 m at 125 mm against 6.5 m at 100 mm
}

TEST_CASE("Fittings: the circuit table refuses a reducer without its inlet and a blank straight length",
          "[analytical][fittings][io]") {
  CHECK_THROWS_WITH(load_circuit_from_text(std::string(kHeader) + "1,reducer,1,,,0,100,,taper,s\n", "a.csv"),
                    Contains("a.csv:2") && Contains("diameter_in_mm"));
  CHECK_THROWS_WITH(load_circuit_from_text(std::string(kHeader) + "1,reducer,1,,,0,125,100,taper,s\n", "b.csv"),
                    Contains("must be larger"));
  CHECK_THROWS_WITH(load_circuit_from_text(std::string(kHeader) + "1,straight,,,,0,125,,pipe,s\n", "c.csv"),
                    Contains("needs 'length_m'"));
  CHECK_THROWS_WITH(load_circuit_from_text(std::string(kHeader) + "1,hose,5,,,0,125,100,hose,s\n", "d.csv"),
                    Contains("reducers only"));
  CHECK_THROWS_WITH(load_circuit_from_text(std::string(kHeader) + "1,bend,,90,0.35,1.0,100,,bend,s\n", "e.csv"),
                    Contains("larger than the bend's arc"));
}
