#pragma once
// The solver's large state arrays (sphere fields, the neighbour list and its histories):
// std::vector with an allocator that puts blocks of 2 MB and more on whole 2 MB pages, marked
// for transparent huge pages (madvise MADV_HUGEPAGE: honoured where the kernel's setting,
// /sys/kernel/mm/transparent_hugepage/enabled, is "madvise", as here, or "always"). At 10^6
// spheres the arrays span ~600 MB: in 4 KB pages the partners' and the list's accesses miss the
// TLB (docs/performance.md, 2026-12-25 afternoon). Smaller blocks, and systems without the call,
// get the ordinary aligned allocation; the values are the same.
#include <cstddef>
#include <new>
#include <vector>

namespace interlock::solver {

namespace state_pages {
constexpr std::size_t kPage = std::size_t{2} << 20;   // a huge page; blocks from this size on them
void* allocate(std::size_t bytes, std::size_t align); // throws std::bad_alloc
void release(void* p, std::size_t bytes, std::size_t align) noexcept;
} // namespace state_pages

template <class T> struct StateAllocator {
  using value_type = T;
  StateAllocator() = default;
  template <class U> StateAllocator(const StateAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(state_pages::allocate(n * sizeof(T), alignof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    state_pages::release(p, n * sizeof(T), alignof(T));
  }
  template <class U> bool operator==(const StateAllocator<U>&) const noexcept { return true; }
  template <class U> bool operator!=(const StateAllocator<U>&) const noexcept { return false; }
};

template <class T> using StateArray = std::vector<T, StateAllocator<T>>;

} // namespace interlock::solver
