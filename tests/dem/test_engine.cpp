// Engine: walls' geometry, registry checks, time step, determinism, save/load, instability,
// wall force records.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "models/dem/contact/registry.hpp"
#include "models/dem/engine/simulation.hpp"
#include "models/dem/output/progress.hpp"
#include "models/dem/output/time_series.hpp"
#include "models/dem/output/vtk.hpp"
#include "src/core/units.hpp"

using namespace pumpsim::dem;
using pumpsim::units::pi;

namespace {
MaterialSet engine_bed_materials(double surface_energy_J_m2 = 0) {
  MaterialSet m;
  m.phases = {{"glass", 2500, 5e7, 0.25}, {"mortar", 2200, 2e7, 0.3}};
  m.walls = {{"steel", 7750, 2e11, 0.3}};
  InteractionCoefficients c{0.3, 0.18, 0.08, surface_energy_J_m2, surface_energy_J_m2 > 0 ? 0 : 5e4};
  m.set_pair(0, 0, c);
  m.set_pair(0, 1, c);
  m.set_pair(1, 1, c);
  m.set_wall_pair(0, 0, c);
  m.set_wall_pair(1, 0, c);
  return m;
}

ContactModel bed_model() {
  ContactModel model;
  model.rolling = RollingLaw::Cdt;
  model.cohesion = CohesionLaw::Sjkr;
  return model;
}

// layer: a lubricating layer (B1's, 3 mm) at the floor and the tube for both phases.
Simulation engine_small_bed(int threads, int n = 400, const ContactModel& model = bed_model(), bool layer = false) {
  SimulationConfig cfg;
  cfg.threads = threads;
  cfg.time_step_s = 2e-5;
  MaterialSet materials = engine_bed_materials(model.normal == NormalLaw::Jkr ? 0.5 : 0);
  if (layer) {  // on the tube, made a bounded one of a second steel
    materials.walls.push_back(materials.walls[0]);
    for (const int phase : {0, 1}) {
      materials.set_wall_pair(phase, 1, {0.3, 0.18, 0.08, 0, 5e4});
      materials.set_wall_layer(phase, 1, kaplan_layer(12.2, 2.2, 0.003));
    }
  }
  Simulation sim(std::move(materials), model, cfg);
  sim.add_wall(make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}));
  sim.add_wall(make_cylinder("tube", layer ? 1 : 0, {0, 0, 0}, {0, 0, 1}, 0.03, layer ? 0.3 : 0.0));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int placed = 0;
  for (int k = 0; placed < n; ++k)
    for (int i = -3; i <= 3 && placed < n; ++i)
      for (int j = -3; j <= 3 && placed < n; ++j) {
        if (i * i + j * j > 9) continue;
        const double rr = 0.0035 + 0.0005 * u(rng);
        sim.add_particle({i * 0.0082 + 1e-4 * u(rng), j * 0.0082 + 1e-4 * u(rng), 0.005 + k * 0.0082}, {}, rr,
                         placed % 2);
        ++placed;
      }
  sim.initialize();
  return sim;
}

bool same_state(const Simulation& a, const Simulation& b) {
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  return pa.size() == pb.size() &&
         std::memcmp(pa.position.data(), pb.position.data(), pa.size() * sizeof(Vec3)) == 0 &&
         std::memcmp(pa.velocity.data(), pb.velocity.data(), pa.size() * sizeof(Vec3)) == 0 &&
         std::memcmp(pa.angular_velocity.data(), pb.angular_velocity.data(), pa.size() * sizeof(Vec3)) == 0;
}
}  // namespace

