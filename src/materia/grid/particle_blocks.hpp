// Particles binned by grid block, the blocks of the sparse grid they reach, and the block colouring
// that lets P2G scatter in parallel with a fixed summation order (DESIGN-NOTES: the grid block as
// the unit of work).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "materia/core/error.hpp"
#include "materia/grid/grid.hpp"
#include "materia/parallel/exec.hpp"
#include "materia/parallel/scratch.hpp"

namespace materia::grid {

/// Local node coordinates lo..hi (inclusive, per direction, 0 .. 2B - 1 over the 2^D grid blocks a
/// bin reaches: transfer::LocalGrid) that a bin's stencils reach; empty when hi < lo.
template <int D>
struct NodeBox {
  std::array<int, D> lo, hi;
  NodeBox() {
    lo.fill(2 * Grid<D>::block_nodes);
    hi.fill(-1);
  }
  /// Widen to the W nodes from stencil base `base` (grid indices) on; `corner` is the bin's local node 0.
  void add(const std::array<int, D>& base, const std::array<int, D>& corner, int width) {
    for (std::size_t a = 0; a < static_cast<std::size_t>(D); ++a) {
      lo[a] = std::min(lo[a], base[a] - corner[a]);
      hi[a] = std::max(hi[a], base[a] - corner[a] + width - 1);
    }
  }
};

/// Particle indices grouped by the block of B^D cells (B = 8) that holds them, ascending within a
/// block; the non-empty blocks ("bins") in ascending block order; and the bins of each of the 2^D
/// colours (block coordinates' parities).
///
/// A particle binned in cell c (bin_particles) reaches the nodes c - 2 .. c + 3 (every stencil here;
/// CPDI is checked), so
/// with node coordinates g = i + ghost_layers a particle block b reaches only the grid blocks b and
/// b + 1 in each direction (Grid: 8 nodes per block). Two bins of one colour, 2B = 16 cells
/// apart, never reach the same grid block: the bins of one colour scatter concurrently, and each
/// node's sum is taken colour by colour, bin by bin, particle by particle in the same order
/// whatever the thread count.
template <int D>
struct ParticleBlocks {
  static constexpr int block_cells = 8;  ///< B, equal to Grid<D>::block_nodes
  static constexpr int colours = 1 << D;
  static constexpr int reach = 1 << D;  ///< grid blocks a particle block reaches
  static_assert(block_cells == Grid<D>::block_nodes);

