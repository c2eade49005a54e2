// The slump cone's geometry and the generic region packing that fills it.
#include <catch2/catch.hpp>
#include <cmath>

#include "models/dem/mix/mix_inputs.hpp"
#include "models/dem/mix/particle_classes.hpp"
#include "models/dem/slump/cone.hpp"
#include "models/dem/mix/packing.hpp"
#include "src/core/errors.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim;
using namespace pumpsim::dem;

TEST_CASE("Slump cone: GB/T 50080 dimensions, frustum volume against its closed forms", "[dem_slump]") {
  const SlumpCone cone;
  // pi h / 3 (R^2 + R r + r^2) = 0.1 pi (0.01 + 0.005 + 0.0025) = 5.4978e-3 m^3 (by hand)
  CHECK(cone.volume_m3() == Approx(0.1 * M_PI * 0.0175).epsilon(1e-12));
  CHECK(cone.volume_m3() == Approx(5.4978e-3).epsilon(1e-4));
  // a cylinder (r = R) and a full cone (r = 0)
  CHECK(frustum_volume(0.1, 0.1, 0.3) == Approx(M_PI * 0.01 * 0.3).epsilon(1e-12));
  CHECK(frustum_volume(0.1, 0.0, 0.3) == Approx(M_PI * 0.01 * 0.3 / 3).epsilon(1e-12));
  CHECK(cone.radius_at_height(0) == Approx(0.1));
  CHECK(cone.radius_at_height(0.15) == Approx(0.075));
  CHECK(cone.radius_at_height(0.3) == Approx(0.05));
  CHECK(cone.half_angle_rad() == Approx(std::atan(0.05 / 0.3)).epsilon(1e-12));  // 9.46 deg
  const SlumpCone small = cone.scaled(0.5);
  CHECK(small.volume_m3() == Approx(cone.volume_m3() / 8).epsilon(1e-12));
}

TEST_CASE("Packing region: frustum contains and confine follow the slanted wall", "[dem_slump]") {
  const PackingRegion f = frustum_region(0.1, 0.05, 0.3);
  CHECK(f.volume_m3 == Approx(frustum_volume(0.1, 0.05, 0.3)));
  const double r = 0.005;
  CHECK(f.contains({0, 0, 0.15}, r));
  CHECK_FALSE(f.contains({0, 0, 0.004}, r));  // through the plate
  CHECK_FALSE(f.contains({0, 0, 0.297}, r));  // through the top
  // At z = 0.15 the wall is at R = 0.075; a sphere touching it has its centre r / cos(a) inside.
  const double cos_a = 0.3 / std::hypot(0.3, 0.05);
  CHECK(f.contains({0.075 - r / cos_a - 1e-9, 0, 0.15}, r));
  CHECK_FALSE(f.contains({0.075 - r / cos_a + 1e-6, 0, 0.15}, r));
  // confine brings any point inside
  for (const Vec3& p0 : {Vec3{0.2, 0.1, 0.15}, Vec3{0, 0, -1}, Vec3{-0.09, 0.02, 0.4}, Vec3{0.07, 0.07, 0.01}}) {
    Vec3 p = p0;
    f.confine(p, r);
    CHECK(f.contains(p, r * (1 - 1e-9)));
  }
  Vec3 inside{0.01, -0.02, 0.1};
  const Vec3 before = inside;
  f.confine(inside, r);
  CHECK(norm(inside - before) == 0.0);
}

namespace {
PackingSpec b1_cone_spec(double scale, double solid_fraction, std::uint64_t seed) {
  const auto ept = excess_paste_of(pumpsim::testing::bundled_dem_tables()->mix_inputs("B1"));
  const SlumpCone cone = SlumpCone{}.scaled(scale);
  PackingSpec s;
  s.region = frustum_region(cone.bottom_radius_m, cone.top_radius_m, cone.height_m);
  s.classes = particle_classes(ept, 0.008);
  s.counts = particle_counts(s.classes, solid_fraction * s.region.volume_m3);
  s.seed = seed;
  return s;
}
}  // namespace

TEST_CASE("Packing: a B1 cone has the asked counts, no overlap beyond tolerance, all inside", "[dem_slump]") {
  const PackingSpec spec = b1_cone_spec(0.5, 0.55, 3);
  const Packing p = pack_region(spec);
  std::vector<long> found(spec.classes.size(), 0);
  double volume = 0;
  for (const auto& s : p.spheres) {
    ++found[s.class_index];
    CHECK(s.radius_m == Approx(0.5 * spec.classes[s.class_index].diameter_m).epsilon(1e-14));
    CHECK(spec.region.contains(s.position, s.radius_m * (1 - 1e-9)));
    volume += 4.0 / 3.0 * M_PI * std::pow(s.radius_m, 3);
  }
  CHECK(found == spec.counts);
  CHECK(p.max_overlap_fraction <= spec.overlap_tolerance);
  CHECK(max_overlap_fraction(p.spheres) == p.max_overlap_fraction);
  CHECK(p.solid_fraction == Approx(volume / spec.region.volume_m3).epsilon(1e-12));
  CHECK(p.solid_fraction == Approx(0.55).epsilon(0.03));  // whole particles round the counts
}

TEST_CASE("Packing: the same seed gives the same packing, another seed another one", "[dem_slump]") {
  const PackingSpec spec = b1_cone_spec(0.35, 0.5, 5);
  const Packing a = pack_region(spec), b = pack_region(spec);
  PackingSpec other = spec;
  other.seed = 6;
  const Packing c = pack_region(other);
  REQUIRE(a.spheres.size() == b.spheres.size());
  REQUIRE(a.spheres.size() == c.spheres.size());
  double same = 0, differ = 0;
  for (std::size_t i = 0; i < a.spheres.size(); ++i) {
    same = std::max(same, norm(a.spheres[i].position - b.spheres[i].position));
    differ = std::max(differ, norm(a.spheres[i].position - c.spheres[i].position));
  }
  CHECK(same == 0.0);
  CHECK(differ > 1e-3);
}

TEST_CASE("Packing: refuses a solid fraction above random close packing and a sphere too large", "[dem_slump]") {
  CHECK_THROWS_AS(pack_region(b1_cone_spec(0.35, 0.66, 1)), InfeasibleError);
  PackingSpec big = b1_cone_spec(0.35, 0.3, 1);
  big.region = frustum_region(0.005, 0.005, 0.1);  // 10 mm wide: no 17.9 mm CAP fits
  CHECK_THROWS_AS(pack_region(big), InfeasibleError);
}
