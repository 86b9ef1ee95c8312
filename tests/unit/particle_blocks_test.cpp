// Binning of particles by grid block and the colouring that makes the parallel P2G deterministic.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>

#include "materia/grid/particle_blocks.hpp"
#include "materia/particles/particle_set.hpp"

using namespace materia;

namespace {
template <int D>
grid::GridGeometry<D> geometry(int cells) {
  grid::GridGeometry<D> g;
  g.cell_size = 0.1;
  for (int a = 0; a < D; ++a) {
    g.origin[a] = -1;
    g.cells[static_cast<std::size_t>(a)] = cells;
  }
  return g;
}

template <int D>
void check_binning(int cells, std::size_t n) {
  const auto g = geometry<D>(cells);
  std::mt19937 rng(3);
  std::uniform_real_distribution<Real> u(0, 1);
  std::vector<Vec<D>> x(n);
  for (auto& xi : x)
    for (int a = 0; a < D; ++a) xi[a] = g.origin[a] + u(rng) * cells * g.cell_size;
  x[0] = g.upper();  // on the upper faces: binned into the last block
  grid::ParticleBlocks<D> b;
  const int saved_threads = omp_get_max_threads();
  std::vector<std::uint32_t> order_1;
  // The scratch counts must be clean for later calls; the result is the same for any thread count,
  // with the particles in random order (a run per particle) and sorted by bin (few runs).
  for (int pass = 0; pass < 8; ++pass) {
    if (pass == 4) {
      std::vector<Vec<D>> sorted;
      for (std::uint32_t i : b.order) sorted.push_back(x[i]);
      x = sorted;
      order_1.clear();
    }
    const int threads = 1 + pass % 4;
    omp_set_num_threads(threads);
    grid::bin_particles(g, x, b);
    omp_set_num_threads(saved_threads);
    if (order_1.empty()) order_1 = b.order;
    ASSERT_EQ(b.order, order_1) << threads << " threads";
    // Every particle once, ascending within its bin, in the bin whose block holds its cell.
    std::multiset<std::size_t> seen(b.order.begin(), b.order.end());
    ASSERT_EQ(seen.size(), n);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen.count(i), 1u);
    std::size_t listed = 0;
    for (int c = 0; c < grid::ParticleBlocks<D>::colours; ++c) {
      for (std::uint32_t q : b.coloured[static_cast<std::size_t>(c)]) {
        const auto& bin = b.bins[q];
        ASSERT_LT(bin.begin, bin.end) << "an empty block is listed";
        listed += bin.end - bin.begin;
        for (int a = 0; a < D; ++a) EXPECT_EQ(bin.coord[static_cast<std::size_t>(a)] & 1, (c >> a) & 1);
        for (std::size_t j = bin.begin; j < bin.end; ++j) {
          if (j + 1 < bin.end) {
            EXPECT_LT(b.order[j], b.order[j + 1]);
          }
          const auto& xi = x[b.order[j]];
          for (int a = 0; a < D; ++a) {
            const int cell = std::min(cells - 1, static_cast<int>(std::floor((xi[a] - g.origin[a]) / g.cell_size)));
            EXPECT_EQ(cell / 8, bin.coord[static_cast<std::size_t>(a)]);
          }
        }
      }
    }
    EXPECT_EQ(listed, n);
    for (std::size_t q = 0; q + 1 < b.bins.size(); ++q) EXPECT_EQ(b.bins[q].end, b.bins[q + 1].begin);
  }
  // A range of the particles (one velocity field's): exactly those, in their blocks' order.
  omp_set_num_threads(2);
  grid::bin_particles(g, x, b, 7, n - 5);
  omp_set_num_threads(saved_threads);
  ASSERT_EQ(b.order.size(), n - 12);
  std::vector<std::uint32_t> expected;
  for (std::uint32_t i : order_1)
    if (i >= 7 && i < n - 5) expected.push_back(i);
  EXPECT_EQ(b.order, expected);
}
}  // namespace

TEST(ParticleBlocks, EveryParticleOnceInColouredBlocks1D) {
  check_binning<1>(37, 500);
}
TEST(ParticleBlocks, EveryParticleOnceInColouredBlocks2D) {
  check_binning<2>(37, 3000);
}
TEST(ParticleBlocks, EveryParticleOnceInColouredBlocks3D) {
  check_binning<3>(21, 5000);
}

// The sparse grid stores the blocks the particles reach and no others, and every node a stencil
// can reach from a particle's cell (c - 2 .. c + 3) is stored, in a block the bin knows.
TEST(ParticleBlocks, ActiveBlocksCoverEveryReachedNode) {
  const auto geo = geometry<2>(100);
  std::vector<Vec<2>> x;
  for (int i = 0; i < 50; ++i) x.push_back(Vec<2>{{-1 + 0.013 * i + 0.5, -1 + 0.007 * i + 2}});
  x.push_back(geo.upper());  // a corner particle: its ghost layers reach past the last cell
  grid::ParticleBlocks<2> b;
  grid::bin_particles(geo, x, b);
  grid::Grid<2> g(geo);
  grid::activate_blocks(b, g, {1, 3});
  EXPECT_LT(g.active.size(), 20u);  // of 13 x 13 blocks
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int c0 = std::min(99, static_cast<int>(std::floor((x[i][0] + 1) / 0.1)));
    const int c1 = std::min(99, static_cast<int>(std::floor((x[i][1] + 1) / 0.1)));
    for (int di = -2; di <= 3; ++di)
      for (int dj = -2; dj <= 3; ++dj) {
        const std::array<int, 2> node{c0 + di, c1 + dj};
        if (!g.in_grid(node)) continue;
        EXPECT_GE(g.node_index(node), 0) << "node " << node[0] << ", " << node[1] << " of particle " << i;
      }
  }
  // The mirrors of the upper faces' ghost nodes (cells - 1, cells - 2) are stored.
  EXPECT_GE(g.node_index({98, 98}), 0);
  EXPECT_GE(g.node_index({98, 102}), 0);
  EXPECT_GE(g.node_index({102, 98}), 0);
  // A node far from every particle is not.
  EXPECT_EQ(g.node_index({50, 20}), -1);
  for (const auto& bin : b.bins)
    for (std::int32_t slot : bin.slots) EXPECT_LT(slot, static_cast<std::int32_t>(g.active.size()));
}