  struct Bin {
    std::array<int, D> coord{};               ///< block coordinates
    BlockKey key = 0;                         ///< Grid::block_key(coord)
    std::size_t begin = 0, end = 0;           ///< order[begin .. end) are its particles
    std::array<std::int32_t, reach> slots{};  ///< grid slots of blocks coord + {0,1}^D (row-major), or no_slot
  };
  std::array<int, D> blocks{};                               ///< particle blocks per direction
  std::vector<std::uint32_t> order;                          ///< particle indices, by block
  std::vector<Bin> bins;                                     ///< non-empty blocks, ascending key
  std::array<std::vector<std::uint32_t>, colours> coloured;  ///< bins of each colour
  /// Per bin, the local nodes its particles' stencils reached in the last P2G (transfer::p2g), which
  /// the G2P passes of the same step read (the positions move only in the last of them); cleared
  /// by binning, and then G2P visits all the reached blocks' nodes.
  std::vector<NodeBox<D>> reached;
  /// Work space of the passes over the bins (P2G's local grids, G2P's chunks, ...), per thread;
  /// mutable: the passes that only read the bins use it too.
  mutable parallel::Scratch scratch;
  // Scratch of the sort, kept between steps.
  struct Run {
    BlockKey key;                 ///< block key of the run's particles
    std::uint32_t begin, length;  ///< particles first + begin .. + length - 1 (relative to first)
    std::uint32_t destination;    ///< where the run goes in `order`
  };
  std::vector<std::vector<Run>> runs;  ///< per thread, over its contiguous share of the particles
  std::vector<std::pair<std::uint32_t, std::uint32_t>> by_key;  ///< (thread, run) in ascending key
};

/// Bin the particles first .. last - 1 at positions x (m) by block (the particles of one velocity
/// field; by default all): a counting sort over runs of equal keys. Each thread computes the keys
/// of a contiguous share of the particles and splits it into runs; the runs are then sorted by key
/// (stable: particle order within a key), which gives the bins and each run's place (particles kept
/// in block order by solver::sort_particles form few runs, already in key order: about the bins
/// plus twice the particles that changed block since the last reordering), and the threads write
/// their runs into `order`. The result is the same for any thread count: bins in ascending Morton
/// key, a bin's particles in ascending index. Nothing is sized by the domain. `order` holds the
/// particle indices themselves.
///
/// A particle is binned by the cell floor(x / h - shift) (clamped to the grid): shift = 0.5 bins the
/// shapes of width 3 by the cell of their stencil base, so the particles that share a base share a
/// bin (sort_bins_by_base). Their stencils still reach only the bin's 2^D grid blocks.
template <int D, class A>
void bin_particles(const GridGeometry<D>& geo, const std::vector<Vec<D>, A>& x, ParticleBlocks<D>& b,
                   std::size_t first = 0, std::size_t last = static_cast<std::size_t>(-1), Real shift = 0) {
  using Run = typename ParticleBlocks<D>::Run;
  last = std::min(last, x.size());
  first = std::min(first, last);
  const std::size_t n = last - first;
  constexpr int B = ParticleBlocks<D>::block_cells;
  for (int a = 0; a < D; ++a)
    b.blocks[static_cast<std::size_t>(a)] = (geo.cells[static_cast<std::size_t>(a)] + B - 1) / B;
  if (x.size() >= (std::size_t(1) << 32)) throw RunError("more than 2^32 particles");
  b.reached.clear();
  b.order.resize(n);
  const Real inv_h = Real(1) / geo.cell_size;
  // One share per thread the run may use; each share is one iteration, so every share is binned
  // whatever team the runtime actually gives.
  const int threads = parallel::max_threads();
  b.runs.resize(static_cast<std::size_t>(threads));
  auto share = [&](int t) { return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads); };
  parallel::for_each(threads, [&](int t) {
    auto& runs = b.runs[static_cast<std::size_t>(t)];
    runs.clear();
    const std::size_t j0 = share(t), j1 = share(t + 1);
    // The keys of a batch first, in a loop without branches that the compiler vectorises, then
    // the runs of equal keys.
    constexpr std::size_t batch = 256;
    BlockKey keys[batch];
    for (std::size_t jb = j0; jb < j1; jb += batch) {
      const std::size_t len = std::min(batch, j1 - jb);
      for (std::size_t l = 0; l < len; ++l) {
        const std::size_t i = first + jb + l;
        std::array<int, D> c{};
        for (int a = 0; a < D; ++a) {
          const Real cell = std::floor((x[i][a] - geo.origin[a]) * inv_h - shift);
          c[static_cast<std::size_t>(a)] =
              static_cast<int>(std::clamp(cell, Real(0), Real(geo.cells[static_cast<std::size_t>(a)] - 1))) / B;
        }
        keys[l] = morton_key<D>(c);
      }
      for (std::size_t l = 0; l < len; ++l) {
        if (!runs.empty() && runs.back().key == keys[l])
          ++runs.back().length;
        else
          runs.push_back(Run{keys[l], static_cast<std::uint32_t>(jb + l), 1, 0});
      }
    }
  });
  // The runs in ascending key, particle order among equal keys.
  b.by_key.clear();
  for (std::size_t t = 0; t < b.runs.size(); ++t)
    for (std::size_t r = 0; r < b.runs[t].size(); ++r)
      b.by_key.emplace_back(static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(r));
  auto key_of = [&](const std::pair<std::uint32_t, std::uint32_t>& q) { return b.runs[q.first][q.second].key; };
  auto before = [&](const auto& p, const auto& q) { return key_of(p) < key_of(q); };
  if (!std::is_sorted(b.by_key.begin(), b.by_key.end(), before))
    std::stable_sort(b.by_key.begin(), b.by_key.end(), before);
  b.bins.clear();
  std::uint32_t place = 0;
  for (const auto& q : b.by_key) {
    Run& r = b.runs[q.first][q.second];
    if (b.bins.empty() || b.bins.back().key != r.key) {
      typename ParticleBlocks<D>::Bin bin;
      bin.key = r.key;
      bin.coord = Grid<D>::block_coord(r.key);
      bin.begin = bin.end = place;
      b.bins.push_back(bin);
    }
    r.destination = place;
    place += r.length;
    b.bins.back().end = place;
  }
  parallel::for_each(threads, [&](int t) {
    for (const Run& r : b.runs[static_cast<std::size_t>(t)])
      for (std::uint32_t l = 0; l < r.length; ++l)
        b.order[r.destination + l] = static_cast<std::uint32_t>(first + r.begin + l);
  });
  for (auto& c : b.coloured) c.clear();
  for (std::size_t q = 0; q < b.bins.size(); ++q) {
    int colour = 0;
    for (int a = 0; a < D; ++a) colour |= (b.bins[q].coord[static_cast<std::size_t>(a)] & 1) << a;
    b.coloured[static_cast<std::size_t>(colour)].push_back(static_cast<std::uint32_t>(q));
  }
}

