// Sparse background grid: node fields stored by blocks of 8^D nodes, and only the blocks that
// particles reach (DESIGN-NOTES: the grid block as the unit of work). The grid state is temporary:
// the active blocks are chosen and every field cleared at the start of each step.
#pragma once
#include <algorithm>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "materia/core/error.hpp"
#include "materia/grid/block_keys.hpp"
#include "materia/grid/grid_geometry.hpp"
#include "materia/parallel/exec.hpp"

namespace materia::grid {

constexpr int ipow_int(int b, int e) {
  return e == 0 ? 1 : b * ipow_int(b, e - 1);
}

/// Which rank's block it is: every block of a run on one process is owned; a distributed run
/// (the MPI issue) also stores ghost blocks, copies of blocks owned elsewhere whose partial sums go to
/// their owner (solver/halo.hpp).
enum class BlockRole : std::uint8_t { owned, ghost };

/// A node field a model adds (for example a temperature): `components` Reals per node, by name.
/// A summed field is zeroed when the blocks are activated (P2G adds into it); the others are only
/// sized (a grid verb writes them before anything reads them).
struct NodeColumn {
  std::string name;
  int components = 1;
  bool summed = true;
  std::vector<Real> values;
};

/// The block key: Morton order of the block coordinates (block_keys.hpp).
using BlockKey = std::uint64_t;

/// Node fields (SoA): mass (kg), momentum (kg m/s), force (N), velocities before and after the
/// update (m/s), external force (N, gravity and body forces, kept for the work they do), and the
/// node columns the models add.
///
/// Nodes are addressed by g_a = i_a + ghost_layers >= 0 (i_a the grid index, ghosts negative) and
/// grouped into blocks of 8 nodes per direction: block (g_a >> 3), local node (g_a & 7). A block is
/// stored only when active; field index = slot * nodes_per_block + local (row-major, last
/// direction fastest). Slots follow ascending Morton keys, so the storage order is fixed by the
/// set of active blocks and never by the thread count; the key -> slot table holds only the
/// active blocks (BlockTable), so nothing is sized by the domain.
template <int D>
struct Grid {
  static constexpr int block_nodes = 8;  ///< nodes per block per direction
  static constexpr int block_shift = 3;
  static constexpr int nodes_per_block = ipow_int(block_nodes, D);
  static constexpr std::int32_t no_slot = BlockTable::none;

  GridGeometry<D> geometry;
  std::array<int, D> blocks{};   ///< blocks per direction covering all nodes, ghosts included
  std::vector<BlockKey> active;  ///< block key of each slot, ascending
  std::vector<BlockRole> role;   ///< per slot: owned, or a ghost copy of another rank's block
  std::vector<Real> mass;
  std::vector<Vec<D>> momentum, force, external_force, velocity, velocity_new;
  std::vector<NodeColumn> columns;  ///< the models' node fields, by name

  explicit Grid(const GridGeometry<D>& g) : geometry(g) {
    for (int a = 0; a < D; ++a) {
      blocks[static_cast<std::size_t>(a)] = (g.nodes(a) + block_nodes - 1) / block_nodes;
      if (blocks[static_cast<std::size_t>(a)] >= (std::int64_t(1) << morton_bits<D>))
        throw RunError("the grid has more than 2^" + std::to_string(morton_bits<D> + block_shift) +
                       " nodes in one direction");
    }
  }

