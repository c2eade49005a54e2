// The force kernel's pair gather (engine/pair_gather.hpp): the AVX-512 one writes the batches of the
// portable one to the bit (each pair's radii those of its spheres), the portable one keeps exactly the pairs closer than r_i + r_j + range
// (a pair at that distance is out), and neither fills a batch past its size; the kinematic gather
// writes each pair's v_i - v_j, omega_i and omega_j, both versions alike.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "models/dem/engine/pair_gather.hpp"

using namespace pumpsim::dem;

namespace {

// A random list: n spheres in a box, rows of 0 to 12 partners j > i, radii 3-5 mm, three phases,
// springs all different.
struct GatherList {
  std::vector<SphereRow> spheres;
  std::vector<std::int32_t> phase, owner, neighbours;
  std::vector<Vec3> springs;
};

GatherList random_gather_list(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 0.03), rad(0.003, 0.005);
  std::uniform_int_distribution<int> length(0, 12), ph(0, 2);
  GatherList c;
  for (std::size_t i = 0; i < n; ++i) {
    c.spheres.push_back({u(rng), u(rng), u(rng), rad(rng)});
    c.phase.push_back(ph(rng));
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const int m = length(rng);
    std::uniform_int_distribution<std::size_t> partner(i + 1, n - 1);
    for (int q = 0; q < m; ++q) {
      c.owner.push_back(static_cast<std::int32_t>(i));
      c.neighbours.push_back(static_cast<std::int32_t>(partner(rng)));
    }
  }
  for (std::size_t k = 0; k < c.owner.size(); ++k)
    c.springs.push_back({1e-6 * static_cast<double>(k), -2e-6 * static_cast<double>(k), 3e-7});
  return c;
}

// Every batch a gather fills from slot 0 to the end (flushed when full), its input rows as bytes,
// and the springs left in the list.
struct GatherRun {
  std::vector<std::string> batches;
  std::vector<Vec3> springs;
};

GatherRun gather_whole_list(PairGather gather, GatherList c, bool springs, std::int32_t phases, double range) {
  const PairGatherSources s{c.spheres.data(), c.phase.data(), c.owner.data(), c.neighbours.data(),
                            springs ? c.springs.data() : nullptr, phases, range};
  GatherRun run;
  ContactBatch b;
  const auto k_end = static_cast<std::int32_t>(c.owner.size());
  std::int32_t k = 0;
  do {
    b.size = 0;
    k = gather(b, s, k, k_end);
    REQUIRE(b.size <= kContactBatchSize);
    if (k < k_end) REQUIRE(b.size == kContactBatchSize);
    for (int e = 0; e < b.size; ++e) {  // each pair's radii
      REQUIRE(b.ri[e] == c.spheres[static_cast<std::size_t>(b.i[e])].r);
      REQUIRE(b.rj[e] == c.spheres[static_cast<std::size_t>(b.j[e])].r);
    }
    std::string rows;
    const auto add = [&](const void* p, std::size_t bytes) { rows.append(static_cast<const char*>(p), bytes); };
    const auto e = static_cast<std::size_t>(b.size);
    add(b.slot, 4 * e), add(b.i, 4 * e), add(b.j, 4 * e), add(b.params, 4 * e);
    add(b.dx, 8 * e), add(b.dy, 8 * e), add(b.dz, 8 * e), add(b.dist2, 8 * e), add(b.ri, 8 * e), add(b.rj, 8 * e);
    if (springs) add(b.sx, 8 * e), add(b.sy, 8 * e), add(b.sz, 8 * e);
    run.batches.push_back(rows);
  } while (k < k_end);
  run.springs = c.springs;
  return run;
}

}  // namespace

TEST_CASE("pair gather: the AVX-512 gather writes the portable gather's batches to the bit", "[dem][gather]") {
  const PairGather fast = pair_gather_function(), portable = pair_gather_function(true);
  if (std::string(pair_gather_name()) != "avx512")
    WARN("this CPU or build has no AVX-512 gather: the portable one is compared with itself");
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const GatherList c = random_gather_list(2000 + 37 * seed, seed);
    for (const bool springs : {true, false})
      for (const std::int32_t phases : {3, 1}) {
        GatherList cs = c;
        if (phases == 1) std::fill(cs.phase.begin(), cs.phase.end(), 0);
        const GatherRun a = gather_whole_list(fast, cs, springs, phases, 2e-4), b = gather_whole_list(portable, cs, springs, phases, 2e-4);
        CAPTURE(seed, springs, phases);
        REQUIRE(a.batches.size() > 3);  // several full batches and a part-filled last one
        CHECK(a.batches == b.batches);
        for (std::size_t k = 0; k < cs.springs.size(); ++k) {
          CHECK(a.springs[k].x == b.springs[k].x);
          if (springs) CHECK(a.springs[k].x == 0.0);  // every listed spring moved out of the list
        }
      }
  }
}

