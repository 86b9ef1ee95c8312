// Sparse background grid: node fields stored by blocks of 8^D nodes, and only the blocks that
// particles reach (DESIGN-NOTES: the grid block as the unit of work). The grid state is temporary:
// the active blocks are chosen and every field cleared at the start of each step.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "materia/grid/grid_geometry.hpp"
#include "materia/parallel/exec.hpp"

namespace materia::grid {

constexpr int ipow_int(int b, int e) {
  return e == 0 ? 1 : b * ipow_int(b, e - 1);
}

/// Node fields (SoA): mass (kg), momentum (kg m/s), force (N), velocities before and after the
/// update (m/s), external force (N, gravity and body forces, kept for the work they do).
///
/// Nodes are addressed by g_a = i_a + ghost_layers >= 0 (i_a the grid index, ghosts negative) and
/// grouped into blocks of 8 nodes per direction: block (g_a >> 3), local node (g_a & 7). A block is
/// stored only when active; field index = slot * nodes_per_block + local (row-major, last
/// direction fastest). Slots follow ascending block keys, so the storage order is fixed by the
/// set of active blocks and never by the thread count.
template <int D>
struct Grid {
  static constexpr int block_nodes = 8;  ///< nodes per block per direction
  static constexpr int block_shift = 3;
  static constexpr int nodes_per_block = ipow_int(block_nodes, D);
  static constexpr std::int32_t no_slot = -1;

  GridGeometry<D> geometry;
  std::array<int, D> blocks{};        ///< blocks per direction covering all nodes, ghosts included
  std::vector<std::int32_t> slot_of;  ///< per block key: its storage slot, or no_slot
  std::vector<std::int64_t> active;   ///< block key of each slot, ascending
  std::vector<Real> mass;
  std::vector<Vec<D>> momentum, force, external_force, velocity, velocity_new;

  explicit Grid(const GridGeometry<D>& g) : geometry(g) {
    std::int64_t nb = 1;
    for (int a = 0; a < D; ++a) {
      blocks[static_cast<std::size_t>(a)] = (g.nodes(a) + block_nodes - 1) / block_nodes;
      nb *= blocks[static_cast<std::size_t>(a)];
    }
    slot_of.assign(static_cast<std::size_t>(nb), no_slot);
  }

  /// Stored nodes (active blocks x nodes per block).
  Index size() const { return static_cast<Index>(mass.size()); }
  std::int64_t block_count() const { return static_cast<std::int64_t>(slot_of.size()); }

  /// Key of the block with block coordinates c.
  std::int64_t block_key(const std::array<int, D>& c) const {
    std::int64_t k = 0;
    for (int a = 0; a < D; ++a) k = k * blocks[static_cast<std::size_t>(a)] + c[static_cast<std::size_t>(a)];
    return k;
  }
  std::array<int, D> block_coord(std::int64_t key) const {
    std::array<int, D> c{};
    for (int a = D - 1; a >= 0; --a) {
      c[static_cast<std::size_t>(a)] = static_cast<int>(key % blocks[static_cast<std::size_t>(a)]);
      key /= blocks[static_cast<std::size_t>(a)];
    }
    return c;
  }

  /// Make exactly the blocks `keys` (ascending, unique) active and zero the accumulated fields
  /// (mass, momentum, forces). The velocities are sized but left as they are: the grid verbs
  /// write them on every stored node before anything reads them.
  void set_active(const std::vector<std::int64_t>& keys) {
    for (std::int64_t k : active) slot_of[static_cast<std::size_t>(k)] = no_slot;
    active = keys;
    for (std::size_t s = 0; s < active.size(); ++s)
      slot_of[static_cast<std::size_t>(active[s])] = static_cast<std::int32_t>(s);
    const std::size_t n = active.size() * static_cast<std::size_t>(nodes_per_block);
    for (auto* f : {&mass}) f->resize(n);
    for (auto* f : {&momentum, &force, &external_force, &velocity, &velocity_new}) f->resize(n);
    const auto nn = static_cast<std::ptrdiff_t>(n);
    parallel::for_each(nn, [&](std::ptrdiff_t k) {
      const auto i = static_cast<std::size_t>(k);
      mass[i] = 0;
      momentum[i] = force[i] = external_force[i] = Vec<D>{};
    });
  }
  /// Every block active (small grids: tests, grid output).
  void activate_all() {
    std::vector<std::int64_t> keys(slot_of.size());
    for (std::size_t k = 0; k < keys.size(); ++k) keys[k] = static_cast<std::int64_t>(k);
    set_active(keys);
  }

  /// True if node i (grid index, ghosts negative) lies in the grid, ghost layers included.
  bool in_grid(const std::array<int, D>& i) const {
    for (int a = 0; a < D; ++a) {
      const int g = i[static_cast<std::size_t>(a)] + ghost_layers;
      if (g < 0 || g >= geometry.nodes(a)) return false;
    }
    return true;
  }
  /// Storage index of node i, or -1 when its block is not active (or i is outside the grid).
  Index node_index(const std::array<int, D>& i) const {
    if (!in_grid(i)) return -1;
    std::array<int, D> c{};
    Index local = 0;
    for (int a = 0; a < D; ++a) {
      const int g = i[static_cast<std::size_t>(a)] + ghost_layers;
      c[static_cast<std::size_t>(a)] = g >> block_shift;
      local = local * block_nodes + (g & (block_nodes - 1));
    }
    const std::int32_t s = slot_of[static_cast<std::size_t>(block_key(c))];
    return s == no_slot ? -1 : static_cast<Index>(s) * nodes_per_block + local;
  }
  /// Grid index of storage index k (may lie past the grid's last node: block padding).
  std::array<int, D> node_ijk(Index k) const {
    const auto c = block_coord(active[static_cast<std::size_t>(k / nodes_per_block)]);
    Index local = k % nodes_per_block;
    std::array<int, D> i{};
    for (int a = D - 1; a >= 0; --a) {
      i[static_cast<std::size_t>(a)] =
          c[static_cast<std::size_t>(a)] * block_nodes + static_cast<int>(local % block_nodes) - ghost_layers;
      local /= block_nodes;
    }
    return i;
  }

  /// Bytes held per stored node, and per block of the domain (the slot table).
  static constexpr std::size_t bytes_per_node() { return sizeof(Real) + 5 * sizeof(Vec<D>); }
  static constexpr std::size_t bytes_per_block() {
    return static_cast<std::size_t>(nodes_per_block) * bytes_per_node() + sizeof(std::int64_t);
  }
};

}  // namespace materia::grid
