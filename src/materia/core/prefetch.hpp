// Software prefetch of the particle records a kernel is about to read or write.
//
// The transfer kernels visit particles in bin order (blocks.order), which is the array order right
// after a reorder and drifts from it between reorders, and P2G streams five large per-particle
// arrays at once (x, v, C, F, sigma; F, C and sigma are 72 B each in 3D). Asking for the records of
// the particle a few places ahead hides the misses behind the work on the current one; G2P asks
// for F and sigma of each particle once its sums are done, for the stress update at the end of its
// chunk. The distances are measured per kernel: docs/performance.md#prefetch-distances.
// A prefetch is a hint: it never changes a result.
#pragma once
#include <cstddef>
#include <cstdint>

namespace materia {

/// How many particles ahead (in bin order) P2G prefetches.
inline constexpr std::size_t prefetch_distance = 8;

/// Every cache line of x; Write = 1 for lines about to be written.
template <int Write, class T>
inline void prefetch_lines(const T& x) {
  const auto first = reinterpret_cast<std::uintptr_t>(&x) & ~std::uintptr_t{63};
  for (auto a = first; a < reinterpret_cast<std::uintptr_t>(&x) + sizeof(T); a += 64)
    __builtin_prefetch(reinterpret_cast<const void*>(a), Write);
}

/// Every cache line of x, for reading.
template <class T>
inline void prefetch_read(const T& x) {
  prefetch_lines<0>(x);
}

/// Every cache line of the n records x[0 .. n), for reading.
template <class T>
inline void prefetch_read_range(const T* x, std::size_t n) {
  const auto first = reinterpret_cast<std::uintptr_t>(x) & ~std::uintptr_t{63};
  for (auto a = first; a < reinterpret_cast<std::uintptr_t>(x + n); a += 64)
    __builtin_prefetch(reinterpret_cast<const void*>(a), 0);
}

/// Every cache line of x, for writing (read-modify-write or a full overwrite).
template <class T>
inline void prefetch_write(const T& x) {
  prefetch_lines<1>(x);
}

}  // namespace materia
