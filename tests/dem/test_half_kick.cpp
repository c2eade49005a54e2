// The first half-kick and drift (engine/half_kick.hpp): the AVX-512 version gives the portable
// one's bits (and the pair gather's rows of position and radius), leaves a clump's spheres alone, and flags a sphere that has moved farther than the
// limit from its position at the build (and none within it); free spheres under a constant force
// move as velocity Verlet's closed form says.
#include <catch2/catch.hpp>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "models/dem/engine/half_kick.hpp"

using namespace pumpsim::dem;

namespace {

struct KickState {
  std::vector<Vec3> x, v, w, f, t, x0;
  std::vector<double> m, inertia, radius;
  std::vector<std::int32_t> clump;
  std::vector<SphereRow> rows;
  HalfKickArrays arrays(bool check) {
    return {x.data(), v.data(), w.data(), f.data(), t.data(), m.data(), inertia.data(), clump.data(),
            check ? x0.data() : nullptr, rows.data(), radius.data()};
  }
  std::string bytes() const {
    std::string s;
    for (const auto* a : {&x, &v, &w}) s.append(reinterpret_cast<const char*>(a->data()), a->size() * sizeof(Vec3));
    s.append(reinterpret_cast<const char*>(rows.data()), rows.size() * sizeof(SphereRow));
    return s;
  }
};

KickState random_kick_state(std::size_t n, unsigned seed, bool clumps) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 0.1);
  KickState s;
  for (std::size_t i = 0; i < n; ++i) {
    s.x.push_back({pos(rng), pos(rng), pos(rng)});
    s.x0.push_back(s.x.back());
    s.v.push_back({u(rng), u(rng), u(rng)});
    s.w.push_back({100 * u(rng), 100 * u(rng), 100 * u(rng)});
    s.f.push_back({u(rng), u(rng), u(rng) - 3});
    s.t.push_back({1e-4 * u(rng), 1e-4 * u(rng), 1e-4 * u(rng)});
    s.m.push_back(1e-3 * (1.5 + u(rng)));
    s.inertia.push_back(1e-9 * (1.5 + u(rng)));
    s.clump.push_back(clumps && u(rng) > 0.9 ? 3 : -1);
    s.radius.push_back(0.004 + 0.001 * u(rng));
    s.rows.push_back({-1, -1, -1, -1});
  }
  return s;
}

}  // namespace

TEST_CASE("half kick: the AVX-512 version gives the portable one's bits and leaves clumps alone", "[dem][kick]") {
  const FirstHalfKick fast = first_half_kick_function(), portable = first_half_kick_function(true);
  for (unsigned seed = 1; seed <= 3; ++seed)
    for (const bool clumps : {false, true})
      for (const bool check : {true, false}) {
        const KickState start = random_kick_state(203 + seed, seed, clumps);  // groups of 8 and a tail
        KickState a = start, b = start;
        bool moved_a = false, moved_b = false;
        for (int step = 0; step < 50; ++step) {
          // Blocks that do not start at a multiple of 8 (threads' blocks start anywhere).
          moved_a = fast(a.arrays(check), 3, a.x.size(), 1e-3, 1e-6) || moved_a;
          moved_b = portable(b.arrays(check), 3, b.x.size(), 1e-3, 1e-6) || moved_b;
        }
        CAPTURE(seed, clumps, check);
        CHECK(a.bytes() == b.bytes());
        CHECK(moved_a == moved_b);
        if (check) CHECK(moved_a);  // 50 steps of 1 ms at ~1 m/s move ~5 cm: beyond 1 mm
        for (std::size_t i = 0; i < start.x.size(); ++i)
          if (start.clump[i] >= 0 || i < 3) {
            CHECK(a.x[i].x == start.x[i].x);
            CHECK(a.v[i].y == start.v[i].y);
            CHECK(a.w[i].z == start.w[i].z);
            CHECK(a.rows[i].r == -1);  // not written
          } else {  // the gather's row: the new position and the radius
            CHECK(a.rows[i].x == a.x[i].x);
            CHECK(a.rows[i].y == a.x[i].y);
            CHECK(a.rows[i].z == a.x[i].z);
            CHECK(a.rows[i].r == a.radius[i]);
          }
      }
}

