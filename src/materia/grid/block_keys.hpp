// Grid block keys on the Morton (Z-order) curve, and the hash table that finds a block's storage
// slot from its key without a table over the whole domain (DESIGN-NOTES: the grid block as the
// unit of work; ../shared/reference/mpi-design-brief.md: a space-filling curve orders the blocks
// that a distributed run splits between ranks).
#pragma once
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

namespace materia::grid {

/// Bits of a block coordinate that a key holds, per direction (21 in 3D; an int's 31 otherwise).
template <int D>
inline constexpr int morton_bits = D == 1   ? 31
                                   : D == 2 ? 31
                                            : 21;

namespace detail {
// Bit spreading: bit b of x goes to bit D b (the standard magic-number sequence).
constexpr std::uint64_t spread2(std::uint64_t x) {
  x &= 0xffffffffull;
  x = (x | x << 16) & 0x0000ffff0000ffffull;
  x = (x | x << 8) & 0x00ff00ff00ff00ffull;
  x = (x | x << 4) & 0x0f0f0f0f0f0f0f0full;
  x = (x | x << 2) & 0x3333333333333333ull;
  return (x | x << 1) & 0x5555555555555555ull;
}
constexpr std::uint64_t compact2(std::uint64_t x) {
  x &= 0x5555555555555555ull;
  x = (x | x >> 1) & 0x3333333333333333ull;
  x = (x | x >> 2) & 0x0f0f0f0f0f0f0f0full;
  x = (x | x >> 4) & 0x00ff00ff00ff00ffull;
  x = (x | x >> 8) & 0x0000ffff0000ffffull;
  return (x | x >> 16) & 0xffffffffull;
}
constexpr std::uint64_t spread3(std::uint64_t x) {
  x &= 0x1fffffull;
  x = (x | x << 32) & 0x001f00000000ffffull;
  x = (x | x << 16) & 0x001f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  return (x | x << 2) & 0x1249249249249249ull;
}
constexpr std::uint64_t compact3(std::uint64_t x) {
  x &= 0x1249249249249249ull;
  x = (x | x >> 2) & 0x10c30c30c30c30c3ull;
  x = (x | x >> 4) & 0x100f00f00f00f00full;
  x = (x | x >> 8) & 0x001f0000ff0000ffull;
  x = (x | x >> 16) & 0x001f00000000ffffull;
  return (x | x >> 32) & 0x1fffffull;
}
}  // namespace detail

/// The Morton key of block coordinates c: the bits of the coordinates interleaved, direction 0 the
/// most significant of each group of D, so that blocks close in space get close keys (and in 1D
/// the key is the coordinate). Coordinates must be below 2^morton_bits<D>.
template <int D>
constexpr std::uint64_t morton_key(const std::array<int, D>& c) {
  static_assert(D >= 1 && D <= 3);
  const auto u = [&](int a) { return static_cast<std::uint64_t>(c[static_cast<std::size_t>(a)]); };
  if constexpr (D == 1)
    return u(0);
  else if constexpr (D == 2)
    return detail::spread2(u(0)) << 1 | detail::spread2(u(1));
  else
    return detail::spread3(u(0)) << 2 | detail::spread3(u(1)) << 1 | detail::spread3(u(2));
}

/// The block coordinates of Morton key k (the inverse of morton_key).
template <int D>
constexpr std::array<int, D> morton_coord(std::uint64_t k) {
  if constexpr (D == 1)
    return {static_cast<int>(k)};
  else if constexpr (D == 2)
    return {static_cast<int>(detail::compact2(k >> 1)), static_cast<int>(detail::compact2(k))};
  else
    return {static_cast<int>(detail::compact3(k >> 2)), static_cast<int>(detail::compact3(k >> 1)),
            static_cast<int>(detail::compact3(k))};
}

/// Block key -> slot, for the blocks a grid stores (open addressing, linear probing, at most half
/// full). Its size follows the stored blocks, never the domain.
class BlockTable {
 public:
  static constexpr std::int32_t none = -1;

  /// Map keys[s] to s for every s (keys unique); replaces what the table held.
  template <class Key>
  void assign(const std::vector<Key>& keys) {
    std::size_t cap = 16;
    while (cap < 2 * keys.size()) cap *= 2;
    if (key_.size() != cap) {
      key_.assign(cap, empty);
      slot_.assign(cap, none);
      shift_ = 64 - std::countr_zero(cap);
    } else {
      for (std::size_t i : used_) key_[i] = empty, slot_[i] = none;
    }
    used_.clear();
    for (std::size_t s = 0; s < keys.size(); ++s) {
      std::size_t i = home(static_cast<std::uint64_t>(keys[s]));
      while (key_[i] != empty) i = (i + 1) & (cap - 1);
      key_[i] = static_cast<std::uint64_t>(keys[s]);
      slot_[i] = static_cast<std::int32_t>(s);
      used_.push_back(i);
    }
  }
  /// The slot of `key`, or none.
  std::int32_t find(std::uint64_t key) const {
    if (key_.empty()) return none;
    const std::size_t mask = key_.size() - 1;
    for (std::size_t i = home(key);; i = (i + 1) & mask) {
      if (key_[i] == key) return slot_[i];
      if (key_[i] == empty) return none;
    }
  }

 private:
  static constexpr std::uint64_t empty = ~std::uint64_t(0);  // no Morton key reaches it
  std::size_t home(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);  // Fibonacci hashing
  }
  std::vector<std::uint64_t> key_;
  std::vector<std::int32_t> slot_;
  std::vector<std::size_t> used_;  ///< occupied entries, cleared on the next assign
  int shift_ = 60;
};

}  // namespace materia::grid
