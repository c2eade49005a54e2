// The pumping case with the lubricating layer at the pipe wall, short (a 0.2 m plug of ~2500
// spheres at G x 0.01, 0.3 s): in steady sliding the piston's pressure is the layer's wall stress
// over the wetted wall, dP/L = 2 tau_w / R (within 3 %, the particles' own forces on the piston
// against the layer's on them); the energy audit closes (piston work = layer + contact
// dissipation + kinetic and potential energy change, within 3 %); the layer carries the pipe's
// whole axial force (Coulomb friction off); the plug slides as a block (a flat velocity profile).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "models/dem/pump/pump_case.hpp"
#include "src/core/units.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim::dem;

namespace {
const PumpResult& layer_run() {
  static const PumpResult result = [] {
    PumpCaseSpec spec = default_pump_case();
    spec.setup.tables = pumpsim::testing::bundled_dem_tables();
    spec.setup.reduction.shear_modulus_scale = 0.01;
    spec.setup.reduction.threads = 1;
    spec.setup.layer.enabled = true;
    spec.setup.layer.bulk_yield_factor = 0;  // the tribometer's law alone: the closed forms below
    spec.setup.plug_length_m = 0.2;
    spec.setup.piston_start_m = 2.8;  // front at 3.0 m: reaches the bend at 0.4 s
    spec.startup_s = 0.1;
    spec.piston_ramp_s = 0.05;
    spec.end_time_s = 0.3;
    spec.vtk_snapshots = 0;
    spec.energy_audit = true;
    return run_pump_case(spec);
  }();
  return result;
}
}  // namespace

TEST_CASE("Pump case with the layer: one short horizontal run, checked against closed forms", "[dem_pump][layer]") {
  const PumpResult& r = layer_run();
  const double radius = 0.05, area = pumpsim::units::pi * radius * radius;
  PipeLayerSpec layer{true};
  layer.bulk_yield_factor = 0;
  const LubricatingLayerLaw law = pipe_layer_law(layer, pumpsim::Rheology{28.0, 20.1, 12.2, 2.2}, false);  // B1
  SECTION("steady sliding: dP/L = 2 tau_w / R over the wetted length, from the particles' forces") {
    double p = 0, wetted = 0, axial = 0, layer_axial = 0, viscous = 0, extent = 0;
    int n = 0;
    for (const auto& s : r.samples)
      if (s.stage == 0 && s.time_s >= 0.15) {
        p += s.piston_pressure_Pa;
        wetted += s.layer_wetted_area_m2;
        axial += s.pipe_axial_force_N;
        layer_axial += s.layer_axial_force_N;
        viscous += s.layer_viscous_force_N;
        extent += s.front_m - s.tail_m;
        ++n;
      }
    REQUIRE(n > 40);
    p /= n, wetted /= n, axial /= n, layer_axial /= n, viscous /= n, extent /= n;
    // The wall stress the layer puts on the particles, tau_w = its axial force / the wetted wall,
    // and the wetted length L = wetted / (2 pi R): the piston's pressure is (2 / R) tau_w L.
    const double tau_w = layer_axial / wetted, wetted_length = wetted / (2 * pumpsim::units::pi * radius);
    // The plug, from its tail to its front (which slumps ahead: the 0.2 m plug is 0.25-0.3 m long by
    // then), to a ring or two.
    CHECK(wetted_length == Approx(extent).epsilon(0.15));
    CHECK(p == Approx(2 * tau_w / radius * wetted_length).epsilon(0.03));
    // tau_w lies between the law's yield stress and its value at the piston's speed: the band's
    // particles slip at most as fast as the plug (they roll on the wall).
    CHECK(tau_w > law.yield_stress_Pa);
    CHECK(tau_w < layer_wall_stress_Pa(law, 1.05 * default_pump_case().setup.piston_speed_m_s));
    // The layer carries the pipe's whole axial force: the Coulomb friction of the wall contacts is off.
    CHECK(layer_axial == Approx(axial).epsilon(1e-9));
    CHECK(r.stages.layer_share_of_wall_axial_force[0] == Approx(1.0).epsilon(1e-9));
    CHECK(p * area == Approx(layer_axial).epsilon(0.03));
  }
  SECTION("the plug slides as a block on the layer: the velocity profile is flat") {
    const auto& u = r.stages.velocity_profile[0];
    CHECK(*std::max_element(u.begin(), u.end()) - *std::min_element(u.begin(), u.end()) < 0.1);
  }
  SECTION("the energy audit over the horizontal stage closes within 3 %") {
    const auto& a = r.energy_audit;
    REQUIRE(std::isfinite(a.closure));
    CHECK(a.piston_work_J > 0);
    CHECK(a.layer_dissipation_J > 0.5 * a.piston_work_J);  // the layer takes most of the work
    CHECK(std::fabs(a.closure) < 0.03);
  }
  SECTION("no particle leaves the pipe, none is lost") {
    CHECK(r.particles_final == r.particles);
    long outside = 0;
    for (const auto& s : r.samples) outside = std::max(outside, s.particles_outside);
    CHECK(outside == 0);
  }
}
