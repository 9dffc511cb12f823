// Memory for the large tables of the bnb planner (the table of finished states, the DP's, the
// credit lists and move gains, the beam's partial plans) in transparent huge pages where the
// kernel offers them (Linux, madvise(MADV_HUGEPAGE); a kernel set to "never" just keeps 4 KiB
// pages): one page fault per 2 MiB instead of 512, and far fewer TLB misses for the search's
// look-ups, which jump across tables of tens of megabytes. On the VMs we measure on, faulting in
// fresh memory costs ~16 us per 4 KiB page and ~0.2-3 ms per huge page (a scratch program that
// touches 64 MiB), and tables of 256 KiB-1 MiB in huge pages made cold steps slower (the whole
// huge page is cleared): huge pages start at 1 MiB.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace eisp {

// Blocks of at least kHugePageMin (1 MiB) are 2 MiB aligned, rounded up to whole huge pages and
// advised as huge; smaller ones are plain. Both are released by release_pages.
inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
inline constexpr std::size_t kHugePageMin = kHugePage / 2;
void* allocate_pages(std::size_t bytes);  // throws std::bad_alloc
void release_pages(void* p) noexcept;

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocate_pages(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) noexcept { release_pages(p); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

// A vector in allocate_pages' blocks (the planner's tables of a few hundred kilobytes and more).
template <class T>
using PageVector = std::vector<T, HugePageAllocator<T>>;

// For a unique_ptr<T[]> of allocate_pages (an array that is not value-initialised).
template <class T>
struct HugePageDeleter {
  void operator()(T* p) const noexcept { release_pages(p); }
};

}  // namespace eisp
