// The plug generator: counts, no overlaps beyond the tolerance, inside the pipe, seeded.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>

#include "models/dem/mix/mix_inputs.hpp"
#include "models/dem/mix/particle_classes.hpp"
#include "models/dem/pump/plug.hpp"
#include "src/core/errors.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim;
using namespace pumpsim::dem;

namespace {
PlugSpec b1_spec(double mp_diameter_m, double length_m, double solid_fraction, std::uint64_t seed) {
  const auto ept = excess_paste_of(pumpsim::testing::bundled_dem_tables()->mix_inputs("B1"));
  PlugSpec s;
  s.length_m = length_m;
  s.classes = particle_classes(ept, mp_diameter_m);
  s.counts = particle_counts(s.classes, solid_fraction * M_PI * 0.05 * 0.05 * length_m);
  s.seed = seed;
  return s;
}
}  // namespace

TEST_CASE("Plug: B1 at the default solid fraction has the asked counts, no overlaps, all inside", "[dem_pump]") {
  const PlugSpec spec = b1_spec(0.008, 0.25, kDefaultPlugSolidFraction, 7);
  const auto t0 = std::chrono::steady_clock::now();
  const Plug plug = generate_plug(spec);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WARN("plug of " << plug.particles.size() << " particles in " << seconds << " s, " << plug.sweeps << " sweeps");
  std::vector<long> found(spec.classes.size(), 0);
  for (const auto& p : plug.particles) {
    ++found[p.class_index];
    CHECK(p.radius_m == Approx(0.5 * spec.classes[p.class_index].diameter_m).epsilon(1e-14));
    CHECK(std::hypot(p.position.y, p.position.z) + p.radius_m <= 0.05 + 1e-12);
    CHECK(p.position.x - p.radius_m >= -1e-12);
    CHECK(p.position.x + p.radius_m <= 0.25 + 1e-12);
  }
  CHECK(found == spec.counts);
  CHECK(plug.max_overlap_fraction <= spec.overlap_tolerance);
  CHECK(max_overlap_fraction(plug.particles) == plug.max_overlap_fraction);
  CHECK(plug.max_wall_penetration_m <= 1e-12);
  CHECK(plug.solid_fraction == Approx(kDefaultPlugSolidFraction).epsilon(0.02));
}

TEST_CASE("Plug: the same seed gives the same plug, another seed another one", "[dem_pump]") {
  const PlugSpec spec = b1_spec(0.01, 0.12, 0.55, 11);
  const Plug a = generate_plug(spec), b = generate_plug(spec);
  PlugSpec other = spec;
  other.seed = 12;
  const Plug c = generate_plug(other);
  REQUIRE(a.particles.size() == b.particles.size());
  bool same = true;
  for (size_t i = 0; i < a.particles.size(); ++i)
    same = same && a.particles[i].position.x == b.particles[i].position.x &&
           a.particles[i].position.y == b.particles[i].position.y &&
           a.particles[i].position.z == b.particles[i].position.z;
  CHECK(same);
  REQUIRE(c.particles.size() == a.particles.size());
  double moved = 0;
  for (size_t i = 0; i < a.particles.size(); ++i)
    moved = std::max(moved, norm(a.particles[i].position - c.particles[i].position));
  CHECK(moved > 0.01);
}

TEST_CASE("Plug: random, not layered: the axial density profile is flat within 15 %", "[dem_pump]") {
  const PlugSpec spec = b1_spec(0.008, 0.3, kDefaultPlugSolidFraction, 3);
  const Plug plug = generate_plug(spec);
  // Particle volume whose centre lies in each of 5 slices away from the ends: the mean solid
  // fraction per slice must match the whole plug's within 15 % (a packing piling at one end fails).
  std::vector<double> slice(5, 0.0);
  double inner = 0;
  for (const auto& p : plug.particles) {
    const double v = 4.0 / 3.0 * M_PI * std::pow(p.radius_m, 3);
    const int k = static_cast<int>((p.position.x - 0.03) / 0.048);
    if (p.position.x >= 0.03 && k >= 0 && k < 5) {
      slice[k] += v;
      inner += v;
    }
  }
  for (double v : slice) CHECK(v == Approx(inner / 5).epsilon(0.15));
}

TEST_CASE("Plug: a solid fraction above random close packing is refused before packing", "[dem_pump]") {
  CHECK_THROWS_AS(generate_plug(b1_spec(0.008, 0.2, 0.66, 1)), InfeasibleError);
  PlugSpec too_big = b1_spec(0.008, 0.2, 0.3, 1);
  too_big.pipe_radius_m = 0.008;  // a 17.9 mm CAP in a 16 mm pipe
  CHECK_THROWS_AS(generate_plug(too_big), InfeasibleError);
}
