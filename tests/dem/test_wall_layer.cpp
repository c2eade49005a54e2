// The lubricating-layer wall law (contact/lubricating_layer.hpp, engine/wall_layer.hpp) against
// closed forms: Kaplan's interface law, the patches' areas, a sphere sliding along a pipe wall
// (it carries its ring's area times tau_w(u)), the ring's hand-off between patches, a sphere that
// rolls without slipping (no force), the wall's reaction, and the Coulomb control (a layer that is
// off changes nothing).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "models/dem/engine/simulation.hpp"
#include "src/core/units.hpp"

using namespace pumpsim::dem;
using pumpsim::units::pi;

namespace {
constexpr double kPipeRadius = 0.05, kPipeLength = 0.064, kPatch = 0.016;
// One glass phase of the given density, one steel wall with (or without) the layer, no gravity,
// a step of 1 microsecond.
Simulation one_wall_case(const Wall& wall, const LubricatingLayerLaw& law, bool layer, bool at_centre,
                         double density_kg_m3) {
  MaterialSet m;
  m.phases = {{"glass", density_kg_m3, 1e8, 0.25}};
  m.walls = {{"steel", 7800, 2e9, 0.3}};
  m.set_pair(0, 0, {0.5, 0.3, 0.0, 0.0, 0.0});
  m.set_wall_pair(0, 0, {0.5, 0.3, 0.0, 0.0, 0.0});
  if (layer) m.set_wall_layer(0, 0, law);
  m.layer_patch_m = kPatch;
  m.layer_at_centre = at_centre;
  SimulationConfig c;
  c.gravity_m_s2 = {0, 0, 0};
  c.time_step_s = 1e-6;
  Simulation s(std::move(m), ContactModel{}, c);
  s.add_wall(wall);
  return s;
}
// A heavy sphere (its velocity does not change over a step), no gravity, a short pipe of 4 rings.
struct OneSphere {
  Simulation sim;
  LubricatingLayerLaw law;
  explicit OneSphere(const LubricatingLayerLaw& l, bool layer = true, bool at_centre = false)
      : sim(make(l, layer, at_centre)), law(l) {}
  static Simulation make(const LubricatingLayerLaw& l, bool layer, bool at_centre) {
    return one_wall_case(make_cylinder("pipe", 0, {0, 0, 0}, {1, 0, 0}, kPipeRadius, kPipeLength), l, layer, at_centre,
                         1e9);
  }
};
LubricatingLayerLaw b1_layer() { return kaplan_layer(12.2, 2.2, 0.003); }  // B1's tribometer values, e = 3 mm
}  // namespace

TEST_CASE("Layer law: Kaplan's interface law tau0_LL + (mu_LL / e) u, regularised at rest", "[dem][layer]") {
  const LubricatingLayerLaw law = b1_layer();
  CHECK(law.viscous_constant_Pa_s_m == Approx(2.2 / 0.003));
  // At the test's 0.5305 m/s (15 m3/h in 100 mm): 12.2 + 733.3 x 0.5305 = 401.2 Pa (NOTES.md).
  const double u = 15.0 / 3600 / (pi * 0.05 * 0.05);
  CHECK(layer_wall_stress_Pa(law, u) == Approx(12.2 * u / std::sqrt(u * u + 1e-4) + 2.2 / 0.003 * u).epsilon(1e-14));
  CHECK(layer_wall_stress_Pa(law, u) == Approx(401.2).epsilon(1e-3));
  CHECK(layer_wall_stress_Pa(law, 0.0) == 0.0);
  CHECK(layer_yield_stress_Pa(law, 0.01) == Approx(12.2 / std::sqrt(2.0)));  // at u = u_eps
  CHECK(layer_yield_stress_Pa(law, 10.0) == Approx(12.2).epsilon(1e-5));
}