TEST_CASE("Walls: closest points of plane, disc, cylinder, torus segment and cone", "[dem][walls]") {
  const double r = 0.004;
  auto plane = make_plane("p", 0, {0, 0, 1}, {0, 0, 1});
  auto g = wall_contact_geometry(plane, {0.3, -2, 1.003}, r);
  CHECK(g.candidate);
  CHECK(g.overlap == Approx(0.001));
  CHECK(g.normal.z == Approx(1));
  auto disc = make_disc("d", 0, {0, 0, 0}, {1, 0, 0}, 0.05);
  CHECK(wall_contact_geometry(disc, {0.002, 0.01, 0}, r).overlap == Approx(0.002));
  CHECK_FALSE(wall_contact_geometry(disc, {0.002, 0.06, 0}, r).candidate);
  // Horizontal pipe along x, radius 50 mm: a sphere 47 mm off the axis overlaps by 1 mm.
  auto pipe = make_cylinder("c", 0, {0, 0, 0}, {1, 0, 0}, 0.05, 3.2);
  g = wall_contact_geometry(pipe, {1.0, 0, -0.047}, r);
  CHECK(g.overlap == Approx(0.001));
  CHECK(g.normal.z == Approx(1));
  CHECK_FALSE(wall_contact_geometry(pipe, {3.3, 0, -0.047}, r).candidate);
  // Bend: centre (3.2, 0, 0.35), in the x-z plane, from direction -z sweeping 90 deg towards +x.
  auto bend = make_torus("t", 0, {3.2, 0, 0.35}, {0, -1, 0}, {0, 0, -1}, 0.35, 0.05, pi / 2);
  const double a = pi / 4;  // half-way round the bend, 47 mm outward from the tube centre line
  const Vec3 centre_line{3.2 + 0.35 * std::sin(a), 0, 0.35 - 0.35 * std::cos(a)};
  const Vec3 outward{std::sin(a), 0, -std::cos(a)};
  g = wall_contact_geometry(bend, centre_line + outward * 0.047, r);
  REQUIRE(g.candidate);
  CHECK(g.overlap == Approx(0.001));
  CHECK(dot(g.normal, outward) == Approx(-1));
  CHECK_FALSE(wall_contact_geometry(bend, {3.2 - 0.1, 0, 0.0}, r).candidate);  // before the bend
  // Slump cone: bottom radius 100 mm, top 50 mm, height 300 mm; a sphere near the wall at mid height.
  auto cone = make_cone("k", 0, {0, 0, 0}, {0, 0, 1}, 0.1, 0.05, 0.3);
  const double slope = std::atan2(0.05, 0.3);  // generatrix leans inwards by this angle
  const double wall_r = 0.075;                 // radius at z = 0.15
  const Vec3 inward{-std::cos(slope), 0, -std::sin(slope)};
  g = wall_contact_geometry(cone, Vec3{wall_r, 0, 0.15} + inward * 0.003, r);
  CHECK(g.overlap == Approx(0.001));
  CHECK(dot(g.normal, inward) == Approx(1));
}

TEST_CASE("Walls: the quick test never skips a sphere a wall can reach, for every shape", "[dem][walls]") {
  // wall_may_touch (the distance to the surface, and the cheap limits: a plane's and a disc's back,
  // a disc's rim, a pipe's ends, a bend's start) must be true wherever the full geometry puts the
  // sphere within reach (overlap > -range); checked on random spheres in and around each wall, the
  // pump case's bend among them, up to 20 mm beyond the tube and 0.3 m past both ends of its sweep.
  struct Case {
    Wall wall;
    Vec3 low, size;  // the box the centres are drawn in (m)
  };
  const std::vector<Case> cases = {
      {make_torus("bend", 0, {3.2, 0, 0.35}, {0, -1, 0}, {0, 0, -1}, 0.35, 0.05, pi / 2), {2.9, -0.07, -0.07},
       {0.95, 0.14, 0.77}},
      {make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}), {-0.1, -0.1, -0.02}, {0.2, 0.2, 0.04}},
      {make_disc("piston", 0, {0, 0, 0}, {1, 0, 0}, 0.05), {-0.02, -0.07, -0.07}, {0.04, 0.14, 0.14}},
      {make_cylinder("pipe", 0, {0, 0, 0}, {1, 0, 0}, 0.05, 0.2), {-0.05, -0.07, -0.07}, {0.3, 0.14, 0.14}},
      {make_cylinder("post", 0, {0, 0, 0}, {0, 0, 1}, 0.02, 0.1, false), {-0.04, -0.04, -0.03}, {0.08, 0.08, 0.16}},
      {make_cone("cone", 0, {0, 0, 0}, {0, 0, 1}, 0.1, 0.05, 0.3), {-0.12, -0.12, -0.02}, {0.24, 0.24, 0.34}},
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (const Case& w : cases) {
    INFO("wall " << w.wall.name);
    int reachable = 0, skipped = 0, missed = 0;
    for (int k = 0; k < 200000; ++k) {
      const double r = 0.003 + 0.006 * u(rng), range = 0.002 * u(rng);
      const Vec3 c{w.low.x + w.size.x * u(rng), w.low.y + w.size.y * u(rng), w.low.z + w.size.z * u(rng)};
      const WallContactGeometry g = wall_contact_geometry(w.wall, c, r);
      const bool reach = g.candidate && g.overlap > -range;
      const bool may = wall_may_touch(w.wall, c, r, range);
      if (reach) ++reachable;
      if (reach && !may) ++missed;
      if (!may) ++skipped;
    }
    CHECK(missed == 0);
    CHECK(reachable > 1000);  // the check had spheres to look at
    if (w.wall.name != "cone") CHECK(skipped > 10000);  // and the quick test does skip spheres far from the wall
  }
}

