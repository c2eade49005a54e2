// Eq. (13) against hand calculations (worked step by step in the comments).
#include <catch2/catch.hpp>

#include "models/analytical/kaplan_eq13.hpp"
#include "models/analytical/kaplan_model.hpp"
#include "src/core/errors.hpp"

using namespace pumpsim;
using Catch::Matchers::Contains;

namespace {
// Mix B1 of Table 6: tau0 = 28 Pa, mu = 20.1 Pa.s, tau0_LL = 12.2 Pa, mu_LL = 2.2 Pa.s.
const Rheology kB1{28.0, 20.1, 12.2, 2.2};
constexpr double kR = 0.05;            // 100 mm pipe
constexpr double kQ15 = 15.0 / 3600;   // m3/s
constexpr double kQ20 = 20.0 / 3600;

Case straight_case(const Rheology& r, double flow_m3_s, double length_m = 1.0) {
  Case c;
  c.id = "test";
  c.concrete.rheology = r;
  c.operating.flow_m3_s = flow_m3_s;
  c.circuit = Circuit::single_straight(2 * kR, length_m);
  return c;
}
}  // namespace

TEST_CASE("Kaplan eq. 13: mean velocity and interface constant in SI", "[analytical]") {
  // U = Q / (pi R^2 k) = (15 / 3600) / (pi 0.05^2) = 0.0041667 / 0.0078540 = 0.53052 m/s
  CHECK(kaplan::mean_velocity_m_s(kQ15, kR, 1.0) == Approx(0.530516).epsilon(1e-5));
  CHECK(kaplan::mean_velocity_m_s(kQ20, kR, 1.0) == Approx(0.707355).epsilon(1e-5));
  // a half-filled pipe moves twice as fast
  CHECK(kaplan::mean_velocity_m_s(kQ15, kR, 0.5) == Approx(2 * 0.530516).epsilon(1e-5));
  // eta = mu_LL / e = 2.2 / 0.003 = 733.33 Pa.s/m
  CHECK(kaplan::interface_viscous_constant_Pas_m(2.2, 0.003) == Approx(733.333).epsilon(1e-6));
}

TEST_CASE("Kaplan eq. 13: sheared regime, mix B1 (shared-notes figures)", "[analytical]") {
  // 15 m3/h: tau0_LL + eta U = 12.2 + 733.33 x 0.53052 = 401.25 Pa > tau0 = 28 Pa: sheared.
  // R/(4 mu) = 0.05 / 80.4 = 6.2189e-4; numerator = 733.33 (0.53052 - 12.2 x 6.2189e-4
  //   + 0.05 x 28 / 60.3) = 733.33 x 0.546149 = 400.509; denominator = 1 + 733.33 x 6.2189e-4 = 1.456053
  // P/L = 40 (400.509 / 1.456053 + 12.2) = 40 x 287.264 = 11490.6 Pa/m = 0.0115 MPa/m
  const auto r15 = kaplan::eq13(kB1, kQ15, kR, 0.003, 1.0);
  CHECK_FALSE(r15.plug);
  CHECK(r15.interface_stress_Pa == Approx(401.245).epsilon(1e-5));
  CHECK(r15.loss_Pa_per_m == Approx(11490.55).epsilon(1e-5));
  // 20 m3/h: U = 0.707355; 0.707355 - 0.0075871 + 0.0232172 = 0.722985; x 733.33 = 530.189;
  // / 1.456053 = 364.127; + 12.2 = 376.327; x 40 = 15053.1 Pa/m = 0.0151 MPa/m
  const auto r20 = kaplan::eq13(kB1, kQ20, kR, 0.003, 1.0);
  CHECK_FALSE(r20.plug);
  CHECK(r20.loss_Pa_per_m == Approx(15053.1).epsilon(1e-5));
  // Wall shear stress by force balance: R/2 x P/L = 0.025 x 11490.55 = 287.26 Pa
  CHECK(r15.wall_shear_stress_Pa == Approx(287.264).epsilon(1e-5));
}

TEST_CASE("Kaplan eq. 13: no-slip Bingham ceiling, B1 at 15 m3/h", "[analytical]") {
  // (2/R) (4 mu U / R + 4 tau0 / 3) = 40 (4 x 20.1 x 0.53052 / 0.05 + 37.333) = 40 x 890.40
  //   = 35616 Pa/m = 0.0356 MPa/m; the measured 0.0419 MPa/m lies above it.
  const double u = kaplan::mean_velocity_m_s(kQ15, kR, 1.0);
  const double ceiling = kaplan::no_slip_bingham_ceiling_Pa_per_m(28.0, 20.1, u, kR);
  CHECK(ceiling == Approx(35616.15).epsilon(1e-5));
  CHECK(ceiling < 41900.0);
  // The sheared form tends to the ceiling as e -> 0 (eta -> infinity).
  const auto thin = kaplan::eq13(kB1, kQ15, kR, 1e-9, 1.0);
  CHECK(thin.loss_Pa_per_m == Approx(ceiling).epsilon(1e-5));
  CHECK(thin.loss_Pa_per_m < ceiling);
  CHECK(thin.near_ceiling);
  CHECK_FALSE(kaplan::eq13(kB1, kQ15, kR, 0.003, 1.0).near_ceiling);  // 11491 < 0.9 x 35616
}

