// An allocator for the large per-particle arrays: each one starts at the beginning of a 4 KiB page,
// so the arrays a kernel streams together (x_i, v_i, C_i, F_i, sigma_i, ...) always lie at the same
// place relative to each other within a page, whatever malloc would have done (with plain malloc
// the speed of P2G depended on where it had put them). Arrays of 4 MiB and more start on a 2 MiB
// boundary and ask for transparent huge pages (madvise). Measurements:
// docs/performance.md#page-allocator. Placement changes speed only, never results.
#pragma once
#include <cstddef>
#include <new>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace materia {

template <class T>
struct PageAllocator {
  using value_type = T;
  static constexpr std::size_t page = 4096;
  /// Below this size an array fits in the caches and is allocated as usual.
  static constexpr std::size_t threshold = 64 * 1024;
  static constexpr std::align_val_t small_align{alignof(T) > 16 ? alignof(T) : 16};
  /// From this size on an array starts on a 2 MiB boundary and asks for transparent huge pages.
  static constexpr std::size_t huge_page = std::size_t(2) << 20;
  static constexpr std::size_t huge_threshold = std::size_t(4) << 20;
  static constexpr std::size_t round_huge(std::size_t bytes) { return (bytes + huge_page - 1) / huge_page * huge_page; }

  PageAllocator() = default;
  template <class U>
  PageAllocator(const PageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= huge_threshold) {
      void* q = ::operator new (round_huge(bytes), std::align_val_t{huge_page});
#ifdef __linux__
      madvise(q, round_huge(bytes), MADV_HUGEPAGE);  // a hint; ignored where THP is off
#endif
      return static_cast<T*>(q);
    }
    return static_cast<T*>(::operator new (bytes, bytes < threshold ? small_align : std::align_val_t{page}));
  }

  void deallocate(T* q, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    // The unsized aligned delete for the huge arrays: clang enables sized deallocation only with
    // -fsized-deallocation.
    if (bytes >= huge_threshold)
      ::operator delete (static_cast<void*>(q), std::align_val_t{huge_page});
    else
      ::operator delete (static_cast<void*>(q), bytes < threshold ? small_align : std::align_val_t{page});
  }

  template <class U>
  bool operator==(const PageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace materia