TEST_CASE("Walls: a sphere off a wall's list cannot reach it after the sphere and the wall move by the margin",
          "[dem][walls]") {
  // The engine tests a wall only against its listed spheres (wall_may_touch_within at the margin,
  // the skin) until a sphere has moved half the skin or the wall's pose has changed by half of it
  // (wall_pose_change). So every sphere within reach (a candidate with overlap > -range) after such
  // moves must have been listed before them: checked on random spheres around each shape, moved by
  // up to half the margin, each wall shifted and turned by up to the other half.
  const double m = 0.002;  // the margin (m), an assumed skin of the order of the cases'
  // Each wall with the half-width of the cube about its origin the spheres are drawn in (m).
  const std::vector<std::pair<Wall, double>> walls = {
      {make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}), 0.2},
      {make_disc("piston", 0, {0, 0, 0}, {1, 0, 0}, 0.05), 0.08},
      {make_cylinder("pipe", 0, {0, 0, 0}, {1, 0, 0}, 0.05, 0.2), 0.25},
      {make_cylinder("tube", 0, {0, 0, 0}, {0, 0, 1}, 0.05, 0.0), 0.08},
      {make_cylinder("post", 0, {0, 0, 0}, {0, 0, 1}, 0.02, 0.1, false), 0.12},
      {make_torus("bend", 0, {0, 0, 0}, {0, -1, 0}, {0, 0, -1}, 0.35, 0.05, pi / 2), 0.45},
      {make_cone("cone", 0, {0, 0, 0}, {0, 0, 1}, 0.1, 0.05, 0.3), 0.35},
  };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto random_unit = [&] {
    for (;;) {
      const Vec3 a{u(rng), u(rng), u(rng)};
      if (norm2(a) > 0.01 && norm2(a) <= 1) return a * (1 / norm(a));
    }
  };
  for (const auto& [w, half_width] : walls) {
    INFO("wall " << w.name);
    int reachable = 0, skipped = 0, missed = 0, turned = 0;
    for (int k = 0; k < 100000; ++k) {
      const double r = 0.003 + 0.003 * (u(rng) + 1), range = 0.001 * (u(rng) + 1);
      // Around the wall, near its surface in one case of two.
      Vec3 c = Vec3{u(rng), u(rng), u(rng)} * half_width;
      const WallContactGeometry near = wall_contact_geometry(w, c, r);
      if (k % 2 == 0 && near.candidate) c = near.contact_point + near.normal * (r + 0.01 * u(rng));
      // The moves: the sphere by up to m / 2; the wall shifted and (one case in two) turned about
      // a random line through its origin, by up to m / 2 in all as wall_pose_change bounds it.
      const Vec3 sphere_move = random_unit() * (0.5 * m * 0.5 * (u(rng) + 1));
      Wall moved = w;
      moved.origin += random_unit() * (0.5 * m * 0.5 * (u(rng) + 1));
      if (k % 2 == 1) {
        const Vec3 about = random_unit();
        const double angle = 0.01 * u(rng);
        moved.axis = rotate(w.axis, about, angle);
        moved.reference = rotate(w.reference, about, angle);
      }
      if (wall_pose_change(w, moved, 0.009 + 0.002 + m) > 0.5 * m) continue;  // reach: largest r + range + m
      turned += k % 2;
      const WallContactGeometry g = wall_contact_geometry(moved, c + sphere_move, r);
      const bool reach = g.candidate && g.overlap > -range;
      const bool listed = wall_may_touch_within(w, c, r, range, m);
      reachable += reach;
      skipped += !listed;
      missed += reach && !listed;
    }
    CHECK(missed == 0);
    CHECK(reachable > 1000);  // the check had spheres to look at
    CHECK(skipped > 10000);   // and the list leaves out spheres far from the wall
    if (w.name != "floor" && w.name != "tube") CHECK(turned > 1000);  // turns tried where they are bounded
  }
}

