// Slump and slump-flow read from particle positions (measure.hpp), on layouts with known answers.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "models/dem/slump/measure.hpp"

using namespace pumpsim::dem;

namespace {
struct Layout {
  std::vector<Vec3> x;
  std::vector<double> r;
  void add(double px, double py, double pz, double radius) {
    x.push_back({px, py, pz});
    r.push_back(radius);
  }
};
// One layer of spheres of radius r on a square grid of pitch 2r covering an ellipse with
// semi-axes a (along x) and b (along y), resting on the plate.
Layout ellipse_layer(double a, double b, double r) {
  Layout l;
  const double pitch = 2 * r;
  for (double px = -a; px <= a + 1e-12; px += pitch)
    for (double py = -b; py <= b + 1e-12; py += pitch)
      if ((px * px) / (a * a) + (py * py) / (b * b) <= 1 + 1e-12) l.add(px, py, r, r);
  return l;
}
}  // namespace

TEST_CASE("Slump measure: the top of a flat layer is its particles' top, a perched sphere does not move it",
          "[dem_slump]") {
  const double r = 0.004;
  Layout l = ellipse_layer(0.12, 0.12, r);
  const SlumpGauge g = gauge_for(l.r, 0.05);
  CHECK(g.column_m == Approx(0.008));
  CHECK(top_height_m(l.x, l.r, g) == Approx(2 * r).epsilon(1e-12));
  l.add(0.001, 0.0, 3 * r, r);  // one sphere sitting on the layer near the axis
  CHECK(top_height_m(l.x, l.r, g) == Approx(2 * r).epsilon(1e-12));
  // A second layer everywhere lifts it by the layer's height.
  Layout two = ellipse_layer(0.12, 0.12, r);
  const std::size_t n = two.x.size();
  for (std::size_t i = 0; i < n; ++i) two.add(two.x[i].x, two.x[i].y, 3 * r, r);
  CHECK(top_height_m(two.x, two.r, g) == Approx(4 * r).epsilon(1e-12));
  // A column standing less than half a column above its neighbours is the highest point (the
  // standard's, not a median of the columns near the axis).
  Layout bump = ellipse_layer(0.12, 0.12, r);
  std::size_t nearest = 0;
  for (std::size_t i = 0; i < bump.x.size(); ++i)
    if (std::hypot(bump.x[i].x, bump.x[i].y) < std::hypot(bump.x[nearest].x, bump.x[nearest].y)) nearest = i;
  bump.x[nearest].z += 0.6 * r;  // 0.3 of a column above its neighbours
  CHECK(top_height_m(bump.x, bump.r, g) == Approx(2.6 * r).epsilon(1e-12));
  // Nothing near the axis: 0.
  Layout far;
  far.add(0.3, 0.3, r, r);
  CHECK(top_height_m(far.x, far.r, g) == 0.0);
}

TEST_CASE("Slump measure: an elliptic spread gives its axes, the standard's mean, and ignores a stray particle",
          "[dem_slump]") {
  const double r = 0.004, a = 0.28, b = 0.24;
  Layout l = ellipse_layer(a, b, r);
  SlumpGauge g = gauge_for(l.r, 0.05);
  // Edge to edge along x: the outermost centres lie within one pitch of +-a, plus r.
  const double along_x = spread_diameter_m(l.x, l.r, g, 0);
  CHECK(along_x <= 2 * a + 2 * r + 1e-12);
  CHECK(along_x >= 2 * a + 2 * r - 2 * (2 * r));
  const SlumpFlow f = slump_flow(l.x, l.r, g);
  CHECK(f.largest_m == Approx(2 * (a + r)).margin(2 * r));
  CHECK(std::fabs(std::sin(f.largest_angle_rad)) < 0.1);  // along x (angle 0 or pi)
  CHECK(f.perpendicular_m == Approx(2 * (b + r)).margin(2 * r));
  CHECK(f.mean_m == Approx(0.5 * (f.largest_m + f.perpendicular_m)).epsilon(1e-15));
  CHECK(f.mean_m == Approx(a + b + 2 * r).margin(2 * r));
  // The diameter by direction (1 degree steps): the one read along each direction, the largest
  // among them, the ellipse's 2 (r(theta) + r) at 0, 45 and 90 degrees, r(theta) = a b /
  // sqrt(b^2 cos^2 + a^2 sin^2).
  REQUIRE(f.diameter_by_angle_m.size() == 180);
  CHECK(f.diameter_by_angle_m[0] == along_x);
  CHECK(f.diameter_by_angle_m[90] == spread_diameter_m(l.x, l.r, g, 0.5 * M_PI));
  CHECK(*std::max_element(f.diameter_by_angle_m.begin(), f.diameter_by_angle_m.end()) == f.largest_m);
  for (int deg : {0, 45, 90}) {
    const double t = deg * M_PI / 180;
    const double radius = a * b / std::sqrt(b * b * std::cos(t) * std::cos(t) + a * a * std::sin(t) * std::sin(t));
    CHECK(f.diameter_by_angle_m[deg] == Approx(2 * (radius + r)).margin(2 * 2 * r));
  }
  // A sphere that rolled 10 cm beyond the edge along x is not part of the mass.
  l.add(a + 0.1, 0, r, r);
  CHECK(spread_diameter_m(l.x, l.r, g, 0) == Approx(along_x).epsilon(1e-12));
  // One that touches the edge is.
  Layout touching = ellipse_layer(a, b, r);
  double edge = 0;
  for (const auto& x : touching.x) edge = std::max(edge, x.x);
  touching.add(edge + 2 * r, 0, r, r);
  CHECK(spread_diameter_m(touching.x, touching.r, g, 0) == Approx(along_x + 2 * r).epsilon(1e-9));
}

