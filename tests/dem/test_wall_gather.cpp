// The force kernel's wall gather (engine/wall_gather.hpp): a sphere in a moving, turning pipe
// gives the overlap, normal, contact point and relative velocity worked out by hand, and the
// listing flags and zeroes what it should; the AVX-512 cylinder gather writes the portable gather's
// batches, flags and histories to the bit (inside and outside, bounded and not, every tail length).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "models/dem/engine/wall_gather.hpp"
#include "models/dem/engine/x86_variants.hpp"
#include "src/core/units.hpp"

using namespace pumpsim::dem;

namespace {

// Spheres and their histories with one wall of two (the gather's wall is wall 1).
struct WallSpheres {
  std::vector<Vec3> position, velocity, spin, shear, rolling;
  std::vector<double> radius, mass, cbrt_radius;
  std::vector<std::int32_t> phase;
  std::vector<std::uint8_t> listed;
  void add(Vec3 x, double r, Vec3 v = {}, Vec3 w = {}) {
    position.push_back(x), velocity.push_back(v), spin.push_back(w);
    radius.push_back(r), mass.push_back(1000 * r * r * r), cbrt_radius.push_back(std::cbrt(r));
    phase.push_back(static_cast<std::int32_t>(phase.size() % 3));
    for (int wall = 0; wall < 2; ++wall) {
      shear.push_back({1, 2, 3}), rolling.push_back({4, 5, 6});
      listed.push_back(1);
    }
  }
  WallGatherSources sources(double range, bool histories, bool sjkr, bool jkr) {
    WallGatherSources s{position.data(), velocity.data(), spin.data(), radius.data(), mass.data(), cbrt_radius.data(),
                        phase.data(), histories ? shear.data() : nullptr, histories ? rolling.data() : nullptr,
                        listed.data(), 2, 1, 2, range, sjkr, jkr};
    return s;
  }
};

// The batch's rows [0, size) as bytes, column by column.
std::string batch_rows(const WallBatch& b, int size) {
  std::string rows;
  const auto add = [&](const void* p, std::size_t bytes) { rows.append(static_cast<const char*>(p), bytes); };
  const auto e = static_cast<std::size_t>(size);
  add(b.slot, 4 * e), add(b.i, 4 * e), add(b.params, 4 * e);
  for (const double* column : {b.overlap, b.nx, b.ny, b.nz, b.vx, b.vy, b.vz, b.wx, b.wy, b.wz, b.radius, b.mass,
                               b.sjkr_area, b.cbrt_radius, b.px, b.py, b.pz})
    add(column, 8 * e);
  return rows;
}

}  // namespace

TEST_CASE("wall gather: a sphere in a moving, turning pipe, its contact by hand; the listing's flags and zeroed histories",
          "[dem][gather][walls]") {
  // A pipe of radius 50 mm along z from the origin, 0.4 m long, sliding at 0.5 m/s along its axis and
  // turning at 3 rad/s about it. Sphere 0 (r = 4 mm) at x = 47 mm, z = 0.1 m: 1 mm into the wall.
  Wall pipe = make_cylinder("pipe", 1, {0, 0, 0}, {0, 0, 1}, 0.05, 0.4);
  pipe.velocity = {0, 0, 0.5};
  pipe.angular_velocity = {0, 0, 3};
  const double range = 1e-4;
  for (const bool fast : {true, false}) {
    WallSpheres c;
    c.add({0.047, 0, 0.1}, 0.004, {0, 0, 1}, {0, 2, 0});
    c.add({0.03, 0, 0.1}, 0.004);                  // 1: far from the wall (flagged before: its histories zeroed)
    c.add({0, 0.04595, 0.2}, 0.004);               // 2: 50 um short of touching, within range: a row
    c.add({0.047, 0, -0.00005}, 0.004);            // 3: 50 um before the pipe's start: listed, not a candidate
    c.add({0.047, 0, -0.001}, 0.004);              // 4: 1 mm before it: not listed
    const WallGatherSources s = c.sources(range, true, true, true);
    const std::vector<std::int32_t> index = {0, 1, 2, 3, 4};
    WallBatch b;
    const int size = wall_gather_function(!fast)(b, pipe, s, index.data(), 5);
    CAPTURE(fast);
    REQUIRE(size == 2);
    CHECK(b.i[0] == 0);
    CHECK(b.i[1] == 2);
    CHECK(b.slot[0] == 1);      // sphere 0 x 2 walls + wall 1
    CHECK(b.params[0] == 1);    // phase 0 x 2 materials + material 1
    CHECK(b.params[1] == 2 * 2 + 1);
    CHECK(b.overlap[0] == Approx(0.001).epsilon(1e-12));
    CHECK(b.overlap[1] == Approx(-5e-5).epsilon(1e-9));
    CHECK(b.nx[0] == -1.0);     // from the wall towards the centre
    CHECK(b.ny[0] == 0.0);
    CHECK(b.ny[1] == -1.0);
    CHECK(b.px[0] == Approx(0.05).epsilon(1e-14));
    CHECK(b.pz[0] == Approx(0.1).epsilon(1e-14));
    // The sphere's point at the contact: v - (omega x n) arm = (0, 0, 1) - (0, 0, 2) 3 mm; the wall's there:
    // (0, 0, 0.5) + (0, 0, 3) x (0.05, 0, 0.1) = (0, 0.15, 0.5).
    CHECK(b.vx[0] == Approx(0.0).margin(1e-15));
    CHECK(b.vy[0] == Approx(-0.15).epsilon(1e-12));
    CHECK(b.vz[0] == Approx(0.494).epsilon(1e-12));
    CHECK(b.wy[0] == 2.0);
    CHECK(b.wz[0] == -3.0);
    CHECK(b.radius[0] == 0.004);
    CHECK(b.mass[0] == c.mass[0]);
    // sjkr: the intersection circle of radius^2 r^2 - (r - overlap)^2.
    CHECK(b.sjkr_area[0] == Approx(pumpsim::units::pi * (0.004 * 0.004 - 0.003 * 0.003)).epsilon(1e-12));
    CHECK(b.cbrt_radius[0] == c.cbrt_radius[0]);
    // Flags: 0, 2 and 3 may touch; 1 and 4 not, their histories with wall 1 zeroed (wall 0's kept);
    // 3 is no candidate, so its histories are zeroed too.
    const std::vector<std::uint8_t> flags = {c.listed[1], c.listed[3], c.listed[5], c.listed[7], c.listed[9]};
    CHECK(flags == std::vector<std::uint8_t>{1, 0, 1, 1, 0});
    CHECK(c.shear[1].x == 1.0);
    CHECK(c.shear[3].x == 0.0);
    CHECK(c.rolling[3].z == 0.0);
    CHECK(c.shear[2].y == 2.0);
    CHECK(c.shear[7].x == 0.0);
    CHECK(c.shear[9].x == 0.0);
    CHECK(c.shear[5].z == 3.0);  // a row: its spring stays for the laws
  }
}

