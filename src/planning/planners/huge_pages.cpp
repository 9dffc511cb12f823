// See huge_pages.h.
#include "eisp/planning/planners/huge_pages.h"

#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace eisp {

void* allocate_pages(std::size_t bytes) {
  if (bytes < kHugePageMin) {
    if (void* p = std::malloc(bytes > 0 ? bytes : 1)) return p;
    throw std::bad_alloc();
  }
  const std::size_t size = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, size);
  if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, size, MADV_HUGEPAGE);  // advice only: without huge pages the block is as good
#endif
  return p;
}

void release_pages(void* p) noexcept {
  std::free(p);
}

}  // namespace eisp