/// Sort each bin's particles by the cell of their stencil base, floor(x / h - shift) (shift 0.5 for
/// the shapes of width 3, whose base is the node below x - h/2; 0 for the others), keeping
/// ascending index among equal cells (a counting sort per bin). The reordering that follows
/// (solver::sort_particles) then stores the particles that share a stencil base next to each other,
/// and G2P sums them as one group (transfer/cpu/group_sums.hpp). Which order a bin's particles have
/// changes the P2G sums' order, never whether they are the same for any thread count.
template <int D, class A>
void sort_bins_by_base(const GridGeometry<D>& geo, const std::vector<Vec<D>, A>& x, Real shift, ParticleBlocks<D>& b) {
  constexpr int B = ParticleBlocks<D>::block_cells;
  constexpr int span = B + 4;  // bases from the bin's first cell - 2 to its last + 2
  constexpr int keys = grid::ipow_int(span, D);
  const Real inv_h = Real(1) / geo.cell_size;
  const auto nb = static_cast<std::ptrdiff_t>(b.bins.size());
  struct SortCount;
  struct SortKey;
  struct SortOut;
  b.scratch.prepare();
  parallel::for_each_balanced(nb, 1, [&](std::ptrdiff_t q) {
    const auto& bin = b.bins[static_cast<std::size_t>(q)];
    const std::size_t n = bin.end - bin.begin;
    std::uint32_t* const key = b.scratch.template get<SortKey, std::uint32_t>(n);
    bool in_order = true;
    for (std::size_t j = 0; j < n; ++j) {
      const auto& xi = x[b.order[bin.begin + j]];
      int k = 0;
      for (int a = 0; a < D; ++a) {
        const int c = static_cast<int>(std::floor((xi[a] - geo.origin[a]) * inv_h - shift)) -
                      bin.coord[static_cast<std::size_t>(a)] * B + 2;
        k = k * span + std::clamp(c, 0, span - 1);
      }
      key[j] = static_cast<std::uint32_t>(k);
      in_order = in_order && (j == 0 || key[j - 1] <= key[j]);
    }
    if (in_order) return;  // the bin's particles (ascending index) are sorted already
    std::uint32_t* const count = b.scratch.template get<SortCount, std::uint32_t>(keys + 1);
    std::uint32_t* const sorted = b.scratch.template get<SortOut, std::uint32_t>(n);
    std::fill(count, count + keys + 1, 0u);
    for (std::size_t j = 0; j < n; ++j) ++count[static_cast<std::size_t>(key[j]) + 1];
    for (int k = 0; k < keys; ++k) count[static_cast<std::size_t>(k) + 1] += count[static_cast<std::size_t>(k)];
    for (std::size_t j = 0; j < n; ++j) sorted[count[key[j]]++] = b.order[bin.begin + j];
    std::copy(sorted, sorted + n, b.order.begin() + static_cast<std::ptrdiff_t>(bin.begin));
  });
}

