#include "interlock/solver/state_array.hpp"

#include <cstdint>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace interlock::solver::state_pages {
namespace {

std::size_t whole_pages(std::size_t bytes) {
  return (bytes + kPage - 1) / kPage * kPage;
}

} // namespace

void* allocate(std::size_t bytes, std::size_t align) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= kPage) {
    // A mapping one page longer than needed, cut to a page boundary at both ends.
    const std::size_t size = whole_pages(bytes), span = size + kPage;
    void* m = mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED)
      throw std::bad_alloc();
    const auto base = reinterpret_cast<std::uintptr_t>(m);
    const std::uintptr_t first = (base + kPage - 1) / kPage * kPage;
    if (first > base)
      munmap(m, first - base);
    if (const std::uintptr_t tail = base + span - (first + size); tail > 0)
      munmap(reinterpret_cast<void*>(first + size), tail);
    madvise(reinterpret_cast<void*>(first), size, MADV_HUGEPAGE); // a hint: else small pages
    return reinterpret_cast<void*>(first);
  }
#endif
  return ::operator new(bytes, std::align_val_t(align));
}

void release(void* p, std::size_t bytes, std::size_t align) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= kPage) {
    munmap(p, whole_pages(bytes));
    return;
  }
#endif
  ::operator delete(p, std::align_val_t(align));
}

} // namespace interlock::solver::state_pages
