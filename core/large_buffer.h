#pragma once
// An allocator for the large buffers rebuilt at every decision (the clearance field's lattice, the
// free-space fields). glibc serves blocks above 32 MiB (its largest mmap threshold on 64-bit
// systems) by a fresh mapping every time, so each decision touches every page again: on the
// 2-core VM of docs/performance.md a fresh 96 MiB buffer took 280 ms to touch in 4 KiB pages.
// Blocks of kLargeBufferBytes and more are therefore mapped here and, on Linux, marked for
// transparent huge pages: one page fault per 2 MiB, 10 ms for the same buffer. Where the kernel
// gives no huge pages (THP "never"), the buffer is an ordinary mapping: the same data, the old
// cost. Smaller blocks come from the heap, where glibc reuses freed memory without new faults.

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vantage {

constexpr std::size_t kLargeBufferBytes = std::size_t{32} << 20;

template <class T>
struct LargeBufferAllocator {
  using value_type = T;
  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= kLargeBufferBytes) {
      void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      (void)::madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without it, ordinary pages
      return static_cast<T*>(p);
    }
#endif
    void* p = std::malloc(bytes);
    if (p == nullptr && bytes > 0) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
#if defined(__linux__)
    if (n * sizeof(T) >= kLargeBufferBytes) {
      ::munmap(p, n * sizeof(T));
      return;
    }
#endif
    std::free(p);
  }
  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const LargeBufferAllocator<U>&) const { return false; }
};

}  // namespace vantage
