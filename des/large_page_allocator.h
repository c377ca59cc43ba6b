// An allocator for the large per-particle and per-pair arrays of the DEM: buffers of 2 MiB and
// more are 2 MiB-aligned and marked for transparent huge pages (madvise), so that a sweep over a
// million particles, which streams some 40 arrays at once, takes few TLB misses and its hardware
// prefetchers are not stopped at every 4 KiB page boundary (dense 10^6 bed through DemSolver:
// about 10 % faster; bench/dem_throughput/README.md). Smaller buffers come from operator new as
// usual. Where the kernel has transparent huge pages off or "never", madvise fails harmlessly.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tribofix::des {

template <class T>
class LargePageAllocator {
 public:
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;

  LargePageAllocator() = default;
  template <class U>
  LargePageAllocator(const LargePageAllocator<U>&) {}  // NOLINT: allocators convert implicitly

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return std::allocator<T>{}.allocate(n);
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // before the first touch, so the faults take huge pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePage)
      std::allocator<T>{}.deallocate(p, n);
    else
      std::free(p);
  }

  template <class U>
  bool operator==(const LargePageAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using LargeVector = std::vector<T, LargePageAllocator<T>>;

}  // namespace tribofix::des
