// The block-local grid of one particle block: the 2^D grid blocks (16^D nodes) its particles reach,
// as a dense array with constant strides. P2G accumulates into it and then adds it to the sparse
// grid; G2P copies the grid velocities into it first. Each thread owns one.
#pragma once
#include <algorithm>
#include <array>
#include <vector>

#include "materia/core/simd.hpp"
#include "materia/grid/particle_blocks.hpp"

namespace materia::transfer {

/// The scratch buffer (parallel::Scratch) of the P2G passes' local grids, which every pass leaves
/// zero after its bin.
struct LocalGridTag;

template <int D>
struct LocalGrid {
  static constexpr int n = 2 * grid::Grid<D>::block_nodes;  ///< nodes per direction
  static constexpr int size = grid::ipow_int(n, D);
  /// Stride of direction a (row-major, last direction fastest).
  static constexpr int stride(int a) { return grid::ipow_int(n, D - 1 - a); }

  /// Grid index of local node 0 of the bin with block coordinates c.
  static std::array<int, D> corner(const std::array<int, D>& c) {
    std::array<int, D> o{};
    for (int a = 0; a < D; ++a)
      o[static_cast<std::size_t>(a)] = c[static_cast<std::size_t>(a)] * grid::Grid<D>::block_nodes - grid::ghost_layers;
    return o;
  }
  /// Local index of grid node i (which the bin's particles reach).
  static int index(const std::array<int, D>& i, const std::array<int, D>& corner) {
    int k = 0;
    for (int a = 0; a < D; ++a) k += (i[static_cast<std::size_t>(a)] - corner[static_cast<std::size_t>(a)]) * stride(a);
    return k;
  }
};

/// Local offsets of the W^D stencil nodes from the stencil base, in LocalGrid<D> indices.
template <int D, int W>
struct StencilOffsets {
  static constexpr std::array<int, grid::ipow_int(W, D)> make() {
    std::array<int, grid::ipow_int(W, D)> o{};
    for (int q = 0; q < grid::ipow_int(W, D); ++q) {
      int r = q, k = 0;
      for (int a = D - 1; a >= 0; --a) {
        k += (r % W) * LocalGrid<D>::stride(a);
        r /= W;
      }
      o[static_cast<std::size_t>(q)] = k;
    }
    return o;
  }
  static constexpr std::array<int, grid::ipow_int(W, D)> local = make();
};

/// Visit the 8^D nodes of each reached grid block: fn(local index, storage index) (storage index
/// < 0 where the block lies outside the grid, so it is not stored).
template <int D, class Fn>
void for_each_reached_node(const typename grid::ParticleBlocks<D>::Bin& bin, Fn&& fn) {
  constexpr int B = grid::Grid<D>::block_nodes;
  constexpr int npb = grid::Grid<D>::nodes_per_block;
  for (int r = 0; r < grid::ParticleBlocks<D>::reach; ++r) {
    const std::int32_t slot = bin.slots[static_cast<std::size_t>(r)];
    if (slot == grid::Grid<D>::no_slot) continue;
    const auto o = grid::reach_offset<D>(r);
    int base = 0;
    for (int a = 0; a < D; ++a) base += o[static_cast<std::size_t>(a)] * B * LocalGrid<D>::stride(a);
    const std::ptrdiff_t storage = static_cast<std::ptrdiff_t>(slot) * npb;
    for (int l = 0; l < npb; ++l) {
      int k = base, rem = l;
      for (int a = D - 1; a >= 0; --a) {
        k += (rem % B) * LocalGrid<D>::stride(a);
        rem /= B;
      }
      fn(k, storage + l);
    }
  }
}

using grid::NodeBox;

/// Visit the nodes of box `box` (local coordinates inside the bin's 2^D reached blocks):
/// fn(local index, storage index), storage index < 0 where the block is not stored.
template <int D, class Fn>
void for_each_node_in_box(const typename grid::ParticleBlocks<D>::Bin& bin, const NodeBox<D>& box, Fn&& fn) {
  constexpr int B = grid::Grid<D>::block_nodes;
  if (box.hi[0] < box.lo[0]) return;
  std::array<int, D> l = box.lo;
  while (true) {
    int r = 0, within = 0, k = 0;
    for (int a = 0; a < D; ++a) {
      const int c = l[static_cast<std::size_t>(a)];
      r = 2 * r + c / B;
      within = within * B + c % B;
      k += c * LocalGrid<D>::stride(a);
    }
    const std::int32_t slot = bin.slots[static_cast<std::size_t>(r)];
    fn(k, slot == grid::Grid<D>::no_slot ? std::ptrdiff_t(-1)
                                         : static_cast<std::ptrdiff_t>(slot) * grid::Grid<D>::nodes_per_block + within);
    int a = D - 1;
    while (a >= 0 && ++l[static_cast<std::size_t>(a)] > box.hi[static_cast<std::size_t>(a)]) {
      l[static_cast<std::size_t>(a)] = box.lo[static_cast<std::size_t>(a)];
      --a;
    }
    if (a < 0) return;
  }
}

}  // namespace materia::transfer