/// Offset of the r-th reached grid block (r in 0 .. 2^D, row-major over {0,1}^D).
template <int D>
constexpr std::array<int, D> reach_offset(int r) {
  std::array<int, D> o{};
  for (int a = D - 1; a >= 0; --a) {
    o[static_cast<std::size_t>(a)] = r & 1;
    r >>= 1;
  }
  return o;
}

/// Activate the grid blocks the binned particles reach, plus the blocks holding the mirror nodes of
/// the upper faces' ghost layers (so a wall can fold every ghost onto its mirror: `mirrored_faces`
/// lists the faces, 2a + 1 for the upper face of direction a; lower ghosts mirror inside their own
/// block). Fields are zeroed; each bin learns the slots of the blocks it reaches.
template <int D>
void activate_blocks(ParticleBlocks<D>& b, Grid<D>& g, const std::vector<int>& mirrored_faces) {
  std::vector<BlockKey> keys;
  keys.reserve(b.bins.size() * ParticleBlocks<D>::reach);
  auto add = [&](const std::array<int, D>& c) {
    for (int a = 0; a < D; ++a)
      if (c[static_cast<std::size_t>(a)] >= g.blocks[static_cast<std::size_t>(a)]) return;
    keys.push_back(g.block_key(c));
  };
  for (const auto& bin : b.bins)
    for (int r = 0; r < ParticleBlocks<D>::reach; ++r) {
      auto c = bin.coord;
      const auto o = reach_offset<D>(r);
      for (int a = 0; a < D; ++a) c[static_cast<std::size_t>(a)] += o[static_cast<std::size_t>(a)];
      add(c);
    }
  auto normalise = [&] {
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  };
  normalise();
  for (int f : mirrored_faces) {
    const int a = f / 2;
    const int face = g.geometry.cells[static_cast<std::size_t>(a)] + ghost_layers;  // g of the face node
    const int ghost_block = (face + 1) >> Grid<D>::block_shift,
              last_ghost_block = (face + ghost_layers) >> Grid<D>::block_shift;
    const std::size_t n = keys.size();
    for (std::size_t q = 0; q < n; ++q) {
      auto c = g.block_coord(keys[q]);
      const int ca = c[static_cast<std::size_t>(a)];
      if (ca < ghost_block || ca > last_ghost_block) continue;
      for (int d = 1; d <= ghost_layers; ++d) {
        c[static_cast<std::size_t>(a)] = (face - d) >> Grid<D>::block_shift;
        add(c);
      }
    }
    normalise();
  }
  g.set_active(keys);
  for (auto& bin : b.bins)
    for (int r = 0; r < ParticleBlocks<D>::reach; ++r) {
      auto c = bin.coord;
      const auto o = reach_offset<D>(r);
      for (int a = 0; a < D; ++a) c[static_cast<std::size_t>(a)] += o[static_cast<std::size_t>(a)];
      bin.slots[static_cast<std::size_t>(r)] = g.slot(c);
    }
}

/// Calls fn(q) for every bin q, colour by colour, the bins of a colour in parallel; fn returns the
/// smallest particle index it could not handle (or size_t(-1)); the smallest over all is returned.
template <int D, class Fn>
std::size_t for_each_bin_by_colour(const ParticleBlocks<D>& b, Fn&& fn) {
  std::size_t failed = static_cast<std::size_t>(-1);
  b.scratch.prepare();
  for (const auto& bins : b.coloured) {
    const auto nb = static_cast<std::ptrdiff_t>(bins.size());
    failed = parallel::min_over_balanced(nb, 1, failed,
                                         [&](std::ptrdiff_t q) { return fn(bins[static_cast<std::size_t>(q)]); });
  }
  return failed;
}

/// Calls fn(q) for every bin q in parallel (gather passes: each call writes its own particles).
template <int D, class Fn>
std::size_t for_each_bin(const ParticleBlocks<D>& b, Fn&& fn) {
  b.scratch.prepare();
  const auto nb = static_cast<std::ptrdiff_t>(b.bins.size());
  return parallel::min_over_balanced(nb, 1, static_cast<std::size_t>(-1),
                                     [&](std::ptrdiff_t q) { return fn(static_cast<std::size_t>(q)); });
}

}  // namespace materia::grid