  /// Stored nodes (active blocks x nodes per block).
  Index size() const { return static_cast<Index>(mass.size()); }
  /// Key of the block with block coordinates c.
  static BlockKey block_key(const std::array<int, D>& c) { return morton_key<D>(c); }
  static std::array<int, D> block_coord(BlockKey key) { return morton_coord<D>(key); }
  /// Whether block coordinates c lie in the grid.
  bool in_blocks(const std::array<int, D>& c) const {
    for (int a = 0; a < D; ++a)
      if (c[static_cast<std::size_t>(a)] < 0 || c[static_cast<std::size_t>(a)] >= blocks[static_cast<std::size_t>(a)])
        return false;
    return true;
  }
  /// Storage slot of the block `key`, or no_slot when it is not active.
  std::int32_t slot(BlockKey key) const { return table_.find(key); }
  /// Storage slot of the block at coordinates c, or no_slot (not active, or outside the grid).
  std::int32_t slot(const std::array<int, D>& c) const { return in_blocks(c) ? slot(block_key(c)) : no_slot; }

  /// Every node field with its name, Reals per node and whether activation zeroes it:
  /// fn(name, vector, components, summed). The one list that activation and the memory
  /// accounting read.
  template <class Fn>
  void for_each_field(Fn&& fn) {
    fn("mass", mass, 1, true);
    fn("momentum", momentum, D, true);
    fn("force", force, D, true);
    fn("external_force", external_force, D, true);
    fn("velocity", velocity, D, false);
    fn("velocity_new", velocity_new, D, false);
    for (NodeColumn& c : columns) fn(c.name, c.values, c.components, c.summed);
  }
  /// Add a node field (no-op when one of that name exists); sized at the next activation.
  void add_column(const std::string& name, int components, bool summed) {
    if (column(name)) return;
    columns.push_back({name, components, summed, {}});
  }
  NodeColumn* column(const std::string& name) {
    for (NodeColumn& c : columns)
      if (c.name == name) return &c;
    return nullptr;
  }
  const NodeColumn* column(const std::string& name) const { return const_cast<Grid*>(this)->column(name); }

  /// Make exactly the blocks `keys` (ascending, unique) active, all owned, and zero the summed
  /// fields (mass, momentum, forces, summed columns). The others are sized but left as they are:
  /// the grid verbs write them on every stored node before anything reads them.
  void set_active(const std::vector<BlockKey>& keys) {
    active = keys;
    role.assign(active.size(), BlockRole::owned);
    table_.assign(active);
    const std::size_t n = active.size() * static_cast<std::size_t>(nodes_per_block);
    for_each_field([&](const auto&, auto& v, int components, bool summed) {
      using T = typename std::decay_t<decltype(v)>::value_type;  // Real or Vec<D>: components Reals per node
      const std::size_t size = n * static_cast<std::size_t>(components) * sizeof(Real) / sizeof(T);
      v.resize(size);
      if (!summed) return;
      parallel::for_each(static_cast<std::ptrdiff_t>(size),
                         [&](std::ptrdiff_t k) { v[static_cast<std::size_t>(k)] = T{}; });
    });
  }
  /// Every block active (small grids: tests, grid output).
  void activate_all() {
    std::vector<BlockKey> keys;
    std::array<int, D> c{};
    for (bool more = true; more;) {
      keys.push_back(block_key(c));
      more = false;
      for (int a = D - 1; a >= 0 && !more; --a) {
        auto& ca = c[static_cast<std::size_t>(a)];
        more = ++ca < blocks[static_cast<std::size_t>(a)];
        if (!more) ca = 0;
      }
    }
    std::sort(keys.begin(), keys.end());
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
    const std::int32_t s = slot(block_key(c));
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

  /// Bytes held per stored node by the fixed fields (for_each_field without columns), and per
  /// stored block with its key, role and table entries (about two table entries per block).
  static constexpr std::size_t bytes_per_node() { return sizeof(Real) + 5 * sizeof(Vec<D>); }
  static constexpr std::size_t bytes_per_block(std::size_t column_reals = 0) {
    return static_cast<std::size_t>(nodes_per_block) * (bytes_per_node() + column_reals * sizeof(Real)) +
           sizeof(BlockKey) + sizeof(BlockRole) + 2 * (sizeof(std::uint64_t) + sizeof(std::int32_t));
  }

 private:
  BlockTable table_;
};

}  // namespace materia::grid
