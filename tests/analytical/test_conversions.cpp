// The unit conversions used at the edges, against exact values.
#include <catch2/catch.hpp>

#include "src/core/units.hpp"

using namespace pumpsim::units;

TEST_CASE("Units: flow, length, pressure and angle conversions", "[analytical]") {
  CHECK(m3h_to_m3s(15.0) == Approx(15.0 / 3600.0).epsilon(1e-15));
  CHECK(m3h_to_m3s(36.0) == Approx(0.01).epsilon(1e-15));
  CHECK(m3s_to_m3h(m3h_to_m3s(20.0)) == Approx(20.0).epsilon(1e-15));
  CHECK(mm_to_m(100.0) == Approx(0.1).epsilon(1e-15));
  CHECK(m_to_mm(0.003) == Approx(3.0).epsilon(1e-15));
  CHECK(mpa_to_pa(0.0419) == Approx(41900.0).epsilon(1e-15));
  CHECK(pa_to_mpa(7e6) == Approx(7.0).epsilon(1e-15));
  CHECK(deg_to_rad(180.0) == Approx(pi).epsilon(1e-15));
  CHECK(rad_to_deg(0.5 * pi) == Approx(90.0).epsilon(1e-15));
}
