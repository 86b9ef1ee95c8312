// What a P2G pass deposits on the grid, the lanes of its node records, and the step that adds a
// bin's local grid to the sparse grid.
#pragma once
#include <cstddef>
#include <vector>

#include "materia/grid/grid.hpp"
#include "materia/grid/particle_blocks.hpp"
#include "materia/transfer/local_grid.hpp"

namespace materia::transfer {

/// No particle failed a parallel pass.
inline constexpr std::size_t no_failure = static_cast<std::size_t>(-1);

/// What a P2G pass deposits: mass and momentum, internal and body forces, or both.
enum class Deposit { momentum = 1, force = 2, all = 3 };

/// Whether a pass deposits mass and momentum, and whether it deposits forces.
constexpr bool deposits_momentum(Deposit d) {
  return (static_cast<int>(d) & 1) != 0;
}
constexpr bool deposits_force(Deposit d) {
  return (static_cast<int>(d) & 2) != 0;
}

/// Lanes of a P2G node record: mass, momentum, internal force, external (body) force.
template <int D, bool Body>
struct DepositLanes {
  static constexpr int mass = 0, momentum = 1, force = 1 + D, external = 1 + 2 * D;
  static constexpr int count = lane_count(1 + 2 * D + (Body ? D : 0));
};

/// Add the nodes of `box` (those the bin's stencils reached) of the bin's local grid `acc` to the
/// grid, the lanes a `What` pass deposits, and zero them for the next bin. A node vector V may hold
/// two records side by side (mls_lanes' pairs): their sum, the first half's plus the second's, is added.
template <int D, Deposit What, bool Body, class V>
void add_local_grid(const typename grid::ParticleBlocks<D>::Bin& bin, const NodeBox<D>& box, V* acc, grid::Grid<D>& g) {
  using Ln = DepositLanes<D, Body>;
  constexpr int halves = static_cast<int>(sizeof(V) / (sizeof(Real) * Ln::count));
  static_assert(halves == 1 || halves == 2);
  for_each_node_in_box<D>(bin, box, [&](int kk, std::ptrdiff_t s) {
    V& r = acc[static_cast<std::size_t>(kk)];
    if (s < 0) {  // a block outside the grid: no stencil reaches it (kept zero)
      r = V{};
      return;
    }
    // The two halves added in one vector operation (the same sums, lane by lane).
    const auto rec = [&] {
      if constexpr (halves == 1)
        return r;
      else
        return __builtin_shufflevector(r, r, 0, 1, 2, 3, 4, 5, 6, 7) +
               __builtin_shufflevector(r, r, 8, 9, 10, 11, 12, 13, 14, 15);
    }();
    const auto gs = static_cast<std::size_t>(s);
    if constexpr (deposits_momentum(What)) {
      g.mass[gs] += rec[Ln::mass];
      for (int b = 0; b < D; ++b) g.momentum[gs][b] += rec[Ln::momentum + b];
    }
    if constexpr (deposits_force(What)) {
      for (int b = 0; b < D; ++b) g.force[gs][b] += rec[Ln::force + b];
      if constexpr (Body)
        for (int b = 0; b < D; ++b) g.external_force[gs][b] += rec[Ln::external + b];
    }
    r = V{};
  });
}

}  // namespace materia::transfer