TEST_CASE("Layer patches: the areas sum to the wall's, the torus's extrados larger", "[dem][layer]") {
  std::vector<Wall> walls = {make_cylinder("pipe", 0, {0, 0, 0}, {1, 0, 0}, 0.05, 1.0),
                             make_torus("bend", 0, {0, 0, 1}, {0, -1, 0}, {0, 0, -1}, 0.35, 0.05, 0.5 * pi)};
  std::vector<LubricatingLayerLaw> table = {b1_layer()};
  WallLayer layer;
  layer.build(walls, table, 1, 1, kPatch);
  REQUIRE(layer.active());
  double cylinder = 0, torus = 0;
  const int around_c = layer.patches_per_ring(0), around_t = layer.patches_per_ring(1);
  CHECK(around_c == static_cast<int>(std::lround(2 * pi * 0.05 / kPatch)));
  const int rings_c = static_cast<int>(std::ceil(1.0 / kPatch - 1e-9));
  const int rings_t = static_cast<int>(std::lround(0.35 * 0.5 * pi / kPatch));
  for (int k = 0; k < rings_c * around_c; ++k) cylinder += layer.patch_area_m2(0, k);
  const int first_t = rings_c * around_c;
  for (int k = first_t; k < first_t + rings_t * around_t; ++k) torus += layer.patch_area_m2(1, k);
  CHECK(cylinder == Approx(2 * pi * 0.05 * 1.0).epsilon(1e-12));
  CHECK(torus == Approx(0.5 * pi * 2 * pi * 0.05 * 0.35).epsilon(1e-12));  // sweep x 2 pi r R_b (Pappus)
  // A point at the extrados (psi = 0) and at the intrados (psi = pi) of the bend's first ring.
  const Vec3 c = walls[1].origin, start = walls[1].reference;  // the ring at phi = 0 points to -z
  const Vec3 outer = c + start * (0.35 + 0.049), inner = c + start * (0.35 - 0.049);
  const int k_out = layer.patch_of(walls, 1, outer), k_in = layer.patch_of(walls, 1, inner);
  CHECK(layer.patch_area_m2(1, k_out) > layer.patch_area_m2(1, k_in));
  CHECK(layer.patch_area_m2(1, k_out) / layer.patch_area_m2(1, k_in) ==
        Approx((0.35 + 0.05 * std::cos(pi / around_t)) / (0.35 - 0.05 * std::cos(pi / around_t))).epsilon(0.01));
}

