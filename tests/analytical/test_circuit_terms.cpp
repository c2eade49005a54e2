// Bend and lift terms, and their use in a whole-circuit prediction.
#include <catch2/catch.hpp>

#include "models/analytical/circuit_terms.hpp"
#include "models/analytical/jgj_model.hpp"
#include "models/analytical/kaplan_model.hpp"
#include "src/core/units.hpp"

using namespace pumpsim;
using Catch::Matchers::Contains;

namespace {
PipeSection bend(double angle_deg, double radius_m, double rise_m = 0.0) {
  PipeSection s;
  s.kind = SectionKind::Bend;
  s.bend_angle_rad = units::deg_to_rad(angle_deg);
  s.bend_radius_m = radius_m;
  s.length_m = s.bend_angle_rad * radius_m;
  s.rise_m = rise_m;
  s.diameter_m = 0.1;
  s.label = "bend";
  return s;
}
// The pumping-test circuit (section 2.2.3) as data/circuits/pumping_test.csv lists it.
Circuit pumping_test_circuit() {
  Circuit c = Circuit::single_straight(0.1, 59.65, 0.0, "horizontal");
  c.sections.push_back(bend(180, 0.35));
  c.sections.push_back(bend(90, 0.35, 0.35));
  c.sections.push_back(Circuit::single_straight(0.1, 3.0, 3.0, "vertical").sections[0]);
  return c;
}
}  // namespace

TEST_CASE("Circuit terms: bends by the JGJ conversion table", "[analytical]") {
  CHECK(circuit_terms::bend_loss_conversion_table_Pa(units::deg_to_rad(90)) == Approx(0.10e6));
  CHECK(circuit_terms::bend_loss_conversion_table_Pa(units::deg_to_rad(45)) == Approx(0.05e6));
  CHECK(circuit_terms::bend_loss_conversion_table_Pa(units::deg_to_rad(180)) == Approx(0.20e6));
}

TEST_CASE("Circuit terms: bends by equivalent length", "[analytical]") {
  // 12 m per 90 deg at R <= 0.5 m, 9 m at R >= 1.0 m, linear in between and in the angle
  CHECK(circuit_terms::bend_equivalent_length_m(units::deg_to_rad(90), 0.35) == Approx(12.0));
  CHECK(circuit_terms::bend_equivalent_length_m(units::deg_to_rad(90), 0.75) == Approx(10.5));
  CHECK(circuit_terms::bend_equivalent_length_m(units::deg_to_rad(180), 1.0) == Approx(18.0));
  CHECK(circuit_terms::bend_equivalent_length_m(units::deg_to_rad(45), 2.0) == Approx(4.5));
}

TEST_CASE("Circuit terms: lift rho g h", "[analytical]") {
  // B1's fresh density (src/core/mix_density.hpp: 2704.5 kg / 1.163067 m3) 2325.317 kg/m3, 3 m:
  // 2325.317 x 9.81 x 3 = 68434.1 Pa
  CHECK(circuit_terms::lift_pressure_Pa(2325.317, 3.0) == Approx(68434.1).epsilon(1e-6));
  CHECK(circuit_terms::lift_pressure_Pa(2400, -2.0) == Approx(-47088.0).epsilon(1e-9));
}

TEST_CASE("Circuit prediction: kaplan on the pumping-test circuit sums friction, bends and lift", "[analytical]") {
  Case c;
  c.id = "B1 circuit";
  c.concrete.rheology = {28.0, 20.1, 12.2, 2.2};
  c.concrete.density_kg_m3 = 2325.317;  // B1 (src/core/mix_density.hpp)
  c.operating.flow_m3_s = 15.0 / 3600;
  c.circuit = pumping_test_circuit();
  const auto b = KaplanModel::make({})->predict(c);
  REQUIRE(b.sections.size() == 4);
  // friction: 11490.55 Pa/m along 59.65 + 1.09956 + 0.54978 + 3 = 64.29934 m = 738829 Pa
  // bends (table): 0.2 + 0.1 MPa = 300000 Pa; lift: 2325.317 x 9.81 x 3.35 = 76418.1 Pa
  // total = 1115247 Pa
  CHECK(b.sections[1].bend_Pa == Approx(200000.0));
  CHECK(b.sections[2].lift_Pa == Approx(7983.98).epsilon(1e-6));  // 2325.317 x 9.81 x 0.35
  CHECK(b.sections[3].friction_Pa == Approx(3 * 11490.55).epsilon(1e-5));
  CHECK(b.total_pressure_Pa == Approx(738829 + 300000 + 76418.1).epsilon(1e-5));
  CHECK(b.warnings.empty());

  // Without a density: the assumed 2400 kg/m3, with a warning.
  c.concrete.density_kg_m3.reset();
  const auto assumed = KaplanModel::make({})->predict(c);
  CHECK(assumed.sections[3].lift_Pa == Approx(2400 * 9.81 * 3.0));
  REQUIRE(assumed.warnings.size() == 1);
  CHECK_THAT(assumed.warnings[0], Contains("assumed 2400 kg/m3"));
}

TEST_CASE("Circuit prediction: the same bend term serves every model", "[analytical]") {
  Case c;
  c.id = "bend";
  c.concrete.rheology = {28.0, 20.1, 12.2, 2.2};
  c.concrete.slump_m = 0.219;
  c.operating.flow_m3_s = 15.0 / 3600;
  c.circuit = Circuit{"one bend", {bend(90, 0.35)}};
  const double arc = units::deg_to_rad(90) * 0.35;  // 0.549779 m
  for (const auto& model : {KaplanModel::make({}), JgjModel::make({})}) {
    const auto table = model->predict(c).sections.at(0);
    CHECK(table.bend_Pa == Approx(0.1e6));
    const double loss = table.friction_Pa / arc;
    // equivalent length: 12 m of straight pipe in place of the 0.55 m arc
    const auto equivalent = (model->name() == "kaplan" ? KaplanModel::make({{"bend_equivalent_length", 1}})
                                                       : JgjModel::make({{"bend_equivalent_length", 1}}))
                                ->predict(c).sections.at(0);
    CHECK(equivalent.bend_Pa == Approx((12.0 - arc) * loss).epsilon(1e-9));
    CHECK(equivalent.pressure_Pa == Approx(12.0 * loss).epsilon(1e-9));
  }
}