TEST_CASE("Walls: the pose change is the shift of a translated wall, unbounded for a turned plane, "
          "a new size or material",
          "[dem][walls]") {
  const Wall disc = make_disc("piston", 0, {0, 0, 0}, {1, 0, 0}, 0.05);
  Wall shifted = disc;
  shifted.origin = {3e-4, 4e-4, 0};
  CHECK(wall_pose_change(disc, shifted, 0.01) == Approx(5e-4));
  CHECK(wall_pose_change(disc, disc, 0.01) == 0);
  // Turned by 1 mrad about z: the disc's rim (50 mm) and a sphere's reach (10 mm) move by 60 um;
  // the bound, 2 x 60 mm x (|d axis| + |d reference|), is a few times that, and finite.
  Wall turned = disc;
  turned.axis = rotate(disc.axis, {0, 0, 1}, 1e-3);
  turned.reference = rotate(disc.reference, {0, 0, 1}, 1e-3);
  const double bound = wall_pose_change(disc, turned, 0.01);
  CHECK(bound >= 0.06 * 1e-3);
  CHECK(bound < 1e-3);
  Wall plane = make_plane("floor", 0, {0, 0, 0}, {0, 0, 1});
  Wall tilted = plane;
  tilted.axis = rotate(plane.axis, {1, 0, 0}, 1e-6);
  CHECK(std::isinf(wall_pose_change(plane, tilted, 0.01)));
  Wall wider = disc;
  wider.radius = 0.051;
  CHECK(std::isinf(wall_pose_change(disc, wider, 0.01)));
  Wall other = disc;  // another material may carry another layer's band
  other.material = 1;
  CHECK(std::isinf(wall_pose_change(disc, other, 0.01)));
}

TEST_CASE("Engine: a wall that moves or turns towards a resting sphere from beyond the skin touches it on time",
          "[dem][walls]") {
  // No gravity, one sphere at rest (r 4 mm), so the neighbour list is never built again: the wall's
  // list must follow the wall. A disc (normal +x, radius 50 mm) either moves at 1 m/s along +x
  // towards a sphere 20 mm ahead of it on its axis (contact when 20 mm - t x 1 m/s = r: t = 16 ms),
  // or turns clockwise at 10 rad/s about z, its face sweeping towards a sphere at (10, 30, 0) mm
  // (the face's distance to the centre, 10 cos(wt) - 30 sin(wt) mm, reaches r at wt = acos(r / R) -
  // atan2(30, 10), R = 31.6 mm the centre's distance from the line of the turn: t = 19.5 ms).
  const double r = 0.004, dt = 1e-5;
  const auto first_contact_step = [&](const Vec3& centre, const Vec3& velocity, const Vec3& spin) {
    SimulationConfig cfg;
    cfg.gravity_m_s2 = {0, 0, 0};
    cfg.time_step_s = dt;
    Simulation sim(engine_bed_materials(), ContactModel{}, cfg);
    Wall disc = make_disc("piston", 0, {0, 0, 0}, {1, 0, 0}, 0.05);
    disc.velocity = velocity;
    disc.angular_velocity = spin;
    sim.add_wall(disc);
    sim.add_particle(centre, {}, r, 0);
    sim.initialize();
    for (int s = 1; s <= 5000; ++s) {
      sim.step();
      if (norm(sim.walls()[0].force) > 0) return s;
    }
    return -1;
  };
  // Moved: the face at x = t x 1 m/s touches when 0.02 - t = r.
  const int moved = first_contact_step({0.02, 0, 0}, {1, 0, 0}, {});
  CHECK(moved == Approx((0.02 - r) / 1.0 / dt).margin(1.01));
  // Turned clockwise about z: the face's distance to (10, 30, 0) mm is 10 cos(wt) - 30 sin(wt) mm.
  const double big_r = std::hypot(0.01, 0.03), contact_angle = std::acos(r / big_r) - std::atan2(0.03, 0.01);
  const int turned = first_contact_step({0.01, 0.03, 0}, {}, {0, 0, -10});
  CHECK(turned == Approx(contact_angle / 10 / dt).margin(1.01));
  CHECK(moved > 1000);  // both started well beyond the skin
  CHECK(turned > 1000);
}

