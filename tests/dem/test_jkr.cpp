// JKR in EDEM's form: the curve, pull-off under force and displacement control, equilibrium.
#include <catch2/catch.hpp>
#include <cmath>

#include "models/dem/contact/normal.hpp"
#include "models/dem/engine/simulation.hpp"
#include "tests/dem/jkr_curve.hpp"
#include "src/core/units.hpp"

using namespace pumpsim::dem;
using pumpsim::units::pi;

namespace {
using pumpsim::testing::jkr_curve_force;
using pumpsim::testing::jkr_curve_overlap;
using pumpsim::testing::jkr_stable_radius;

// A 1 mm sphere on a plane wall, JKR, soft enough for short runs.
struct JkrRig {
  double e_star = 0, r = 1e-3, gamma = 0.1, mass = 0;
  Simulation sim;
  explicit JkrRig(double restitution = 0.3)
      : sim([&] {
          MaterialSet m;
          m.phases = {{"soft", 2500, 1e7, 0.25}};
          m.walls = {{"soft wall", 2500, 1e7, 0.25}};
          InteractionCoefficients c;
          c.restitution = restitution;
          c.static_friction = 0.5;
          c.surface_energy_J_m2 = 0.1;
          m.set_pair(0, 0, c);
          m.set_wall_pair(0, 0, c);
          ContactModel model;
          model.normal = NormalLaw::Jkr;
          SimulationConfig cfg;
          cfg.gravity_m_s2 = {0, 0, 0};
          return Simulation(m, model, cfg);
        }()) {
    e_star = 1e7 / (2 * (1 - 0.25 * 0.25));
    sim.add_wall(make_plane("plate", 0, {0, 0, 0}, {0, 0, 1}));
    sim.add_particle({0, 0, r}, {}, r, 0);  // touching
    sim.initialize();
    mass = sim.particles().mass[0];
  }
  double overlap() const { return r - sim.particles().position[0].z; }
};
}  // namespace

TEST_CASE("JKR (EDEM form): the curve F(a), delta(a), F(a_c) = -1.5 pi gamma R*, largest pull 3 pi gamma R*, stable-branch solver", "[dem][jkr]") {
  const double e = 3e9, r = 5e-3, g = 0.374;
  const double a_c = jkr_critical_contact_radius(e, r, g);
  CHECK(a_c == Approx(std::cbrt(9 * pi * g * r * r / (2 * e) * (0.75 - 1 / std::sqrt(2.0)))).epsilon(1e-12));
  // EDEM's pull-off force is the curve's value at a_c.
  CHECK(-jkr_curve_force(e, r, g, a_c) == Approx(1.5 * pi * g * r).epsilon(1e-9));
  CHECK(jkr_edem_pull_off(r, g) == Approx(1.5 * pi * g * r).epsilon(1e-12));
  // The largest pull on the curve: scan a.
  double largest = 0;
  for (int k = 1; k < 200000; ++k) largest = std::max(largest, -jkr_curve_force(e, r, g, a_c * 3 * k / 200000.0));
  CHECK(largest == Approx(3 * pi * g * r).epsilon(1e-6));
  CHECK(jkr_max_pull(r, g) == Approx(3 * pi * g * r).epsilon(1e-12));
  // The solver returns the stable-branch contact radius; force and overlap follow the curve.
  for (double factor : {-0.99, -0.5, 0.0, 0.5, 2.0, 20.0, 500.0}) {
    const double delta = factor * std::fabs(jkr_curve_overlap(e, r, g, a_c));
    const double a = jkr_contact_radius(e, r, g, delta);
    CHECK(a == Approx(jkr_stable_radius(e, r, g, delta)).epsilon(1e-9));
    CHECK(jkr_curve_overlap(e, r, g, a) == Approx(delta).margin(1e-12 * r));
    CHECK(jkr_force_from_contact_radius(e, r, g, a) == Approx(jkr_curve_force(e, r, g, a)).epsilon(1e-12));
  }
}

TEST_CASE("JKR: the solver's constants and its lane form (fixed steps) give the early-exit bits down to the break point", "[dem][jkr]") {
  const double e = 3e9, g = 0.374;
  const JkrConstants k = jkr_constants(e, g);
  CHECK(k.c == Approx(std::sqrt(4 * pi * g / e)).epsilon(1e-15));
  CHECK(k.adhesion == Approx(4 * std::sqrt(pi * g * e)).epsilon(1e-15));
  for (double r : {1e-4, 2e-3, 5e-3, 0.02}) {
    const double delta_c = jkr_critical_overlap(e, r, g);
    // delta_c = R*^(1/3) x a constant of the pair.
    CHECK(k.critical_overlap_per_cbrt_r * std::cbrt(r) == Approx(delta_c).epsilon(1e-12));
    // From EDEM's break point (where the solver needs the most steps, 6) to far into compression.
    for (int step = 0; step <= 3200; ++step) {  // to 1.5e5 |delta_c|
      const double delta = delta_c + (step < 2000 ? step * 1e-3 : std::pow(1.01, step - 2000)) * std::fabs(delta_c);
      const double early = jkr_contact_radius<false>(k, r, std::cbrt(r), delta);
      const double lanes = jkr_contact_radius<true>(k, r, std::cbrt(r), delta);
      if (early != lanes) FAIL_CHECK("r " << r << " delta " << delta << ": " << early << " vs " << lanes);
    }
  }
}

