// The yield stress a slump and a slump-flow stand for (models/dem/slump/yield_stress.hpp) against
// closed forms: Pashias's cylinder, the limits of the cone, the inverse, Roussel & Coussot's spread
// by hand, and the two strengths of the measured B1 (Table 5).
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "models/dem/slump/yield_stress.hpp"
#include "src/core/units.hpp"

using namespace pumpsim::dem;
using pumpsim::units::pi;

TEST_CASE("Bingham slump: a cylinder gives Pashias's s/H = 1 - 2t (1 - ln 2t), t = tau0 / (rho g H)", "[dem_slump]") {
  SlumpCone cylinder;
  cylinder.top_radius_m = cylinder.bottom_radius_m = 0.05;
  cylinder.height_m = 0.3;
  const double rho = 2325, g = 9.81;
  for (const double tau : {5.0, 50.0, 200.0, 600.0}) {
    const double t = tau / (rho * g * cylinder.height_m);
    const double expected = cylinder.height_m * (1 - 2 * t * (1 - std::log(2 * t)));
    INFO("tau0 = " << tau << " Pa");
    CHECK(bingham_slump_m(cylinder, tau, rho) == Approx(expected).epsilon(1e-9));
  }
}

TEST_CASE("Bingham slump: the cone flows out at no yield stress, holds above sigma_base / 2, falls in between",
          "[dem_slump]") {
  const SlumpCone cone;  // 100 / 200 / 300 mm
  const double rho = 2325, g = 9.81;
  CHECK(bingham_slump_m(cone, 0.0, rho) == cone.height_m);
  // The stress at the base: the cone's weight over its base, rho g V / (pi R^2).
  const double base = rho * g * cone.volume_m3() / (pi * cone.bottom_radius_m * cone.bottom_radius_m);
  CHECK(bingham_slump_m(cone, 0.5 * base * 1.0001, rho) == 0.0);
  CHECK(bingham_slump_m(cone, 0.5 * base * 0.98, rho) > 0.0);
  double previous = cone.height_m;
  for (double tau = 10; tau < 0.5 * base; tau += 50) {
    const double s = bingham_slump_m(cone, tau, rho);
    CHECK(s < previous);
    previous = s;
  }
  // The inverse finds the yield stress back.
  for (const double tau : {20.0, 199.5, 400.0}) {
    const double s = bingham_slump_m(cone, tau, rho);
    CHECK(yield_stress_from_slump_Pa(cone, s, rho) == Approx(tau).epsilon(1e-7));
  }
  CHECK_THROWS_AS(yield_stress_from_slump_Pa(cone, 0.0, rho), std::invalid_argument);
  CHECK_THROWS_AS(yield_stress_from_slump_Pa(cone, 0.31, rho), std::invalid_argument);
}

TEST_CASE("Two strengths: the measured B1 (219 mm, 549 mm) stands for ~200 Pa at rest and ~79 Pa in the spread",
          "[dem_slump]") {
  const SlumpCone cone;
  const double rho = 2325, g = 9.81;
  // Roussel & Coussot by hand: Omega = pi 0.3 / 3 (0.1^2 + 0.1 x 0.05 + 0.05^2) = 5.4978e-3 m3, R = 0.2745 m.
  const double omega = pi * 0.3 / 3 * (0.01 + 0.005 + 0.0025);
  const double by_hand = 225 * rho * g * omega * omega / (128 * pi * pi * std::pow(0.2745, 5));
  CHECK(by_hand == Approx(78.78).epsilon(1e-3));
  CHECK(yield_stress_from_spread_Pa(cone.volume_m3(), 0.549, rho) == Approx(by_hand).epsilon(1e-12));
  const TwoStrengths m = two_strengths(cone, 0.219, 0.549, rho);
  CHECK(m.from_slump_Pa == Approx(199.5).epsilon(2e-3));
  CHECK(m.from_spread_Pa == Approx(78.78).epsilon(1e-3));
  CHECK(m.ratio() == Approx(2.53).epsilon(5e-3));
  // One yield stress gives one pair: at the slump's 199.5 Pa the heap would spread 455 mm, at the
  // spread's 79 Pa it would slump 262 mm (5th root: R ~ tau0^(-1/5)).
  CHECK(2 * 0.2745 * std::pow(78.78 / m.from_slump_Pa, 0.2) == Approx(0.455).epsilon(2e-3));
  CHECK(bingham_slump_m(cone, m.from_spread_Pa, rho) == Approx(0.262).epsilon(4e-3));
}