TEST_CASE("Contact registry: unknown keywords and jkr with sjkr are refused, naming the laws", "[dem]") {
  CHECK_NOTHROW(make_contact_model("hertz", "viscous", "mindlin", "cdt", "sjkr"));
  CHECK_NOTHROW(make_contact_model("jkr", "viscous", "mindlin", "epsd", "none"));
  CHECK_THROWS_WITH(make_contact_model("hertz", "viscous", "mindlin", "ctd", "none"),
                    Catch::Contains("unknown rolling law 'ctd'") && Catch::Contains("cdt"));
  CHECK_THROWS_WITH(make_contact_model("jkr", "viscous", "mindlin", "cdt", "sjkr"),
                    Catch::Contains("'jkr'") && Catch::Contains("'sjkr'"));
}

TEST_CASE("Rayleigh time step: pi R sqrt(rho/G) / (0.1631 nu + 0.8766)", "[dem]") {
  const ElasticMaterial glass{"glass", 2500, 5e7, 0.25};
  // G = 5e7 / 2.5 = 2e7 Pa: pi * 0.004 * sqrt(1.25e-4) / 0.917375 = 1.53150e-4 s.
  CHECK(rayleigh_time_step(0.004, glass) == Approx(1.53150e-4).epsilon(1e-4));
  MaterialSet m = engine_bed_materials();
  Simulation sim(m, ContactModel{}, SimulationConfig{});
  sim.add_particle({0, 0, 0.01}, {}, 0.004, 0);
  sim.initialize();
  CHECK(sim.rayleigh_time_step_s() == Approx(1.53150e-4).epsilon(1e-4));
  CHECK(sim.time_step_s() == Approx(0.2 * 1.53150e-4).epsilon(1e-4));
}

TEST_CASE("Engine: the same input and thread count give bit-identical results (1 and 2 threads)", "[dem]") {
  for (int threads : {1, 2}) {
    Simulation a = engine_small_bed(threads), b = engine_small_bed(threads);
    a.run(1500);
    b.run(1500);
    INFO("threads = " << threads);
    CHECK(same_state(a, b));
    CHECK(a.contact_count() > 0);
  }
  // 1 and 2 threads agree to round-off (the sums are ordered differently).
  Simulation one = engine_small_bed(1), two = engine_small_bed(2);
  one.run(300);
  two.run(300);
  double worst = 0;
  for (std::size_t i = 0; i < one.particles().size(); ++i)
    worst = std::max(worst, norm(one.particles().position[i] - two.particles().position[i]));
  CHECK(worst < 1e-9);
}

TEST_CASE("Engine: 2 threads give 1 thread's forces when the spheres' order is scrambled (halos span the bed)",
          "[dem]") {
  // Spheres added in a shuffled order: a thread's pairs reach spheres far past its block (its
  // halo is most of the bed), which the block's owner must add in, and must kick only after the
  // barrier (a thread kicks before it only its spheres past the earlier threads' tops: kicking the
  // others early, ignoring the tops, fails this).
  auto scrambled_bed = [](int threads) {
    Simulation ordered = engine_small_bed(1);
    ordered.run(10000);  // settled into a bed
    SimulationConfig cfg = ordered.config();
    cfg.threads = threads;
    Simulation sim(engine_bed_materials(0), bed_model(), cfg);
    sim.add_wall(make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}));
    sim.add_wall(make_cylinder("tube", 0, {0, 0, 0}, {0, 0, 1}, 0.03, 0.0));
    std::vector<std::size_t> order(ordered.particles().size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::shuffle(order.begin(), order.end(), std::mt19937_64(11));
    const auto& p = ordered.particles();
    for (std::size_t k : order) {
      const std::size_t i = sim.add_particle(p.position[k], p.velocity[k], p.radius[k], p.phase[k]);
      sim.particles().angular_velocity[i] = p.angular_velocity[k];
    }
    sim.initialize();
    sim.run(20);
    return sim;
  };
  const Simulation one = scrambled_bed(1), two = scrambled_bed(2);
  const auto& p1 = one.particles();
  const auto& p2 = two.particles();
  REQUIRE(p1.size() == p2.size());
  double force_scale = 0, worst_force = 0, worst_torque = 0;
  for (std::size_t i = 0; i < p1.size(); ++i) force_scale = std::max(force_scale, norm(p1.force[i]));
  std::int64_t contacts1 = 0, contacts2 = 0;
  for (std::size_t i = 0; i < p1.size(); ++i) {
    worst_force = std::max(worst_force, norm(p1.force[i] - p2.force[i]));
    worst_torque = std::max(worst_torque, norm(p1.torque[i] - p2.torque[i]) / (force_scale * p1.radius[i]));
    contacts1 += p1.contact_count[i];
    contacts2 += p2.contact_count[i];
  }
  CHECK(one.contact_count() > 100);
  CHECK(contacts1 == contacts2);
  CHECK(worst_force < 1e-9 * force_scale);
  CHECK(worst_torque < 1e-9);
  const Vec3 floor1 = one.walls()[0].force, floor2 = two.walls()[0].force;
  CHECK(norm(floor1) > 0);
  CHECK(norm(floor1 - floor2) < 1e-9 * norm(floor1));
}