// The parallel visit reports the smallest failing particle, whatever the schedule.
TEST(ParticleBlocks, ReportsSmallestFailure) {
  const auto g = geometry<2>(40);
  std::vector<Vec<2>> x;
  for (int i = 0; i < 400; ++i) x.push_back(Vec<2>{{-1 + 0.01 * (i % 40) * 10, -1 + 0.1 * (i / 40)}});
  grid::ParticleBlocks<2> b;
  grid::bin_particles(g, x, b);
  std::vector<int> visits(x.size(), 0);
  const std::size_t failed = grid::for_each_bin_by_colour(b, [&](std::size_t q) {
    std::size_t bad = static_cast<std::size_t>(-1);
    for (std::size_t j = b.bins[q].begin; j < b.bins[q].end; ++j) {
      const std::size_t i = b.order[j];
      ++visits[i];
      if (i == 123 || i == 377) bad = std::min(bad, i);
    }
    return bad;
  });
  EXPECT_EQ(failed, 123u);
  for (int v : visits) EXPECT_EQ(v, 1);
}

// Reordering by block moves every field of a particle together (in place, by cycles).
TEST(ParticleSet, PermuteMovesWholeParticles) {
  particles::ParticleSet<2> p;
  p.keep_domain = false;
  const std::size_t n = 257;
  for (std::size_t i = 0; i < n; ++i) {
    const Real r = static_cast<Real>(i);
    p.add(static_cast<Index>(i), 0, 0, 1 + r, 2 + r, Vec<2>{{r, -r}}, Vec<2>{{3 * r, 1}}, Mat<2>{});
    p.stress.back()(0, 1) = 5 * r;
  }
  std::vector<std::uint32_t> order(n);
  for (std::size_t j = 0; j < n; ++j) order[j] = static_cast<std::uint32_t>((j * 101) % n);  // 101 is prime to 257
  std::vector<std::byte> scratch;
  p.permute(order, scratch);
  for (std::size_t j = 0; j < n; ++j) {
    const Real r = static_cast<Real>(order[j]);
    ASSERT_EQ(p.id[j], static_cast<Index>(order[j]));
    EXPECT_EQ(p.mass[j], 1 + r);
    EXPECT_EQ(p.volume0[j], 2 + r);
    EXPECT_EQ(p.position[j][1], -r);
    EXPECT_EQ(p.velocity[j][0], 3 * r);
    EXPECT_EQ(p.stress[j](0, 1), 5 * r);
  }
  EXPECT_TRUE(p.domain0.empty());
}

// Every particle array of 64 KiB or more starts a 4 KiB page, whatever malloc would have done
// (core/page_allocator.hpp), through growth by push_back and after a permutation; small arrays are
// allocated as usual.
TEST(ParticleSet, LargeArraysStartAPage) {
  auto page_offset = [](const void* q) { return reinterpret_cast<std::uintptr_t>(q) % 4096; };
  particles::ParticleSet<3> p;
  p.keep_domain = false;
  const std::size_t n = 5000;  // 5000 x 72 B = 360 KB per matrix array, 40 KB per scalar array
  for (std::size_t i = 0; i < n; ++i) {
    const Real r = static_cast<Real>(i);
    p.add(static_cast<Index>(i), 0, 0, 1, 1, Vec<3>{{r, 0, 0}}, Vec<3>{}, Mat<3>{});
  }
  EXPECT_EQ(page_offset(p.position.data()), 0u);
  EXPECT_EQ(page_offset(p.velocity.data()), 0u);
  EXPECT_EQ(page_offset(p.affine.data()), 0u);
  EXPECT_EQ(page_offset(p.deformation.data()), 0u);
  EXPECT_EQ(page_offset(p.stress.data()), 0u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p.mass.data()) % alignof(Real), 0u);  // 40 KB: below the threshold
  std::vector<std::uint32_t> order(n);
  for (std::size_t j = 0; j < n; ++j) order[j] = static_cast<std::uint32_t>(n - 1 - j);
  std::vector<std::byte> scratch;
  p.permute(order, scratch);
  EXPECT_EQ(page_offset(p.stress.data()), 0u);
  EXPECT_EQ(p.position[0][0], static_cast<Real>(n - 1));
  particles::ParticleSet<3> copy = p;  // copies allocate through the same allocator
  EXPECT_EQ(page_offset(copy.deformation.data()), 0u);
  EXPECT_EQ(copy.position[n - 1][0], 0);
}
