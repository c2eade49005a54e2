// What one thread writes in the force kernel, kept off the pages of every other thread.
//
// A cache line one core writes and another holds crosses between them at every write, and the
// cores' prefetchers fetch lines beside those a loop touches (the adjacent line, a stream through
// the page), so two threads' scratch side by side in memory share lines neither thread shares in
// the code. On this machine's two cores (a line went from one to the other and back in ~360 ns,
// most likely across dies; the host's placement changes it: bench/results) the second thread's batch, allocated right after the
// first's, made its pairs take 1.4 x as long. Each thread's scratch therefore starts on a page of its own,
// and its vectors allocate whole pages of their own (PageAllocator).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include "models/dem/engine/contact_batch.hpp"
#include "models/dem/engine/vec3.hpp"

namespace pumpsim::dem {

inline constexpr std::size_t kPageBytes = 4096;

// Whole pages, page-aligned: no other allocation shares a page with the vector's elements.
template <class T>
struct PageAllocator {
  using value_type = T;
  PageAllocator() = default;
  // Implicit, as the allocator requirements want (a vector rebinds its allocator through it).
  template <class U>
  // cppcheck-suppress noExplicitConstructor
  PageAllocator(const PageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = (n * sizeof(T) + kPageBytes - 1) / kPageBytes * kPageBytes;
    void* p = std::aligned_alloc(kPageBytes, bytes == 0 ? kPageBytes : bytes);
    if (p == nullptr) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  template <class U>
  bool operator==(const PageAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const PageAllocator<U>&) const noexcept { return false; }
};
template <class T>
using PageVector = std::vector<T, PageAllocator<T>>;

// One thread's part of the force kernel (force_kernel.cpp): its batches, the sums of its halo (the
// spheres past its block that its pairs reach) and its sums on each wall.
struct alignas(kPageBytes) ThreadScratch {
  ContactBatch batch;     // the pairs' (with the batched laws)
  WallBatch wall_batch;   // the walls'
  PageVector<Vec3> halo_force, halo_torque;
  PageVector<std::int32_t> halo_count;
  PageVector<Vec3> wall_force, wall_torque;  // per wall
  std::int64_t block_contacts = 0;  // the contact counts of its block's spheres, summed at the end
};

}  // namespace pumpsim::dem