TEST_CASE("Engine: the batched pair and wall laws give the scalar loop's forces, for every combination of laws",
          "[dem]") {
  // One step from the same packed bed with the laws vectorised over batches (engine/contact_batch.hpp;
  // sphere-sphere and sphere-wall) and in the scalar loop: the same forces and torques to round-off (FMA contracts in the
  // vectorised variants). A law left out or a wrong entry of the batch table is off by O(1).
  // (Over many steps the two drift apart: CDT's torque turns with omega / |omega|, so a spin
  // near zero amplifies round-off.)
  const std::string path = "build-dem-test-batch.bin";
  {
    Simulation bed = engine_small_bed(1, 200);  // viscous, mindlin, cdt, sjkr
    bed.run(4000);  // 80 ms: fallen and packed, spinning, springs loaded
    bed.save(path);
  }
  for (NormalLaw normal : {NormalLaw::Hertz, NormalLaw::Jkr})
    for (DampingLaw damping : {DampingLaw::None, DampingLaw::Viscous})
      for (TangentialLaw tangential : {TangentialLaw::None, TangentialLaw::MindlinHistory})
        for (RollingLaw rolling : {RollingLaw::None, RollingLaw::Cdt})
          for (CohesionLaw cohesion : {CohesionLaw::None, CohesionLaw::Sjkr}) {
            if (normal == NormalLaw::Jkr && cohesion == CohesionLaw::Sjkr) continue;  // refused
            const ContactModel model{normal, damping, tangential, rolling, cohesion};
            INFO(model.describe());
            Simulation batched = Simulation::load(path), scalar = Simulation::load(path);
            const MaterialSet materials = engine_bed_materials(normal == NormalLaw::Jkr ? 0.5 : 0);
            batched.change_model(materials, model, batched.config());
            scalar.change_model(materials, model, scalar.config());
            scalar.set_batched_contacts(false);
            CHECK(std::string(batched.kernel_variant()) != "scalar");
            CHECK(std::string(scalar.kernel_variant()) == "scalar");
            batched.step();
            scalar.step();
            CHECK(batched.contact_count() > 100);
            CHECK(batched.contact_count() == scalar.contact_count());
            const Particles& a = batched.particles();
            const Particles& b = scalar.particles();
            double force_scale = 0, torque_scale = 0, force_gap = 0, torque_gap = 0;
            for (std::size_t i = 0; i < a.size(); ++i) {
              force_scale = std::max(force_scale, norm(b.force[i]));
              torque_scale = std::max(torque_scale, norm(b.torque[i]));
              force_gap = std::max(force_gap, norm(a.force[i] - b.force[i]));
              torque_gap = std::max(torque_gap, norm(a.torque[i] - b.torque[i]));
            }
            CHECK(force_gap <= 1e-10 * force_scale);
            CHECK(torque_gap <= 1e-10 * torque_scale);
            // The wall laws run batched too: the floor carries the bed alike.
            const Vec3 floor_batched = batched.walls()[0].force, floor_scalar = scalar.walls()[0].force;
            CHECK(norm(floor_scalar) > 0);
            CHECK(norm(floor_batched - floor_scalar) <= 1e-10 * norm(floor_scalar));
          }
  std::remove(path.c_str());
  // EPSD keeps its rolling springs in the scalar loop.
  ContactModel epsd = bed_model();
  epsd.rolling = RollingLaw::Epsd;
  CHECK(std::string(engine_small_bed(1, 50, epsd).kernel_variant()) == "scalar");
}