TEST_CASE("Layer: tested on the engine's wall lists, it gives the forces of testing every sphere, to the bit",
          "[dem][layer]") {
  // A pipe and a bend with B1's layer, 4000 spheres drawn in and around them with random
  // velocities and spins. The layer applied with per-wall lists of the spheres that may be within
  // its band (wall_may_touch_within at band_reach, the engine's test) must give each sphere, each
  // wall and the step's record what it gives testing every sphere; then, with every sphere moved
  // to the pipe's axis (out of every band), no force is left on any sphere from the step before.
  std::vector<Wall> walls = {make_cylinder("pipe", 0, {0, 0, 0}, {1, 0, 0}, 0.05, 0.5),
                             make_torus("bend", 0, {0.5, 0, 0.35}, {0, -1, 0}, {0, 0, -1}, 0.35, 0.05, 0.5 * pi)};
  WallLayer listed, every;
  listed.build(walls, {b1_layer()}, 1, 1, kPatch);
  every.build(walls, {b1_layer()}, 1, 1, kPatch);
  REQUIRE(listed.band_reach(0) == 0.003);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  Particles p;
  for (int k = 0; k < 4000; ++k) {
    const double r = 0.004 + 0.002 * u(rng);
    Vec3 x{0.45 + 0.5 * u(rng), 0.06 * u(rng), 0.45 + 0.5 * u(rng)};
    if (k % 2 == 0) x = {0.25 + 0.25 * u(rng), 0.06 * u(rng), 0.06 * u(rng)};  // half of them along the pipe
    p.position.push_back(x);
    p.velocity.push_back({u(rng), u(rng), u(rng)});
    p.angular_velocity.push_back({100 * u(rng), 100 * u(rng), 100 * u(rng)});
    p.radius.push_back(r);
    p.mass.push_back(2500 * 4.0 / 3.0 * pi * r * r * r);
    p.inertia.push_back(0.4 * p.mass.back() * r * r);
    p.phase.push_back(0);
  }
  const auto lists = [&] {
    std::vector<std::vector<std::int32_t>> near(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w)
      for (std::size_t i = 0; i < p.size(); ++i)
        if (wall_may_touch_within(walls[w], p.position[i], p.radius[i], listed.band_reach(w), 1e-3))
          near[w].push_back(static_cast<std::int32_t>(i));
    return near;
  };
  const auto apply_both = [&](const std::vector<std::vector<std::int32_t>>& near) {
    std::vector<Vec3> f_listed(p.size()), t_listed(p.size()), f_every(p.size()), t_every(p.size());
    std::vector<Wall> w_listed = walls, w_every = walls;
    listed.apply(p, w_listed, f_listed.data(), t_listed.data(), 1e-5, 2, &near);
    every.apply(p, w_every, f_every.data(), t_every.data(), 1e-5, 1);
    int differ = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      differ += !(f_listed[i].x == f_every[i].x && f_listed[i].y == f_every[i].y && f_listed[i].z == f_every[i].z &&
                  t_listed[i].x == t_every[i].x && t_listed[i].y == t_every[i].y && t_listed[i].z == t_every[i].z &&
                  listed.particle_force()[i].x == every.particle_force()[i].x);
    CHECK(differ == 0);
    for (std::size_t w = 0; w < walls.size(); ++w) {
      CHECK(w_listed[w].force.x == w_every[w].force.x);
      CHECK(w_listed[w].torque.y == w_every[w].torque.y);
    }
    CHECK(listed.last().band_particles == every.last().band_particles);
    CHECK(listed.last().occupied_patches == every.last().occupied_patches);
    CHECK(listed.last().wetted_area_m2 == every.last().wetted_area_m2);
    CHECK(listed.last().power_W == every.last().power_W);
  };
  const auto near = lists();
  CHECK(near[0].size() + near[1].size() < p.size());  // the lists leave spheres out
  apply_both(near);
  CHECK(listed.last().band_particles > 300);  // a band to compare
  CHECK(listed.last().occupied_rings > 20);
  for (auto& x : p.position) x = {0.25, 0, 0};
  apply_both(lists());
  CHECK(listed.last().band_particles == 0);
  double left = 0;
  for (const Vec3& f : listed.particle_force()) left += norm(f);
  CHECK(left == 0);
}

TEST_CASE("Layer: a sphere sliding along a pipe wall feels its ring's area times tau_w(u)", "[dem][layer]") {
  const LubricatingLayerLaw law = b1_layer();
  OneSphere one(law);
  Simulation& sim = one.sim;
  const double r = 0.004, gap = 0.001, u = 0.53;
  // Near the bottom of the wall, in the second ring, sliding along the axis.
  sim.add_particle({0.024, 0, -(kPipeRadius - r - gap)}, {u, 0, 0}, r, 0);
  sim.initialize();
  sim.step();
  const Vec3 f = sim.particles().force[0];
  const double ring_area = 2 * pi * kPipeRadius * kPatch;  // one particle: its patch takes the ring's area
  const double expected = ring_area * layer_wall_stress_Pa(law, u);
  CHECK(-f.x == Approx(expected).epsilon(0.01));
  CHECK(-f.x == Approx(expected).epsilon(1e-6));  // the closed form, to round-off
  CHECK(std::fabs(f.y) < 1e-9 * expected);
  CHECK(std::fabs(f.z) < 1e-9 * expected);
  // The force acts at the sphere's point nearest the wall: a torque r n x f about the centre.
  const Vec3 t = sim.particles().torque[0];
  CHECK(t.y == Approx(r * expected).epsilon(1e-6));  // (0, 0, -r) x (-F, 0, 0) = (0, F r, 0)
  // The wall receives the opposite.
  CHECK(sim.walls()[0].force.x == Approx(expected).epsilon(1e-6));
  const LayerStepRecord rec = sim.layer_record();
  CHECK(rec.band_particles == 1);
  CHECK(rec.occupied_rings == 1);
  CHECK(rec.wetted_area_m2 == Approx(ring_area).epsilon(1e-12));
  CHECK(rec.power_W == Approx(expected * u).epsilon(1e-6));
  CHECK(rec.yield_force_N + rec.viscous_force_N == Approx(expected).epsilon(1e-6));
}

