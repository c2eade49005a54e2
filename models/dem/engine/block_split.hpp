// The split of the spheres into the threads' blocks (force_kernel.cpp): each thread a contiguous
// block holding an equal share of the estimated work, the same for a thread count on every run.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pumpsim::dem {

// The threads' blocks are split on an estimate of each sphere's work, in units of about 1.2 ns on
// this machine (the one-thread profile of the bench, docs/benchmarks.md): a listed pair of its row
// 2 (the gather), a contact it had in the last evaluation 5 (each contact is counted on both its
// spheres: half of the laws' and the scatter's ~11 ns), the sphere itself 10 (the half-kicks, its
// wall tests, its sums zeroed). The contacts matter: a bed's lower part, under the weight of the
// upper, has more of them for its listed pairs (on the bench without cohesion the blocks split on
// pairs and spheres alone gave the main thread 11,483 contacts a step, the other 8,141, which then
// waited 22 % of the kernel's time at the barrier). The contact counts are part of the state (the
// state file keeps them), so the split, and the bits, are those of a thread count.
inline constexpr std::int64_t kPairWork = 2, kContactWork = 5, kSphereWork = 10;
inline constexpr int kMaxSplitThreads = 256;  // more: the split is summed from the start
// The blocks' ends for `threads` threads (block t is [end[t - 1], end[t])): block t ends at the first
// sphere i whose work before it, W(i) = kPairWork rows[i] + kSphereWork i + kContactWork (the contact
// counts of the spheres before i), reaches (t + 1) / threads of the whole. Given the ends of the last
// split and the contact sums of their blocks (`summed`: the counts unchanged since they were summed),
// each end moves from the last one over the few spheres between them; else W is summed from the start.
inline void split_blocks(std::vector<std::size_t>& end, const std::int64_t* block_contacts, bool summed,
                         const std::int32_t* rows, const std::int32_t* contacts, std::size_t n, int threads) {
  const auto nt = static_cast<std::size_t>(threads);
  summed = summed && end.size() == nt && end.back() == n;
  if (!summed) end.assign(nt, n);
  if (threads == 1) return;
  const auto work = [&](std::size_t i) { return kPairWork * (rows[i + 1] - rows[i]) + kContactWork * contacts[i] + kSphereWork; };
  std::int64_t all_contacts = 0;
  if (summed)
    for (std::size_t t = 0; t < nt; ++t) all_contacts += block_contacts[t];
  else
    for (std::size_t i = 0; i < n; ++i) all_contacts += contacts[i];
  const std::int64_t total = kPairWork * rows[n] + kSphereWork * static_cast<std::int64_t>(n) + kContactWork * all_contacts;
  std::int64_t contacts_before = 0;  // of the spheres before the last split's end[t]
  std::size_t i = 0;
  std::int64_t before = 0;  // W(i)
  for (std::size_t t = 0; t + 1 < nt; ++t) {
    const std::int64_t target = total * static_cast<std::int64_t>(t + 1);
    if (summed) {
      contacts_before += block_contacts[t];
      i = end[t];
      before = kPairWork * rows[i] + kSphereWork * static_cast<std::int64_t>(i) + kContactWork * contacts_before;
      while (i > 0 && (before - work(i - 1)) * threads >= target) before -= work(--i);
    }
    while (i < n && before * threads < target) before += work(i++);
    end[t] = i;
  }
}

}  // namespace pumpsim::dem
