// An allocator for the large per-particle and per-pair arrays of the DEM: buffers of 2 MiB and
// more live in 2 MiB-aligned blocks marked for transparent huge pages (madvise), so that a sweep
// over a million particles, which streams some 40 arrays at once, takes few TLB misses and its
// hardware prefetchers are not stopped at every 4 KiB page boundary. Smaller buffers come from
// operator new as usual. Where transparent huge pages are off, madvise fails harmlessly.
//
// Within its block each buffer starts at its own multiple of 4 KiB (a fixed sequence): with
// huge pages the address bits 12-20 are no longer random physical page bits but the buffer's
// own, and buffers that all started at a 2 MiB boundary would put element i of every column into
// the same L2 set (dense 10^6 bed, bench loop: 22 -> 16 M particle-steps/s). Offsets that are
// whole pages leave the L1 sets alone, which the column stagger of particle_store.h chooses.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tribofix::des {

namespace large_page_detail {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kPage = 4096;

// The start of the next large buffer in its block: 1..511 pages, spread by a stride coprime to 511.
inline std::size_t next_offset() {
  static std::atomic<std::size_t> count{0};
  return kPage * (1 + (count.fetch_add(1, std::memory_order_relaxed) * 157) % 511);
}

inline void* allocate(std::size_t bytes) {
  const std::size_t offset = next_offset();
  const std::size_t total = (offset + bytes + kHugePage - 1) / kHugePage * kHugePage;
  char* block = static_cast<char*>(std::aligned_alloc(kHugePage, total));
  if (!block) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(block, total, MADV_HUGEPAGE);  // before the first touch, so the faults take huge pages
#endif
  char* start = block + offset;
  std::memcpy(start - sizeof block, &block, sizeof block);  // for deallocate: offset >= one page
  return start;
}

inline void deallocate(void* start) {
  char* block = nullptr;
  std::memcpy(&block, static_cast<char*>(start) - sizeof block, sizeof block);
  std::free(block);
}
}  // namespace large_page_detail

template <class T>
class LargePageAllocator {
 public:
  using value_type = T;

  LargePageAllocator() = default;
  template <class U>
  LargePageAllocator(const LargePageAllocator<U>&) {}  // NOLINT: allocators convert implicitly

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < large_page_detail::kHugePage) return std::allocator<T>{}.allocate(n);
    return static_cast<T*>(large_page_detail::allocate(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < large_page_detail::kHugePage)
      std::allocator<T>{}.deallocate(p, n);
    else
      large_page_detail::deallocate(p);
  }

  template <class U>
  bool operator==(const LargePageAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using LargeVector = std::vector<T, LargePageAllocator<T>>;

}  // namespace tribofix::des
