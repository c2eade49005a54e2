// The split of the spheres into the threads' blocks (engine/block_split.hpp): each end is the first
// sphere whose work before it reaches its share of the whole (checked against a brute-force scan
// of the definition), the shares are equal to within one sphere's work, and the split moved from
// the last one (with its blocks' contact sums) is the split made from the start, wherever the last
// one was.
#include <catch2/catch.hpp>
#include <cstdint>
#include <random>
#include <vector>

#include "models/dem/engine/block_split.hpp"

using namespace pumpsim::dem;

namespace {

struct SplitInput {
  std::vector<std::int32_t> rows, contacts;
  std::size_t n() const { return contacts.size(); }
  std::int64_t work(std::size_t i) const {
    return kPairWork * (rows[i + 1] - rows[i]) + kContactWork * contacts[i] + kSphereWork;
  }
};

// Rows of 0-8 listed pairs and 0-12 contacts a sphere; `heavy_from` on, three times the contacts
// (a bed's compressed part).
SplitInput random_split_input(std::size_t n, unsigned seed, std::size_t heavy_from) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pairs(0, 8), touching(0, 12);
  SplitInput in;
  in.rows.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    in.rows.push_back(in.rows.back() + pairs(rng));
    in.contacts.push_back(touching(rng) * (i >= heavy_from ? 3 : 1));
  }
  return in;
}

// The definition, scanned sphere by sphere: end[t] is the first i with W(i) threads >= W(n) (t + 1).
std::vector<std::size_t> brute_force_split(const SplitInput& in, int threads) {
  std::vector<std::int64_t> before(in.n() + 1, 0);
  for (std::size_t i = 0; i < in.n(); ++i) before[i + 1] = before[i] + in.work(i);
  std::vector<std::size_t> end(static_cast<std::size_t>(threads), in.n());
  for (int t = 0; t + 1 < threads; ++t) {
    std::size_t i = 0;
    while (i < in.n() && before[i] * threads < before[in.n()] * (t + 1)) ++i;
    end[static_cast<std::size_t>(t)] = i;
  }
  return end;
}

std::vector<std::int64_t> block_sums(const SplitInput& in, const std::vector<std::size_t>& end) {
  std::vector<std::int64_t> sums;
  std::size_t begin = 0;
  for (const std::size_t e : end) {
    std::int64_t s = 0;
    for (std::size_t i = begin; i < e; ++i) s += in.contacts[i];
    sums.push_back(s);
    begin = e;
  }
  return sums;
}

}  // namespace

TEST_CASE("the split from the start puts each end where the work before it first reaches its share", "[dem][threads]") {
  for (const int threads : {1, 2, 3, 7}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const SplitInput in = random_split_input(2000, seed, 1200);
      std::vector<std::size_t> end;
      split_blocks(end, nullptr, false, in.rows.data(), in.contacts.data(), in.n(), threads);
      REQUIRE(end == brute_force_split(in, threads));
      // Equal shares to within one sphere's work (at most 2 x 8 + 5 x 36 + 10 = 206 here).
      std::int64_t total = 0;
      for (std::size_t i = 0; i < in.n(); ++i) total += in.work(i);
      std::size_t begin = 0;
      for (const std::size_t e : end) {
        std::int64_t share = 0;
        for (std::size_t i = begin; i < e; ++i) share += in.work(i);
        CHECK(std::abs(share - total / threads) <= 206 + 1);
        begin = e;
      }
    }
  }
}

TEST_CASE("the contacts move the split: the block with three times the contacts gets fewer spheres", "[dem][threads]") {
  const SplitInput in = random_split_input(2000, 11, 1000);
  std::vector<std::size_t> end;
  split_blocks(end, nullptr, false, in.rows.data(), in.contacts.data(), in.n(), 2);
  // Spheres 1000 on hold three times the contacts (5 units each): the second block, the heavy one,
  // is the shorter (by the hand count: mean work 2 x 4 + 5 x 6 + 10 = 48 before, 2 x 4 + 5 x 18 +
  // 10 = 108 after, so the half of the total, 78,000, falls near sphere 1000 + (78,000 - 48,000) / 108 = 1278).
  CHECK(end[0] > 1200);
  CHECK(end[0] < 1350);
}

TEST_CASE("the split moved from the last one is the split from the start, wherever the last one was", "[dem][threads]") {
  for (const int threads : {2, 3, 5}) {
    for (unsigned seed = 1; seed <= 6; ++seed) {
      const SplitInput before = random_split_input(3000, seed, 2000);
      // The last split: from another step's counts (a shifted heavy part), its blocks summed over
      // the counts as they are now (the kernel sums them after it has counted).
      const SplitInput other = random_split_input(3000, seed + 100, seed % 2 ? 500 : 2900);
      const SplitInput& now = before;
      std::vector<std::size_t> last;
      split_blocks(last, nullptr, false, other.rows.data(), other.contacts.data(), other.n(), threads);
      const std::vector<std::int64_t> sums = block_sums(now, last);
      std::vector<std::size_t> moved = last;
      split_blocks(moved, sums.data(), true, now.rows.data(), now.contacts.data(), now.n(), threads);
      std::vector<std::size_t> fresh;
      split_blocks(fresh, nullptr, false, now.rows.data(), now.contacts.data(), now.n(), threads);
      REQUIRE(moved == fresh);
      REQUIRE(moved == brute_force_split(now, threads));
    }
  }
  // A tie: ten spheres of equal work, the half reached exactly at sphere 5, from a last end on
  // either side of it.
  SplitInput even;
  even.rows.assign(11, 0);
  even.contacts.assign(10, 1);
  for (const std::size_t last_end : {std::size_t{2}, std::size_t{8}}) {
    std::vector<std::size_t> end{last_end, 10};
    const std::int64_t sums[2] = {static_cast<std::int64_t>(last_end), static_cast<std::int64_t>(10 - last_end)};
    split_blocks(end, sums, true, even.rows.data(), even.contacts.data(), 10, 2);
    CHECK(end == std::vector<std::size_t>{5, 10});
  }
  // A last split of another thread count, or of another number of spheres, is not used.
  const SplitInput in = random_split_input(500, 3, 250);
  std::vector<std::size_t> stale{100, 200, 300};  // 3 threads
  const std::int64_t sums[3] = {1, 2, 3};            // wrong on purpose: must be ignored
  split_blocks(stale, sums, true, in.rows.data(), in.contacts.data(), in.n(), 2);
  CHECK(stale == brute_force_split(in, 2));
}
