#pragma once
// voxbench::core::HugePageAllocator: a std::allocator for the collision checker's large lookup
// arrays. On Linux, arrays of 2 MiB and more are placed on 2 MiB boundaries and marked
// MADV_HUGEPAGE as they are allocated, so that the kernel backs the pages not yet touched with
// transparent huge pages where it allows them ("madvise" or "always" in
// /sys/kernel/mm/transparent_hugepage/enabled). Random queries over a map of tens of MiB then miss
// the TLB far less often (ROSExamples' 26 MiB dense bitmap: 13 pages instead of 6,700). Such an
// array then occupies whole 2 MiB pages: up to 2 MiB more than its size, which memoryBytes()
// figures do not count. Elsewhere, and for smaller arrays, it allocates as operator new does.
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace voxbench::core {

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] T* allocate(std::size_t n) {
    if (n > (std::numeric_limits<std::size_t>::max() >> 2) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (huge(bytes)) {
      const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
      void* p = std::aligned_alloc(kHugePage, rounded);
      if (p == nullptr) throw std::bad_alloc();
      ::madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without it the array works the same
      return static_cast<T*>(p);
    }
#endif
    return static_cast<T*>(::operator new (bytes, std::align_val_t{alignof(T)}));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (huge(n * sizeof(T))) {
      std::free(p);
    } else {
      ::operator delete (p, std::align_val_t{alignof(T)});
    }
  }
  /// True when an array of `bytes` goes on huge pages (Linux only).
  [[nodiscard]] static constexpr bool huge([[maybe_unused]] std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    return bytes >= kHugePage;
#else
    return false;
#endif
  }
  template <typename U>
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator<U>&) noexcept {
    return true;
  }
};

}  // namespace voxbench::core
