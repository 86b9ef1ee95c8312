// Work space of parallel loops, owned by whoever runs the loop (a velocity field's particle blocks),
// one arena per thread: the physics headers hold no thread_local buffers, and a distributed or GPU
// backend knows what memory each pass needs.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include "materia/parallel/exec.hpp"

namespace materia::parallel {

namespace detail {
inline std::atomic<int> next_buffer{0};
template <class...>
struct BufferOf {};
/// A distinct index per (tag, element type), fixed when the program starts.
template <class Tag>
inline const int buffer_index = next_buffer++;
}  // namespace detail

/// Per-thread buffers, each named by a tag type and its element type: `get<Tag, T>(n)` inside a
/// loop gives the calling thread's buffer of at least n T's. A buffer is zero when it first grows
/// and otherwise holds what its pass left in it (the local grids of P2G are left zero after use),
/// and no two (tag, type) pairs share memory. Call prepare() before the loop (the team's size).
class Scratch {
 public:
  Scratch() = default;
  Scratch(const Scratch&) {}  // a copy gets its own, empty buffers
  Scratch& operator=(const Scratch&) { return *this; }
  Scratch(Scratch&&) noexcept = default;
  Scratch& operator=(Scratch&&) noexcept = default;

  /// Room for the threads of the next loop (outside a parallel loop).
  void prepare() {
    const auto n = static_cast<std::size_t>(max_threads());
    if (arenas_.size() < n) arenas_.resize(n);
  }
  /// The calling thread's buffer for (Tag, T), at least n elements.
  template <class Tag, class T>
  T* get(std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);
    static_assert(alignof(T) <= static_cast<std::size_t>(alignment));
    const int k = detail::buffer_index<detail::BufferOf<Tag, T>>;
    Arena& a = arenas_[static_cast<std::size_t>(thread_index())];
    if (a.buffers.size() <= static_cast<std::size_t>(k)) a.buffers.resize(static_cast<std::size_t>(k) + 1);
    Buffer& b = a.buffers[static_cast<std::size_t>(k)];
    const std::size_t bytes = n * sizeof(T);
    if (b.bytes < bytes) grow(b, bytes);
    return std::launder(reinterpret_cast<T*>(b.data.get()));
  }

 private:
  static constexpr std::align_val_t alignment{128};
  struct Free {
    void operator()(std::byte* p) const { ::operator delete[](p, alignment); }
  };
  struct Buffer {
    std::unique_ptr<std::byte[], Free> data;
    std::size_t bytes = 0;
  };
  struct alignas(64) Arena {  // a cache line apart: threads never share one
    std::vector<Buffer> buffers;
  };
  static void grow(Buffer& b, std::size_t bytes) {
    std::unique_ptr<std::byte[], Free> d(static_cast<std::byte*>(::operator new[](bytes, alignment)));
    std::memset(d.get(), 0, bytes);
    if (b.bytes) std::memcpy(d.get(), b.data.get(), b.bytes);
    b.data = std::move(d);
    b.bytes = bytes;
  }
  std::vector<Arena> arenas_;
};

}  // namespace materia::parallel