TEST_CASE("Engine: a contact that ends forgets its tangential spring (pair and wall, batched and scalar)", "[dem]") {
  // Sphere 0 slides on the floor and sphere 1 slides on sphere 0 (overlaps 10 um, 1 mm/s): their
  // springs load for 20 steps. Then both leave their contacts for one step, by 30 um (the pair
  // stays in the Verlet list, out of reach) or by 0.3 m (the list is rebuilt without it), and
  // come back: their forces must be those of spheres that did the same
  // from the start. A spring kept would give 21 steps' worth: a tangential force 21 times as large.
  const double r = 0.004, overlap = 1e-5, v = 1e-3;
  const auto place = [&](Simulation& sim) {
    Particles& p = sim.particles();
    p.position[0] = {0, 0, r - overlap};
    p.position[1] = {0, 0, 3 * r - 2 * overlap};
    p.velocity[0] = {v, 0, 0};
    p.velocity[1] = {-v, 0, 0};
    p.angular_velocity[0] = p.angular_velocity[1] = {};
  };
  const auto make = [&](bool batched) {
    SimulationConfig cfg;
    cfg.gravity_m_s2 = {0, 0, 0};
    cfg.time_step_s = 1e-6;
    Simulation sim(engine_bed_materials(), ContactModel{}, cfg);  // hertz, viscous, mindlin
    sim.add_wall(make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}));
    sim.add_particle({}, {}, r, 0);
    sim.add_particle({}, {}, r, 0);
    sim.set_batched_contacts(batched);
    sim.initialize();
    place(sim);
    return sim;
  };
  for (bool batched : {true, false})
    for (double away : {3e-5, 0.3}) {
      INFO((batched ? "batched" : "scalar") << ", away by " << away << " m");
      const auto step_away_and_back = [&](Simulation& sim) {
        place(sim);
        sim.particles().position[0].z += away;
        sim.particles().position[1].z += 3 * away;
        sim.step();
        CHECK(sim.contact_count() == 0);
        CHECK(norm(sim.walls()[0].force) == 0);
        place(sim);
        sim.step();
      };
      Simulation loaded = make(batched), fresh = make(batched);
      loaded.run(20);
      CHECK(std::fabs(loaded.particles().force[1].x) > 0);  // the pair's spring pulls sphere 1 back
      step_away_and_back(loaded);
      step_away_and_back(fresh);
      const Particles& a = loaded.particles();
      const Particles& b = fresh.particles();
      for (std::size_t i : {0, 1}) {
        INFO("sphere " << i);
        CHECK(std::fabs(b.force[i].x) > 0);
        CHECK(a.force[i].x == Approx(b.force[i].x).epsilon(1e-9));
        CHECK(a.force[i].z == Approx(b.force[i].z).epsilon(1e-9));
      }
      CHECK(loaded.walls()[0].force.x == Approx(fresh.walls()[0].force.x).epsilon(1e-9));
    }
}

TEST_CASE("Engine: a saved and loaded state continues bit-identically", "[dem]") {
  Simulation straight = engine_small_bed(2);
  straight.run(1200);
  Simulation first = engine_small_bed(2);
  first.run(600);
  const std::string path = "build-dem-test-state.bin";
  first.save(path);
  Simulation resumed = Simulation::load(path);
  std::remove(path.c_str());
  resumed.run(600);
  CHECK(resumed.step_count() == straight.step_count());
  CHECK(same_state(resumed, straight));
}

TEST_CASE("Engine: a settled bed's weight is carried by the floor (wall force record)", "[dem]") {
  Simulation sim = engine_small_bed(1, 150);
  double weight = 0;
  for (double m : sim.particles().mass) weight += m * 9.81;
  const double at_rest = 1e-4 * weight * 0.02;  // kinetic energy far below m g h
  const auto& floor = sim.walls()[0];
  const auto& tube = sim.walls()[1];
  // The floor and the tube's friction together carry the weight (Janssen); the tube takes a part.
  // Averaged over 0.04 s: a bed at rest still rings at the contacts' frequencies. Until at rest, at
  // most 1.2 s; a late slip of the pile (its time depends on round-off: the settle is chaotic) can
  // take 0.2 s more, and one during the window makes the window measure again.
  sim.run(30000);
  double carried = 0, on_floor = 0;
  const int window = 2000;
  for (int attempt = 0; attempt < 3; ++attempt) {
    for (int more = 0; more < 6 && sim.kinetic_energy_J() >= at_rest; ++more) sim.run(5000);
    carried = on_floor = 0;
    for (int s = 0; s < window; ++s) {
      sim.step();
      carried -= floor.force.z + tube.force.z;
      on_floor -= floor.force.z;
    }
    if (sim.kinetic_energy_J() < at_rest) break;
  }
  CHECK(carried / window == Approx(weight).epsilon(0.01));
  CHECK(on_floor / window > 0.5 * weight);
  CHECK(sim.kinetic_energy_J() < at_rest);
}

