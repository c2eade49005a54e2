// Rest bonds (contact/rest_bond.hpp): a bonded pair follows the JKR curve of scale x gamma, breaks at
// the unbonded break point, is an ordinary contact after, and the bonds survive a list rebuild and a
// state file; checked on two held spheres against JKR's closed forms written out here.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "models/dem/contact/normal.hpp"
#include "models/dem/contact/rest_bond.hpp"
#include "models/dem/engine/simulation.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "tests/dem/jkr_curve.hpp"

using namespace pumpsim::dem;
using pumpsim::units::pi;

namespace {
// The attraction (> 0) of a JKR pair at an overlap, on the stable branch.
double bond_pull_at(double e, double r, double g, double delta) { return -pumpsim::testing::jkr_curve_force(e, r, g, pumpsim::testing::jkr_stable_radius(e, r, g, delta)); }

// Two 1 mm spheres on the x axis, held in place by the test (positions set, velocities zeroed each
// step), no damping (e = 1), no gravity, a time step so short that the half-kick's drift is nil.
struct RestBondRig {
  static constexpr double r = 1e-3, gamma = 0.1, youngs = 1e7, poisson = 0.25;
  double e_star = youngs / (2 * (1 - poisson * poisson)), r_star = r / 2;
  Simulation sim;
  RestBondRig()
      : sim([] {
          MaterialSet m;
          m.phases = {{"soft", 2500, youngs, poisson}};
          InteractionCoefficients c;
          c.restitution = 1.0;
          c.static_friction = 0.5;
          c.surface_energy_J_m2 = gamma;
          m.set_pair(0, 0, c);
          ContactModel model;
          model.normal = NormalLaw::Jkr;
          SimulationConfig cfg;
          cfg.gravity_m_s2 = {0, 0, 0};
          cfg.time_step_s = 1e-10;
          return Simulation(m, model, cfg);
        }()) {
    sim.add_particle({0, 0, 0}, {}, r, 0);
    sim.add_particle({2 * r, 0, 0}, {}, r, 0);
    sim.initialize();
  }
  // Holds sphere 0 at x0 and sphere 1 at x0 + 2r - overlap, steps once, returns the pull on sphere 0
  // towards sphere 1 (N, > 0 attractive).
  double pull(double overlap, double x0 = 0) {
    auto& p = sim.particles();
    p.position[0] = {x0, 0, 0};
    p.position[1] = {x0 + 2 * r - overlap, 0, 0};
    p.velocity[0] = p.velocity[1] = {};
    sim.step();
    return sim.particles().force[0].x;
  }
  // Touching at zero overlap, bonded with scale k in the next step.
  void bond_at_zero_overlap(double k) {
    pull(0);
    sim.bond_touching_pairs(k);
    pull(0);
  }
};
}  // namespace

TEST_CASE("Rest bonds: the bonded pair pulls with (8/3) pi K gamma R* at zero overlap, the unbonded with (8/3) pi gamma R*", "[dem][rest_bond]") {
  RestBondRig rig;
  const double unbonded = rig.pull(0);
  CHECK(unbonded == Approx(8.0 / 3 * pi * rig.gamma * rig.r_star).epsilon(1e-6));
  CHECK(rig.sim.bonded_pairs() == 0);
  const double k = 20;
  rig.sim.bond_touching_pairs(k);
  const double bonded = rig.pull(0);
  CHECK(rig.sim.bonded_pairs() == 1);
  CHECK(bonded == Approx(8.0 / 3 * pi * k * rig.gamma * rig.r_star).epsilon(1e-6));
  CHECK(std::string(rig.sim.kernel_variant()) == "scalar");
}

TEST_CASE("Rest bonds: pulled apart, the bond follows the K gamma curve, breaks at the unbonded delta_c and is lost for good", "[dem][rest_bond]") {
  RestBondRig rig;
  const double k = 20;
  rig.bond_at_zero_overlap(k);
  REQUIRE(rig.sim.bonded_pairs() == 1);
  const double delta_c = jkr_critical_overlap(rig.e_star, rig.r_star, rig.gamma);
  const double delta_c_bonded = jkr_critical_overlap(rig.e_star, rig.r_star, k * rig.gamma);
  REQUIRE(delta_c_bonded < delta_c);  // the bonded curve reaches further: the break is the bond's rule
  // On the way out, at 0.5 and 0.99 of the unbonded break overlap: the K gamma curve.
  for (const double f : {0.5, 0.99}) {
    const double d = f * delta_c;
    CHECK(rig.pull(d) == Approx(bond_pull_at(rig.e_star, rig.r_star, k * rig.gamma, d)).epsilon(1e-6));
    CHECK(rig.sim.bonded_pairs() == 1);
  }
  // Past it: no force, no bond.
  CHECK(rig.pull(1.01 * delta_c) == 0.0);
  CHECK(rig.sim.bonded_pairs() == 0);
  // Touching again: an ordinary JKR contact.
  CHECK(rig.pull(0) == Approx(8.0 / 3 * pi * rig.gamma * rig.r_star).epsilon(1e-6));
  CHECK(rig.pull(0.5 * delta_c) == Approx(bond_pull_at(rig.e_star, rig.r_star, rig.gamma, 0.5 * delta_c)).epsilon(1e-6));
  CHECK(rig.sim.bonded_pairs() == 0);
}