TEST_CASE("Layer: outside the band, nothing; rolling without slip, nothing", "[dem][layer]") {
  const LubricatingLayerLaw law = b1_layer();
  const double r = 0.004, u = 0.53;
  {
    OneSphere one(law);
    one.sim.add_particle({0.024, 0, -(kPipeRadius - r - 1.5 * law.thickness_m)}, {u, 0, 0}, r, 0);
    one.sim.initialize();
    one.sim.step();
    CHECK(norm(one.sim.particles().force[0]) == 0.0);
  }
  {
    // The point nearest the wall (the bottom) at rest: v + omega x (-r n) = 0 with n = +z (wall to centre).
    OneSphere one(law);
    const double gap = 0.001;
    one.sim.add_particle({0.024, 0, -(kPipeRadius - r - gap)}, {u, 0, 0}, r, 0);
    one.sim.particles().angular_velocity[0] = {0, u / r, 0};  // omega x (0, 0, -r) = (-u, 0, 0)
    one.sim.initialize();
    one.sim.step();
    CHECK(norm(one.sim.particles().force[0]) < 1e-9);
  }
}

TEST_CASE("Layer at the centre (the LIGGGHTS deck's approximation): a rolling sphere slides, no torque", "[dem][layer]") {
  // The same rolling sphere as above: its point nearest the wall at rest, its centre at u. At the
  // centre the layer sees the centre's velocity: the ring's area times tau_w(u), at the centre.
  const LubricatingLayerLaw law = b1_layer();
  const double r = 0.004, gap = 0.001, u = 0.53;
  OneSphere one(law, true, true);
  one.sim.add_particle({0.024, 0, -(kPipeRadius - r - gap)}, {u, 0, 0}, r, 0);
  one.sim.particles().angular_velocity[0] = {0, u / r, 0};
  one.sim.initialize();
  one.sim.step();
  const double expected = 2 * pi * kPipeRadius * kPatch * layer_wall_stress_Pa(law, u);
  CHECK(-one.sim.particles().force[0].x == Approx(expected).epsilon(1e-6));
  CHECK(norm(one.sim.particles().torque[0]) < 1e-12 * expected * r);
  CHECK(one.sim.walls()[0].force.x == Approx(expected).epsilon(1e-6));
  CHECK(one.sim.layer_record().power_W == Approx(expected * u).epsilon(1e-6));
}

TEST_CASE("Layer: a ring's area is shared by its occupied patches, an empty ring carries nothing", "[dem][layer]") {
  const LubricatingLayerLaw law = b1_layer();
  OneSphere one(law);
  Simulation& sim = one.sim;
  const double r = 0.004, gap = 0.001, u = 0.53, d = kPipeRadius - r - gap;
  sim.add_particle({0.024, 0, -d}, {u, 0, 0}, r, 0);      // bottom of ring 1
  sim.add_particle({0.024, 0, d}, {u, 0, 0}, r, 0);       // top of ring 1 (another patch)
  sim.add_particle({0.024, 0, -d + 2.5 * r}, {u, 0, 0}, r, 0);  // far from the wall: no share
  sim.initialize();
  sim.step();
  const auto& f = sim.particles().force;
  const double ring = 2 * pi * kPipeRadius * kPatch * layer_wall_stress_Pa(law, u);
  CHECK(-(f[0].x + f[1].x) == Approx(ring).epsilon(1e-6));
  CHECK(f[0].x == Approx(f[1].x).epsilon(1e-9));
  CHECK(norm(f[2]) == 0.0);
  const LayerStepRecord rec = sim.layer_record();
  CHECK(rec.occupied_patches == 2);
  CHECK(rec.occupied_rings == 1);  // rings 0, 2 and 3 hold no particle: no force there
}