TEST_CASE("pair gather: a pair is in reach only closer than r_i + r_j + range", "[dem][gather]") {
  // Sphere 0 at the origin (r = 1 mm), partners along x at gaps around the reach of 2 mm + range.
  const double range = 1e-4, reach = 0.002 + range;
  GatherList c;
  c.spheres.push_back({0, 0, 0, 0.001});
  const std::vector<double> at = {0.0015, reach * (1 - 1e-12), reach, reach * (1 + 1e-12), 0.003,
                                  0.0019, 0.00205, reach * 0.5, 0.004, 0.0020};
  for (std::size_t q = 0; q < at.size(); ++q) {
    c.spheres.push_back({at[q], 0, 0, 0.001});
    c.phase.push_back(0);
    c.owner.push_back(0);
    c.neighbours.push_back(static_cast<std::int32_t>(q + 1));
  }
  c.phase.push_back(0);
  c.springs.assign(at.size(), Vec3{1, 2, 3});
  for (const bool fast : {true, false}) {
    GatherList cs = c;
    const PairGatherSources s{cs.spheres.data(), cs.phase.data(), cs.owner.data(), cs.neighbours.data(),
                              cs.springs.data(), 1, range};
    ContactBatch b;
    b.size = 0;
    const std::int32_t k = pair_gather_function(!fast)(b, s, 0, static_cast<std::int32_t>(at.size()));
    CHECK(k == static_cast<std::int32_t>(at.size()));
    std::vector<std::int32_t> kept(b.slot, b.slot + b.size);
    // Closer than the reach: 0.0015, just inside, 0.0019, 0.00205, half, 0.0020.
    CHECK(kept == std::vector<std::int32_t>{0, 1, 5, 6, 7, 9});
    for (int e = 0; e < b.size; ++e) {
      CHECK(b.i[e] == 0);
      CHECK(b.j[e] == b.slot[e] + 1);
      CHECK(b.dx[e] == -at[static_cast<std::size_t>(b.slot[e])]);
      CHECK(b.dist2[e] == at[static_cast<std::size_t>(b.slot[e])] * at[static_cast<std::size_t>(b.slot[e])]);
      CHECK(b.ri[e] == 0.001);
      CHECK(b.rj[e] == 0.001);
      CHECK(b.sx[e] == 1.0);
      CHECK(b.sz[e] == 3.0);
    }
    for (const Vec3& spring : cs.springs) CHECK(spring.y == 0.0);
  }
}

TEST_CASE("kinematic gather: v_i - v_j, omega_i and omega_j of each pair, the AVX-512 version to the portable bits",
          "[dem][gather]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::size_t n = 300;
  std::vector<Vec3> v, w;
  for (std::size_t i = 0; i < n; ++i) {
    v.push_back({u(rng), u(rng), u(rng)});
    w.push_back({100 * u(rng), 100 * u(rng), 100 * u(rng)});
  }
  std::uniform_int_distribution<std::int32_t> sphere(0, static_cast<std::int32_t>(n) - 1);
  const KinematicGather fast = kinematic_gather_function(), portable = kinematic_gather_function(true);
  for (const int size : {0, 5, 8, 61, kContactBatchSize}) {  // whole groups of eight and a tail
    CAPTURE(size);
    ContactBatch a, b;
    a.size = b.size = size;
    for (int e = 0; e < size; ++e) {
      a.i[e] = b.i[e] = sphere(rng);
      a.j[e] = b.j[e] = e == 3 ? static_cast<std::int32_t>(n) - 1 : sphere(rng);  // the arrays' last Vec3
    }
    fast(a, v.data(), w.data());
    portable(b, v.data(), w.data());
    const auto same = [&](const double* x, const double* y) { return std::memcmp(x, y, sizeof(double) * size) == 0; };
    CHECK(same(a.dvx, b.dvx));
    CHECK(same(a.dvy, b.dvy));
    CHECK(same(a.dvz, b.dvz));
    CHECK(same(a.wix, b.wix));
    CHECK(same(a.wjz, b.wjz));
    for (int e = 0; e < size; ++e) {
      const Vec3 dv = v[a.i[e]] - v[a.j[e]];
      CHECK(a.dvx[e] == dv.x);
      CHECK(a.dvy[e] == dv.y);
      CHECK(a.dvz[e] == dv.z);
      CHECK(a.wix[e] == w[a.i[e]].x);
      CHECK(a.wiy[e] == w[a.i[e]].y);
      CHECK(a.wiz[e] == w[a.i[e]].z);
      CHECK(a.wjx[e] == w[a.j[e]].x);
      CHECK(a.wjy[e] == w[a.j[e]].y);
      CHECK(a.wjz[e] == w[a.j[e]].z);
    }
  }
}