TEST_CASE("Slump measure: a height profile finds the surface of a conical heap", "[dem_slump]") {
  // Spheres stacked on a grid under the surface h(s) = H (1 - |s| / L).
  const double r = 0.004, H = 0.1, L = 0.2;
  Layout l;
  for (double px = -L; px <= L; px += 2 * r)
    for (double pz = r; pz + r <= H * (1 - std::fabs(px) / L) + 1e-12; pz += 2 * r) l.add(px, 0, pz, r);
  SlumpGauge g = gauge_for(l.r, 0.05);
  const HeightProfile p = height_profile(l.x, l.r, g, 0, 0.3, 0.02);
  int checked = 0;
  for (std::size_t i = 0; i < p.s_m.size(); ++i) {
    if (std::isnan(p.height_m[i])) {
      CHECK(std::fabs(p.s_m[i]) > L - 0.02);
      continue;
    }
    // The bin's highest top is below the surface at its inner edge and within one diameter of it.
    const double inner = std::max(0.0, std::fabs(p.s_m[i]) - 0.01);
    const double surface = H * (1 - inner / L);
    CHECK(p.height_m[i] <= surface + 1e-12);
    CHECK(p.height_m[i] >= surface - 2 * r - H * 0.02 / L);
    ++checked;
  }
  CHECK(checked >= 18);
}

TEST_CASE("Slump measure: the bulk of a heap, against closed forms for a sphere, a monolayer and a cubic packing",
          "[dem_slump]") {
  const double r = 0.01, pi = 3.14159265358979323846;
  // One sphere resting on the plate: under its surface lie the cylinder below its equator and the
  // upper hemisphere, pi r^2 r + (2/3) pi r^3 = (5/3) pi r^3.
  const HeapBulk one = heap_bulk({{0.0003, -0.0007, r}}, {r}, 0.002, 0.05);
  CHECK(one.solid_volume_m3 == Approx(4.0 / 3.0 * pi * r * r * r).epsilon(1e-12));
  CHECK(one.envelope_volume_m3 == Approx(5.0 / 3.0 * pi * r * r * r).epsilon(0.01));
  CHECK(one.core_points == 0);  // too thin for a core
  // A simple cubic packing of touching spheres, 12 x 12 x n about the axis: the envelope of one
  // layer is (5/3) pi r^3 a sphere (the gaps between the spheres reach the plate), each layer
  // more adds its footprints' prism pi r^2 2r; the core's solid fraction is pi / 6.
  std::vector<Vec3> x;
  std::vector<double> radii;
  const auto add_layer = [&](int k) {
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        x.push_back({(2 * i - 11) * r, (2 * j - 11) * r, (2 * k + 1) * r});
        radii.push_back(r);
      }
  };
  add_layer(0);
  const HeapBulk mono = heap_bulk(x, radii, 0.001, 0.05);
  CHECK(mono.envelope_volume_m3 == Approx(144 * 5.0 / 3.0 * pi * r * r * r).epsilon(0.01));
  for (int k = 1; k < 10; ++k) add_layer(k);
  const HeapBulk cube = heap_bulk(x, radii, 0.001, 0.05);
  CHECK(cube.envelope_volume_m3 == Approx(mono.envelope_volume_m3 + 9 * 144 * pi * r * r * 2 * r).epsilon(0.01));
  CHECK(cube.core_points > 10000);
  CHECK(cube.core_solid_fraction == Approx(pi / 6).epsilon(0.02));
  // Compacted: the same spheres overlapping by a tenth of a diameter in every direction hold more
  // of the core, and a heap of nothing holds none.
  for (auto& p : x) p = p * 0.9;
  for (auto& rr : radii) rr = r;
  CHECK(heap_bulk(x, radii, 0.001, 0.05).core_solid_fraction > 1.2 * cube.core_solid_fraction);
  CHECK(heap_bulk({}, {}, 0.002, 0.05).core_points == 0);
}

TEST_CASE("Slump measure: GB/T 50080 takes the mean of two diameters that differ by less than 50 mm", "[dem_slump]") {
  CHECK(diameters_agree_gbt(0.560, 0.5101));
  CHECK(diameters_agree_gbt(0.5101, 0.560));
  CHECK_FALSE(diameters_agree_gbt(0.560, 0.510));  // 50 mm: not less than 50
  CHECK_FALSE(diameters_agree_gbt(0.436, 0.541));
}