TEST_CASE("JKR: pulled slowly under force control, the pair lets go at 3 pi gamma R* (within 1 %)", "[dem][jkr]") {
  JkrRig rig;
  const double pull_max = 3 * pi * rig.gamma * rig.r;
  // Settle at zero load, then raise a body force away from the plate linearly over 2.5 s.
  for (int s = 0; s < 20000; ++s) rig.sim.step();
  const double ramp_s = 2.5, t0 = rig.sim.time_s();
  double pull_at_release = -1;
  const double delta_c = jkr_critical_overlap(rig.e_star, rig.r, rig.gamma);
  while (rig.sim.time_s() - t0 < 2 * ramp_s) {
    const double pull = 1.5 * pull_max * (rig.sim.time_s() - t0) / ramp_s;
    rig.sim.set_gravity({0, 0, pull / rig.mass});
    rig.sim.step();
    if (rig.overlap() < delta_c) {
      pull_at_release = pull;
      break;
    }
  }
  REQUIRE(pull_at_release > 0);
  CHECK(pull_at_release == Approx(pull_max).epsilon(0.01));
}

TEST_CASE("JKR: pulled apart under displacement control, the contact breaks at delta_c with the stable-branch force 1.832 pi gamma R* (within 1 %), not 1.5", "[dem][jkr]") {
  // The plate moves away slowly while the sphere is held. The force follows the stable branch
  // and vanishes at EDEM's cut-off delta_c. There the stable branch has a > a_c (delta(a) has
  // its minimum at a^3 = pi gamma R*^2 / (4 E*) > a_c^3), so the last force is F(a(delta_c)),
  // 1.832 pi gamma R*, not F(a_c) = 1.5 pi gamma R*, which lies on the unstable branch.
  // No damping (e = 1): the held sphere's half-step velocity would otherwise add a damping force.
  JkrRig rig(1.0);
  const double delta_c = jkr_critical_overlap(rig.e_star, rig.r, rig.gamma);
  auto& wall = rig.sim.wall(0);
  wall.velocity = {0, 0, -1e-5};  // slow: damping adds < 0.1 % to the force
  double last_force = 0, break_overlap = 0;
  const Vec3 hold{0, 0, rig.r - 2 * std::fabs(delta_c)};
  rig.sim.particles().position[0] = hold;
  for (int s = 0; s < 400000; ++s) {
    rig.sim.particles().position[0] = hold;
    rig.sim.particles().velocity[0] = {};
    rig.sim.step();
    const double overlap = rig.r - (hold.z - rig.sim.walls()[0].origin.z);
    const double f = rig.sim.walls()[0].force.z;  // on the wall: > 0 when the sphere pulls it
    if (f == 0 && last_force != 0) {
      break_overlap = overlap;
      break;
    }
    last_force = f;
  }
  REQUIRE(break_overlap < 0);
  const double step_delta = 1e-5 * rig.sim.time_step_s();
  CHECK(break_overlap == Approx(delta_c).margin(2 * step_delta + 0.01 * std::fabs(delta_c)));
  const double a_break = jkr_stable_radius(rig.e_star, rig.r, rig.gamma, delta_c);
  const double expected = -jkr_curve_force(rig.e_star, rig.r, rig.gamma, a_break);
  CHECK(last_force == Approx(expected).epsilon(0.01));
  // In units A^3 = pi gamma R*^2 / E*: delta_c = -1.18643 A^2/R* is met at a = 0.68273 A, where
  // F = [4/3 (a/A)^3 - 4 (a/A)^1.5] pi gamma R* = -1.83218 pi gamma R* (docs/dem-engine.md, JKR conventions).
  CHECK(expected / (pi * rig.gamma * rig.r) == Approx(1.83218).epsilon(1e-4));
}

TEST_CASE("JKR: a sphere resting on a plane holds at the JKR equilibrium overlap", "[dem][jkr]") {
  JkrRig rig(0.2);
  const double g = 9.81;
  rig.sim.set_gravity({0, 0, -g});
  for (int s = 0; s < 60000; ++s) rig.sim.step();
  // Hand solution: F(a) = m g on the stable branch, by bisection on a.
  double lo = std::cbrt(9 * pi * rig.gamma * rig.r * rig.r / (4 * rig.e_star)), hi = 1e-2;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (jkr_curve_force(rig.e_star, rig.r, rig.gamma, mid) < rig.mass * g ? lo : hi) = mid;
  }
  const double delta_eq = jkr_curve_overlap(rig.e_star, rig.r, rig.gamma, 0.5 * (lo + hi));
  CHECK(rig.overlap() == Approx(delta_eq).epsilon(0.01));
  CHECK(std::fabs(rig.sim.particles().velocity[0].z) < 1e-6);
}
