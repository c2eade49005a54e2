// The neighbour list (engine/neighbour_list.hpp): its rows are the pairs j > i closer than
// r_i + r_j + reach found by testing every pair (a clump's own pairs left out), sorted; the AVX-512
// row filter gives the portable filter's list and any thread count the same; a rebuild carries the
// histories of the pairs that stay and zeroes those of new pairs, also when it reuses the buffers
// of the list before the last.
#include <catch2/catch.hpp>
#include <algorithm>
#include <random>
#include <vector>

#include "models/dem/engine/neighbour_list.hpp"

using namespace pumpsim::dem;

namespace {

// n spheres of radii 2-5 mm in a 6 x 6 x 30 cm column, a few of them in clumps of three.
Particles random_spheres(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), rad(0.002, 0.005);
  Particles p;
  for (std::size_t i = 0; i < n; ++i) {
    p.position.push_back({0.06 * u(rng), 0.06 * u(rng), 0.3 * u(rng)});
    p.radius.push_back(rad(rng));
    p.phase.push_back(static_cast<std::uint8_t>(i % 2));
    p.clump.push_back(i % 50 < 3 ? static_cast<std::int32_t>(i / 50) : -1);
  }
  for (std::size_t i = 0; i < n; i += 50)  // a clump's members side by side
    for (std::size_t m = 1; m < 3 && i + m < n; ++m) p.position[i + m] = p.position[i] + Vec3{0.004 * m, 0, 0};
  p.velocity.assign(n, Vec3{});
  p.angular_velocity.assign(n, Vec3{});
  p.force.assign(n, Vec3{});
  p.torque.assign(n, Vec3{});
  p.mass.assign(n, 1e-3);
  p.inertia.assign(n, 1e-9);
  p.id.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.id[i] = static_cast<std::int64_t>(i);
  p.contact_count.assign(n, 0);
  return p;
}

std::vector<std::vector<std::int32_t>> brute_force_rows(const Particles& p, double reach) {
  std::vector<std::vector<std::int32_t>> rows(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (p.clump[i] >= 0 && p.clump[i] == p.clump[j]) continue;
      const double cut = p.radius[i] + p.radius[j] + reach;
      if (norm2(p.position[i] - p.position[j]) < cut * cut) rows[i].push_back(static_cast<std::int32_t>(j));
    }
  return rows;
}

std::vector<std::vector<std::int32_t>> list_rows(const NeighbourList& list) {
  std::vector<std::vector<std::int32_t>> rows(list.row_start.size() - 1);
  for (std::size_t i = 0; i + 1 < list.row_start.size(); ++i)
    rows[i].assign(list.neighbours.begin() + list.row_start[i], list.neighbours.begin() + list.row_start[i + 1]);
  return rows;
}

}  // namespace

TEST_CASE("neighbour list: the rows are the pairs in reach of testing every pair, whatever the filter and the threads",
          "[dem][neighbours]") {
  const double reach = 0.0008;
  for (const unsigned seed : {1u, 2u}) {
    const Particles p = random_spheres(3000, seed);
    const auto expected = brute_force_rows(p, reach);
    std::size_t pairs = 0;
    for (const auto& row : expected) pairs += row.size();
    REQUIRE(pairs > 2000);
    for (const bool portable : {false, true})
      for (const int threads : {1, 2, 3}) {
        NeighbourList list;
        list.portable = portable;
        double max_radius = 0;
        list.build(p, reach, threads, false, max_radius);
        CAPTURE(seed, portable, threads);
        CHECK(list_rows(list) == expected);
        CHECK(max_radius == Approx(0.005).margin(1e-4));
        for (std::size_t k = 0; k < list.neighbours.size(); ++k) REQUIRE(list.owner[k] >= 0);
        CHECK(list.shear.size() == pairs);
      }
  }
}

TEST_CASE("neighbour list: a rebuild carries the histories of the pairs that stay and zeroes the new ones",
          "[dem][neighbours]") {
  const double reach = 0.001;
  Particles p = random_spheres(2000, 3);
  NeighbourList list;
  double max_radius = 0;
  list.build(p, reach, 2, false, max_radius);
  // Each pair's spring named after its spheres; three rebuilds, the spheres moved a little between
  // them, so that pairs come and go (the third reuses the buffers of the first).
  std::mt19937 rng(4);
  std::normal_distribution<double> step(0.0, 0.0005);
  for (int build = 0; build < 3; ++build) {
    std::vector<std::vector<std::int32_t>> before = list_rows(list);
    for (std::size_t i = 0; i + 1 < list.row_start.size(); ++i)
      for (auto k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
        list.shear[static_cast<std::size_t>(k)] = {static_cast<double>(i), static_cast<double>(list.neighbours[k]), 1.0};
        list.rolling[static_cast<std::size_t>(k)] = {1.0, static_cast<double>(i), static_cast<double>(list.neighbours[k])};
      }
    for (auto& x : p.position) x += Vec3{step(rng), step(rng), step(rng)};
    list.build(p, reach, build == 1 ? 1 : 2, false, max_radius);
    CHECK(list_rows(list) == brute_force_rows(p, reach));
    std::size_t kept = 0, fresh = 0;
    for (std::size_t i = 0; i + 1 < list.row_start.size(); ++i)
      for (auto k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
        const std::int32_t j = list.neighbours[k];
        const bool stayed = std::binary_search(before[i].begin(), before[i].end(), j);
        const Vec3& s = list.shear[static_cast<std::size_t>(k)];
        const Vec3& r = list.rolling[static_cast<std::size_t>(k)];
        if (stayed) {
          ++kept;
          REQUIRE(s.x == static_cast<double>(i));
          REQUIRE(s.y == static_cast<double>(j));
          REQUIRE(r.z == static_cast<double>(j));
        } else {
          ++fresh;
          REQUIRE(s.z == 0.0);
          REQUIRE(r.x == 0.0);
        }
      }
    CAPTURE(build);
    CHECK(kept > 1000);
    CHECK(fresh > 10);
  }
}