TEST_CASE("Kaplan eq. 13: plug regime", "[analytical]") {
  // A stiff bulk (tau0 = 500 Pa) with B1's layer: tau0_LL + eta U = 401.25 Pa <= 500 Pa: plug.
  // P/L = (2/R)(tau0_LL + eta U) = 40 x 401.245 = 16049.8 Pa/m
  Rheology stiff = kB1;
  stiff.tau0_Pa = 500.0;
  const auto r = kaplan::eq13(stiff, kQ15, kR, 0.003, 1.0);
  CHECK(r.plug);
  CHECK(r.loss_Pa_per_m == Approx(16049.8).epsilon(1e-5));
  CHECK_FALSE(r.near_ceiling);
  // The paper's e fit: e = 0.535 mm in the plug formula gives 40 (12.2 + 2.2 x 0.53052 / 0.000535)
  //   = 40 x 2193.7 = 87748 Pa/m, the 0.0878 MPa/m of Table 7's calculated row for B1.
  CHECK(kaplan::plug_loss_Pa_per_m(12.2, 2.2 / 0.000535, 0.530516, kR) == Approx(87748).epsilon(1e-4));
}

TEST_CASE("Kaplan eq. 13: the regime switch and its jump", "[analytical]") {
  // tau0 = 100, tau0_LL = 10, mu = 10, mu_LL = 0.3, e = 3 mm: eta = 100 Pa.s/m, so the switch
  // (10 + 100 U = 100) is at U = 0.9 m/s, Q = 0.9 pi 0.05^2 = 0.00706858 m3/s.
  const Rheology r{100.0, 10.0, 10.0, 0.3};
  const double q_switch = 0.9 * units::pi * kR * kR;
  const auto below = kaplan::eq13(r, q_switch * (1 - 1e-9), kR, 0.003, 1.0);
  const auto above = kaplan::eq13(r, q_switch * (1 + 1e-9), kR, 0.003, 1.0);
  CHECK(below.plug);
  CHECK_FALSE(above.plug);
  // plug at the switch: 40 x 100 = 4000 Pa/m
  CHECK(below.loss_Pa_per_m == Approx(4000.0).epsilon(1e-6));
  // sheared at the switch: a = R eta / (4 mu) = 0.125; 100 (0.9 - 0.0125 + 0.166667) / 1.125 + 10
  //   = 103.7037; x 40 = 4148.15 Pa/m: a jump of 40 x 0.125 x 100 / (3 x 1.125) = 148.15 Pa/m
  CHECK(above.loss_Pa_per_m == Approx(4148.148).epsilon(1e-6));
  CHECK(kaplan::regime_switch_jump_Pa_per_m(100.0, 10.0, 100.0, kR) == Approx(148.148).epsilon(1e-5));
  CHECK(above.loss_Pa_per_m - below.loss_Pa_per_m == Approx(148.148).epsilon(1e-4));
}

TEST_CASE("Kaplan model: e and k from options, overridden per case", "[analytical]") {
  const auto standard = KaplanModel::make({});
  const auto b = standard->predict(straight_case(kB1, kQ15, 2.0));
  REQUIRE(b.sections.size() == 1);
  CHECK(b.sections[0].regime == "sheared");
  CHECK(b.sections[0].pressure_loss_Pa_per_m == Approx(11490.55).epsilon(1e-5));
  CHECK(b.total_pressure_Pa == Approx(2 * 11490.55).epsilon(1e-5));
  CHECK(b.sections[0].velocity_m_s == Approx(0.530516).epsilon(1e-5));
  CHECK(b.sections[0].wall_shear_stress_Pa == Approx(287.264).epsilon(1e-5));

  // Option e = 1 mm: eta = 2200; sheared: 2200 (0.546149) / (1 + 2200 x 6.2189e-4 = 2.368159)
  //   = 507.375; + 12.2 = 519.575; x 40 = 20783 Pa/m
  const auto thin = KaplanModel::make({{"layer_thickness_m", 0.001}});
  CHECK(thin->predict(straight_case(kB1, kQ15)).sections[0].pressure_loss_Pa_per_m ==
        Approx(20783.0).epsilon(1e-4));
  // The case's own e wins over the model's: back to 3 mm.
  Case c = straight_case(kB1, kQ15);
  c.concrete.layer_thickness_m = 0.003;
  CHECK(thin->predict(c).sections[0].pressure_loss_Pa_per_m == Approx(11490.55).epsilon(1e-5));
  // k = 0.5 doubles U: the case's filling coefficient
  c.concrete.filling_coefficient = 0.5;
  CHECK(thin->predict(c).sections[0].velocity_m_s == Approx(1.061033).epsilon(1e-5));
}

TEST_CASE("Kaplan model: bad options and cases are refused with the reason", "[analytical]") {
  CHECK_THROWS_WITH(KaplanModel::make({{"thickness", 0.003}}), Contains("no option 'thickness'"));
  CHECK_THROWS_WITH(KaplanModel::make({{"layer_thickness_m", 0.0}}), Contains("must be positive"));
  CHECK_THROWS_WITH(KaplanModel::make({{"filling_coefficient", 1.5}}), Contains("(0, 1]"));
  Case c = straight_case(kB1, 0.0);
  CHECK_THROWS_AS(KaplanModel::make({})->predict(c), UsageError);
}