TEST_CASE("Layer: where it is on, the wall's Coulomb friction is off; off, nothing changes", "[dem][layer]") {
  LubricatingLayerLaw law = b1_layer();
  {
    OneSphere one(law);
    one.sim.add_particle({0.024, 0, -(kPipeRadius - 0.0039)}, {}, 0.004, 0);
    one.sim.initialize();
    CHECK(one.sim.wall_pair_parameters(0, 0).friction == 0.0);
  }
  {
    law.reach_through = true;  // aggregate reaching through keeps its friction
    OneSphere one(law);
    one.sim.add_particle({0.024, 0, -(kPipeRadius - 0.0039)}, {}, 0.004, 0);
    one.sim.initialize();
    CHECK(one.sim.wall_pair_parameters(0, 0).friction == Approx(0.3));
    one.sim.particles().velocity[0] = {0.53, 0, 0};
    one.sim.step();
    CHECK(one.sim.layer_record().reach_through == 1);
    CHECK(one.sim.layer_record().band_particles == 0);
  }
  // The control: a table whose entries are off gives the run without a table, bit for bit.
  const auto run = [](bool table) {
    OneSphere one(LubricatingLayerLaw{}, table);
    const double d = kPipeRadius - 0.0038;  // touching the wall
    for (int k = 0; k < 6; ++k)
      one.sim.add_particle({0.01 + 0.009 * k, d * std::sin(0.05 * k), -d * std::cos(0.05 * k)}, {0.3, 0.01 * k, -0.05},
                           0.004, 0);
    one.sim.initialize();
    one.sim.run(200);
    return one.sim.particles().position;
  };
  const auto a = run(false), b = run(true);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].x == b[i].x);
    CHECK(a[i].y == b[i].y);
    CHECK(a[i].z == b[i].z);
  }
}

namespace {
// A plate (a plane with a patched extent: walls.hpp) carrying B1's layer, no gravity; a glass
// sphere of 8 mm in the layer's band above it.
constexpr double kPlateHalf = 0.1;
Simulation plate_case(const LubricatingLayerLaw& law, bool at_centre, double density_kg_m3) {
  Wall plate = make_plane("plate", 0, {0, 0, 0}, {0, 0, 1});
  plate.radius = kPlateHalf;
  return one_wall_case(plate, law, true, at_centre, density_kg_m3);
}
}  // namespace