TEST_CASE("half kick: velocity Verlet's first half under a constant force, and the skin check's limit",
          "[dem][kick]") {
  for (const bool fast : {true, false}) {
    const FirstHalfKick kick = first_half_kick_function(!fast);
    // Sixteen spheres at rest, force F = m g on each: after the half-kick v = g dt / 2, x = g dt^2 / 2.
    KickState s = random_kick_state(16, 7, false);
    const double dt = 1e-3, g = -9.81;
    for (std::size_t i = 0; i < 16; ++i) {
      s.v[i] = {}, s.w[i] = {}, s.t[i] = {};
      s.x[i] = {0.5, 0.25, 0.125};
      s.x0[i] = s.x[i];
      s.f[i] = {0, 0, s.m[i] * g};
    }
    // Sphere 5 sits 1 mm from its build position along x, sphere 9 1.001 mm; the limit is 1.00005 mm
    // (the drift in z adds 5e-6 m, 2.4e-11 m^2 to the squared distance).
    s.x0[5].x -= 1e-3;
    s.x0[9].x -= 1.001e-3;
    const double limit2 = 1.0001e-6;
    KickState only5 = s;
    only5.x0[9] = only5.x[9];
    CHECK_FALSE(kick(only5.arrays(true), 0, 16, dt, limit2));
    CHECK(kick(s.arrays(true), 0, 16, dt, limit2));  // sphere 9
    for (std::size_t i = 0; i < 16; ++i) {
      CHECK(s.v[i].z == Approx(0.5 * g * dt).epsilon(1e-12));
      CHECK(s.x[i].z == Approx(0.125 + 0.5 * g * dt * dt).epsilon(1e-12));
      CHECK(s.x[i].x == 0.5);
    }
  }
}

TEST_CASE("half kick: the second half-kick adds m g, then kicks the free spheres; AVX-512 gives the portable bits",
          "[dem][kick]") {
  const SecondHalfKick fast = second_half_kick_function(), portable = second_half_kick_function(true);
  const Vec3 g{0.1, -0.2, -9.81};
  for (unsigned seed = 1; seed <= 3; ++seed)
    for (const bool clumps : {false, true})
      for (const bool gravity : {true, false})
        for (const bool kick : {true, false}) {
          const KickState start = random_kick_state(203 + seed, seed, clumps);
          KickState a = start, b = start;
          for (int step = 0; step < 20; ++step) {
            fast(a.arrays(false), 3, a.x.size(), 1e-3, gravity ? &g : nullptr, kick);
            portable(b.arrays(false), 3, b.x.size(), 1e-3, gravity ? &g : nullptr, kick);
          }
          CAPTURE(seed, clumps, gravity, kick);
          CHECK(a.bytes() == b.bytes());
          CHECK(std::memcmp(a.f.data(), b.f.data(), a.f.size() * sizeof(Vec3)) == 0);
          for (std::size_t i = 0; i < start.x.size(); ++i)
            if ((start.clump[i] >= 0 && kick) || i < 3) CHECK(a.v[i].z == start.v[i].z);
        }
  // Closed form: spheres at rest with no contact force get F = m g and v = g dt / 2.
  for (const bool use_fast : {true, false}) {
    KickState s = random_kick_state(19, 5, false);
    for (std::size_t i = 0; i < s.x.size(); ++i) s.v[i] = {}, s.f[i] = {};
    (use_fast ? fast : portable)(s.arrays(false), 0, s.x.size(), 1e-3, &g, true);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      CHECK(s.f[i].z == s.m[i] * g.z);
      CHECK(s.v[i].z == Approx(0.5e-3 * g.z).epsilon(1e-12));
      CHECK(s.v[i].x == Approx(0.5e-3 * g.x).epsilon(1e-12));
    }
  }
}

TEST_CASE("half kick: the step kick gives the bits of the second half-kick and the next first in turn, "
          "AVX-512 and portable, and zeroes the sums",
          "[dem][kick]") {
  const StepKick fast = step_kick_function(), portable = step_kick_function(true);
  const SecondHalfKick second = second_half_kick_function(true);
  const FirstHalfKick first = first_half_kick_function(true);
  const Vec3 g{0.1, -0.2, -9.81};
  for (unsigned seed = 1; seed <= 3; ++seed)
    for (const bool check : {true, false})
    for (const bool gravity : {true, false}) {
      const Vec3* gp = gravity ? &g : nullptr;
      const KickState start = random_kick_state(203 + seed, seed, false);
      KickState a = start, b = start, c = start;
      bool moved_a = false, moved_b = false, moved_c = false;
      for (int step = 0; step < 20; ++step) {
        for (KickState* s : {&a, &b, &c}) s->f = start.f, s->t = start.t;  // the step's sums
        moved_a = fast(a.arrays(check), 3, a.x.size(), 1e-3, gp, 1e-6) || moved_a;
        moved_b = portable(b.arrays(check), 3, b.x.size(), 1e-3, gp, 1e-6) || moved_b;
        second(c.arrays(false), 3, c.x.size(), 1e-3, gp, true);
        moved_c = first(c.arrays(check), 3, c.x.size(), 1e-3, 1e-6) || moved_c;
      }
      CAPTURE(seed, check, gravity);
      CHECK(a.bytes() == c.bytes());
      CHECK(b.bytes() == c.bytes());
      CHECK(moved_a == moved_c);
      CHECK(moved_b == moved_c);
      if (check) CHECK(moved_a);
      for (std::size_t i = 0; i < start.x.size(); ++i) {
        const bool outside = i < 3;  // before the block: untouched
        CHECK((a.f[i].z == 0) != outside);
        CHECK((a.t[i].x == 0) != outside);
        CHECK((b.f[i].y == 0) != outside);
        if (outside) CHECK(a.v[i].z == start.v[i].z);
      }
    }
}