TEST_CASE("Engine: an unstable run stops with a message saying what to change", "[dem]") {
  MaterialSet m = engine_bed_materials();
  SimulationConfig cfg;
  cfg.time_step_s = 5e-3;  // 30 x the Rayleigh step: 1 mm per step at 0.2 m/s
  Simulation sim(m, ContactModel{}, cfg);
  sim.add_wall(make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}));
  sim.add_particle({0, 0, 0.0041}, {0, 0, -0.2}, 0.004, 0);
  sim.initialize();
  CHECK_THROWS_WITH(sim.run(1000), Catch::Contains("unstable") && Catch::Contains("lower the time step"));
}

TEST_CASE("Output: VTK snapshot, time series CSV and progress text", "[dem]") {
  Simulation sim = engine_small_bed(1, 20);
  sim.run(10);
  const std::string vtk = vtk_snapshot(sim.particles(), sim.time_s());
  CHECK(vtk.rfind("# vtk DataFile Version 3.0", 0) == 0);
  CHECK(vtk.find("POINTS 20 double") != std::string::npos);
  for (const char* field : {"velocity_m_s", "radius_m", "phase", "contact_count"})
    CHECK(vtk.find(field) != std::string::npos);
  TimeSeriesObserver ts("", 5);
  ts.add_column("kinetic_energy_J", [](const Simulation& s) { return s.kinetic_energy_J(); });
  sim.run(20, {&ts});
  CHECK(ts.rows().size() == 4);
  CHECK(ts.csv().rfind("time_s,kinetic_energy_J\n", 0) == 0);
  CHECK(progress_text(0.42, 0.084, 3.1e6, 12) == "42% t=0.0840 s  3.10e+06 particle-steps/s  12 s left");
}

namespace {
// Reads the particles after every `every`-th step (their kinetic energy), and says so; the others
// it leaves alone.
struct EveryNth : Observer {
  std::int64_t every;
  std::vector<double> energies;
  explicit EveryNth(std::int64_t n) : every(n) {}
  void on_step(const Simulation& sim) override {
    if (sim.step_count() % every == 0) energies.push_back(sim.kinetic_energy_J());
  }
  bool reads_particles_after(std::int64_t step) const override { return step % every == 0; }
};
}  // namespace

TEST_CASE("Engine: run's one-pass kicks between steps nobody reads give step by step's bits (1 and 2 threads, "
          "with and without cohesion, batched and scalar, with a lubricating layer)",
          "[dem]") {
  ContactModel plain;  // Hertz, viscous damping, history: no rolling, no cohesion
  for (const int threads : {1, 2})
    for (const bool cohesion : {true, false})
      for (const bool batched : {true, false})
      for (const bool layer : {false, true}) {
        CAPTURE(threads, cohesion, batched, layer);
        Simulation a = engine_small_bed(threads, 400, cohesion ? bed_model() : plain, layer);
        Simulation b = engine_small_bed(threads, 400, cohesion ? bed_model() : plain, layer);
        a.set_batched_contacts(batched);
        b.set_batched_contacts(batched);
        EveryNth seen(37);
        a.run(700, {&seen});  // the particles read after steps 37, 74, ...: full steps there
        std::vector<double> energies;
        for (int s = 0; s < 700; ++s) {
          b.step();
          if (b.step_count() % 37 == 0) energies.push_back(b.kinetic_energy_J());
        }
        CHECK(same_state(a, b));
        CHECK(seen.energies == energies);
        CHECK(seen.energies.size() == 18);
        CHECK(a.neighbour_builds() == b.neighbour_builds());
        CHECK(a.neighbour_builds() > 2);  // the falling bed moves beyond the skin: the skin check counts
        const auto& fa = a.particles().force;
        const auto& fb = b.particles().force;
        CHECK(std::memcmp(fa.data(), fb.data(), fa.size() * sizeof(Vec3)) == 0);  // the last step's sums
        CHECK(a.contact_count() == b.contact_count());
        // Then step by step again from the end of run: the same as b.
        a.step();
        b.step();
        CHECK(same_state(a, b));
      }
}