TEST_CASE("Layer on a plate: square patches cover its extent, a sliding sphere feels its patch's area times tau_w(u)",
          "[dem][layer]") {
  std::vector<Wall> walls = {make_plane("plate", 0, {0, 0, 0}, {0, 0, 1})};
  walls[0].radius = kPlateHalf;
  WallLayer layer;
  layer.build(walls, {b1_layer()}, 1, 1, kPatch);
  REQUIRE(layer.active());
  const int per_side = static_cast<int>(std::ceil(2 * kPlateHalf / kPatch - 1e-9));  // 13
  const double side = 2 * kPlateHalf / per_side, area = side * side;
  double total = 0;
  for (int k = 0; k < per_side * per_side; ++k) total += layer.patch_area_m2(0, k);
  CHECK(total == Approx(4 * kPlateHalf * kPlateHalf).epsilon(1e-12));
  // Points one patch apart fall in neighbouring patches; a point beyond the extent in the edge patch.
  const int k0 = layer.patch_of(walls, 0, {0.001, 0.001, 0});
  CHECK(layer.patch_of(walls, 0, {0.001 + side, 0.001, 0}) != k0);
  CHECK(layer.patch_of(walls, 0, {0.001, 0.001 + side, 0}) != k0);
  CHECK(layer.patch_of(walls, 0, {5.0, 5.0, 0}) == layer.patch_of(walls, 0, {kPlateHalf - 1e-4, kPlateHalf - 1e-4, 0}));
  // An unbounded plane cannot be divided.
  walls[0].radius = 0;
  CHECK_THROWS_AS(layer.build(walls, {b1_layer()}, 1, 1, kPatch), std::invalid_argument);

  const LubricatingLayerLaw law = b1_layer();
  Simulation sim = plate_case(law, false, 1e9);  // heavy: the velocity does not change over a step
  const double r = 0.004, u = 0.2;
  sim.add_particle({0.003, 0.002, r + 0.001}, {u, 0, 0}, r, 0);  // a 1 mm gap: in the 3 mm band
  sim.initialize();
  sim.step();
  const double expected = area * layer_wall_stress_Pa(law, u);  // alone in its patch: the patch's area
  CHECK(-sim.particles().force[0].x == Approx(expected).epsilon(1e-6));
  CHECK(sim.particles().torque[0].y == Approx(r * expected).epsilon(1e-6));  // (0, 0, -r) x (-F, 0, 0) = (0, F r, 0)
  CHECK(sim.walls()[0].force.x == Approx(expected).epsilon(1e-6));
  CHECK(sim.layer_record().band_particles == 1);
  CHECK(sim.layer_record().wetted_area_m2 == Approx(area).epsilon(1e-12));
}

TEST_CASE("Layer on a plate: a sliding sphere slows as the closed form of m du/dt = -A (tau0 + eta u)",
          "[dem][layer]") {
  // Bingham drag on a patch of area A: u(t) = (u0 + tau0 / eta) exp(-t / T) - tau0 / eta with T = m / (A eta)
  // when the force acts at the centre; at the point nearest the plate the force also spins the sphere,
  // du/dt = -F (1 / m + r^2 / I) = -3.5 F / m for a solid sphere: T = m / (3.5 A eta).
  LubricatingLayerLaw law = b1_layer();
  law.regularisation_speed_m_s = 1e-4;  // the yield term within 1e-5 of tau0 above 0.02 m/s
  const double r = 0.004, rho = 2487, m = rho * 4.0 / 3 * pi * r * r * r, u0 = 0.5;
  const int per_side = static_cast<int>(std::ceil(2 * kPlateHalf / kPatch - 1e-9));
  const double area = std::pow(2 * kPlateHalf / per_side, 2);
  const double eta = law.viscous_constant_Pa_s_m, v_yield = law.yield_stress_Pa / eta;
  for (const bool at_centre : {true, false}) {
    Simulation sim = plate_case(law, at_centre, rho);
    sim.add_particle({0.0005, 0.0005, r + 0.001}, {u0, 0, 0}, r, 0);
    sim.initialize();
    const double T = m / ((at_centre ? 1.0 : 3.5) * area * eta);
    for (const double t_end : {0.2 * T, 1.0 * T, 2.0 * T}) {
      sim.run(std::llround((t_end - sim.time_s()) / sim.time_step_s()));
      const auto& p = sim.particles();
      const double slip = p.velocity[0].x - (at_centre ? 0.0 : p.angular_velocity[0].y * r);  // the point nearest the plate
      const double expected = (u0 + v_yield) * std::exp(-sim.time_s() / T) - v_yield;
      INFO("at_centre " << at_centre << ", t = " << sim.time_s() << " s, T = " << T << " s");
      REQUIRE(expected > 0.02);
      CHECK(slip == Approx(expected).epsilon(2e-3));
      if (at_centre) CHECK(p.angular_velocity[0].y == 0.0);
    }
  }
}