TEST_CASE("wall gather: the AVX-512 cylinder gather writes the portable gather's batches, flags and histories to the bit",
          "[dem][gather][walls]") {
  if (!x86_64_v4()) WARN("this CPU or build has no AVX-512 wall gather: the portable one is compared with itself");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), rad(0.003, 0.005), gap(-0.006, 0.004), along(-0.01, 0.41);
  const Vec3 axis = normalized({0.2, -0.1, 1});
  const Vec3 across = normalized(cross(axis, {1, 0, 0}));
  const Vec3 origin{0.01, -0.02, 0.03};
  int cases = 0;
  for (const bool inside : {true, false})
    for (const double length : {0.4, 0.0})
      for (const bool extras : {true, false}) {
        Wall pipe = make_cylinder("pipe", 1, origin, axis, 0.05, length, inside);
        pipe.velocity = {0.1, -0.2, 0.3};
        pipe.angular_velocity = {0.5, 1.5, -2};
        WallSpheres c;
        for (int k = 0; k < 600; ++k) {
          const double r = rad(rng), turn = 3.2 * u(rng);
          const Vec3 out = rotate(across, axis, turn);
          const double rho = inside ? 0.05 - r - gap(rng) : 0.05 + r + gap(rng);
          c.add(origin + axis * along(rng) + out * rho, r, {u(rng), u(rng), u(rng)}, {10 * u(rng), 10 * u(rng), 10 * u(rng)});
        }
        c.add(origin, 0.004);  // on the axis: no direction to the wall
        for (std::size_t k = 0; k < c.listed.size(); ++k) c.listed[k] = static_cast<std::uint8_t>(k % 3 != 0);
        // Chunks of every length from 1 to 128 of an ascending list (a tail of each length).
        std::vector<std::int32_t> index;
        for (std::int32_t k = 0; k < static_cast<std::int32_t>(c.radius.size()); ++k)
          if (k % 7 != 3) index.push_back(k);
        index.push_back(static_cast<std::int32_t>(c.radius.size()) - 1);
        WallSpheres a = c;
        std::size_t at = 0;
        for (int count = 1; at < index.size(); count = count % kContactBatchSize + 1) {
          const int n = std::min(count, static_cast<int>(index.size() - at));
          WallBatch ba, bc;
          const int size_a =
              wall_gather_function()(ba, pipe, a.sources(2e-4, extras, extras, extras), index.data() + at, n);
          const int size_c =
              wall_gather_function(true)(bc, pipe, c.sources(2e-4, extras, extras, extras), index.data() + at, n);
          CAPTURE(inside, length, extras, at, n);
          REQUIRE(size_a == size_c);
          REQUIRE(size_c <= n);
          CHECK(batch_rows(ba, size_a) == batch_rows(bc, size_c));
          at += static_cast<std::size_t>(n);
          cases += size_c > 0;
        }
        CHECK(a.listed == c.listed);
        for (std::size_t k = 0; k < c.shear.size(); ++k) {
          CHECK(a.shear[k].x == c.shear[k].x);
          CHECK(a.rolling[k].z == c.rolling[k].z);
        }
        // The portable gather zeroed some histories and kept others.
        std::size_t zeroed = 0;
        for (const Vec3& h : c.shear) zeroed += h.x == 0.0;
        if (extras) CHECK(zeroed > 10);
        CHECK(zeroed < c.shear.size() / 2);
      }
  CHECK(cases > 40);
}