TEST_CASE("Rest bonds: a pair apart when the bonds are made is an ordinary contact when it touches later", "[dem][rest_bond]") {
  RestBondRig rig;
  const double delta_c = jkr_critical_overlap(rig.e_star, rig.r_star, rig.gamma);
  CHECK(rig.pull(2 * delta_c) == 0.0);  // apart (overlap below the break point)
  rig.sim.bond_touching_pairs(20);
  CHECK(rig.pull(2 * delta_c) == 0.0);
  CHECK(rig.sim.bonded_pairs() == 0);
  CHECK(rig.pull(0) == Approx(8.0 / 3 * pi * rig.gamma * rig.r_star).epsilon(1e-6));
  CHECK(rig.sim.bonded_pairs() == 0);
}

TEST_CASE("Rest bonds: kept through a neighbour-list rebuild and a state file (the same force bits)", "[dem][rest_bond]") {
  RestBondRig rig;
  const double k = 20;
  rig.bond_at_zero_overlap(k);
  const auto builds = rig.sim.neighbour_builds();
  // The pair carried 1 mm along x (more than half the skin): the list is rebuilt, the bond kept.
  rig.pull(0, 1e-3);
  const double moved = rig.pull(0, 1e-3);
  CHECK(rig.sim.neighbour_builds() > builds);
  CHECK(rig.sim.bonded_pairs() == 1);
  CHECK(moved == Approx(8.0 / 3 * pi * k * rig.gamma * rig.r_star).epsilon(1e-6));
  const std::string path = "test_rest_bond.state";
  rig.sim.save(path);
  Simulation loaded = Simulation::load(path);
  std::remove(path.c_str());
  CHECK(loaded.bonded_pairs() == 1);
  const double half_delta_c = 0.5 * jkr_critical_overlap(rig.e_star, rig.r_star, rig.gamma);
  for (Simulation* s : {&rig.sim, &loaded}) {
    auto& p = s->particles();
    p.position[0] = {1e-3, 0, 0};
    p.position[1] = {1e-3 + 2 * RestBondRig::r - half_delta_c, 0, 0};
    p.velocity[0] = p.velocity[1] = {};
    s->step();
  }
  CHECK(loaded.particles().force[0].x == rig.sim.particles().force[0].x);
  CHECK(loaded.bonded_pairs() == 1);
}

TEST_CASE("Rest bonds: refused without JKR or with a scale below 1", "[dem][rest_bond]") {
  RestBondRig rig;
  CHECK_THROWS_WITH(rig.sim.bond_touching_pairs(0.5), Catch::Contains("at least 1"));
  MaterialSet m;
  m.phases = {{"soft", 2500, 1e7, 0.25}};
  InteractionCoefficients c;
  m.set_pair(0, 0, c);
  Simulation hertz(m, ContactModel{}, SimulationConfig{});
  hertz.add_particle({0, 0, 0}, {}, 1e-3, 0);
  hertz.initialize();
  CHECK_THROWS_WITH(hertz.bond_touching_pairs(2), Catch::Contains("JKR"));
}

TEST_CASE("Rest bonds: a state file with a bond flag that is not a flag, or bonds without their scale, is refused", "[dem][rest_bond][security]") {
  RestBondRig rig;
  rig.bond_at_zero_overlap(20);
  REQUIRE(rig.sim.neighbour_count() == 1);
  const std::string path = "test_rest_bond_bad.state";
  rig.sim.save(path);
  std::string good;
  {
    std::ifstream in(path, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // The file ends with the scale (double), the bonds flag (1 byte), the flags' count (uint64) and
  // the one listed pair's flag.
  REQUIRE(good.size() > 18);
  double scale = 0;
  std::memcpy(&scale, good.data() + good.size() - 18, 8);
  REQUIRE(scale == 20.0);
  const auto refused = [&](const std::string& bytes, const std::string& what) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    try {
      (void)Simulation::load(path);
    } catch (const pumpsim::InputError& e) {
      CHECK_THAT(std::string(e.what()), Catch::Contains(what));
      return true;
    }
    return false;
  };
  std::string flag = good;
  flag.back() = 2;
  CHECK(refused(flag, "not a flag"));
  std::string no_scale = good;
  const double zero = 0;
  std::memcpy(no_scale.data() + no_scale.size() - 18, &zero, 8);
  CHECK(refused(no_scale, "without their scale"));
  std::string small = good;
  const double half = 0.5;
  std::memcpy(small.data() + small.size() - 18, &half, 8);
  CHECK(refused(small, "below 1"));
  CHECK_FALSE(refused(good, ""));
  std::remove(path.c_str());
}
