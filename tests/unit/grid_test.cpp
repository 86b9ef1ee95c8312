// The sparse grid's block keys (Morton order), its key -> slot table, block roles, node columns,
// and the per-thread work space of the parallel layer.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>

#include "materia/grid/grid.hpp"
#include "materia/io/vti_writer.hpp"
#include "materia/parallel/scratch.hpp"

using namespace materia;

namespace {

// The Morton key by its definition: bit b of coordinate a goes to bit D b + (D - 1 - a).
template <int D>
std::uint64_t morton_by_definition(const std::array<int, D>& c) {
  std::uint64_t k = 0;
  for (int bit = 0; bit < grid::morton_bits<D>; ++bit)
    for (int a = 0; a < D; ++a)
      k |= static_cast<std::uint64_t>((c[static_cast<std::size_t>(a)] >> bit) & 1) << (D * bit + (D - 1 - a));
  return k;
}

template <int D>
void check_morton() {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(0, (1 << std::min(grid::morton_bits<D>, 30)) - 1);
  for (int t = 0; t < 2000; ++t) {
    std::array<int, D> c{};
    for (auto& x : c) x = coord(rng);
    const std::uint64_t k = grid::morton_key<D>(c);
    EXPECT_EQ(k, morton_by_definition<D>(c));
    EXPECT_EQ(grid::morton_coord<D>(k), c);
  }
}

grid::GridGeometry<2> square(int cells) {
  grid::GridGeometry<2> g;
  g.cell_size = 0.1;
  g.cells = {cells, cells};
  return g;
}

}  // namespace

TEST(BlockKeys, MortonKeysInterleaveTheCoordinatesAndInvert) {
  check_morton<2>();
  check_morton<3>();
  EXPECT_EQ(grid::morton_key<1>({12345}), 12345u);
  // Within a 2 x 2 group the order is row-major (direction 0 most significant), and the groups
  // follow each other along the curve: (0,0) (0,1) (1,0) (1,1) (0,2) ...
  EXPECT_EQ(grid::morton_key<2>({0, 1}), 1u);
  EXPECT_EQ(grid::morton_key<2>({1, 0}), 2u);
  EXPECT_EQ(grid::morton_key<2>({1, 1}), 3u);
  EXPECT_EQ(grid::morton_key<2>({0, 2}), 4u);
  EXPECT_EQ(grid::morton_key<3>({1, 0, 0}), 4u);
}

TEST(BlockKeys, TheTableFindsEveryStoredKeyAndNoOther) {
  std::mt19937_64 rng(3);
  std::set<std::uint64_t> keys;
  while (keys.size() < 5000) keys.insert(rng() >> 2);
  const std::vector<std::uint64_t> v(keys.begin(), keys.end());
  grid::BlockTable t;
  for (int round = 0; round < 2; ++round) {  // the second assign reuses the table
    t.assign(v);
    for (std::size_t s = 0; s < v.size(); ++s) ASSERT_EQ(t.find(v[s]), static_cast<std::int32_t>(s));
    for (int q = 0; q < 5000; ++q) {
      const std::uint64_t k = rng() >> 2;
      if (!keys.count(k)) {
        EXPECT_EQ(t.find(k), grid::BlockTable::none);
      }
    }
  }
  t.assign(std::vector<std::uint64_t>{v[0]});  // a smaller set: the old keys are gone
  EXPECT_EQ(t.find(v[0]), 0);
  EXPECT_EQ(t.find(v[1]), grid::BlockTable::none);
}

TEST(Grid, SlotsFollowAscendingKeysAndNothingIsSizedByTheDomain) {
  // 2^20 cells per direction in 2D: 2^34 blocks; two stored.
  grid::Grid<2> g(square(1 << 20));
  const auto far = grid::Grid<2>::block_key({100000, 3}), near = grid::Grid<2>::block_key({1, 2});
  g.set_active({near, far});
  EXPECT_EQ(g.slot(near), 0);
  EXPECT_EQ(g.slot(far), 1);
  EXPECT_EQ(g.slot(grid::Grid<2>::block_key({1, 3})), grid::Grid<2>::no_slot);
  EXPECT_EQ(g.slot(std::array<int, 2>{-1, 0}), grid::Grid<2>::no_slot);  // outside the grid
  EXPECT_EQ(g.size(), 2 * grid::Grid<2>::nodes_per_block);
  // node (8, 16) - ghost layers: block (1, 2), local node (0, 0)
  EXPECT_EQ(g.node_index({8 - grid::ghost_layers, 16 - grid::ghost_layers}), 0);
  EXPECT_EQ(g.node_ijk(0), (std::array<int, 2>{8 - grid::ghost_layers, 16 - grid::ghost_layers}));
  for (auto r : g.role) EXPECT_EQ(r, grid::BlockRole::owned);
  EXPECT_EQ(g.role.size(), 2u);
}

TEST(Grid, ActivateAllStoresEveryBlockInKeyOrder) {
  grid::Grid<2> g(square(30));  // 35 nodes: 5 blocks per direction
  g.activate_all();
  ASSERT_EQ(g.active.size(), 25u);
  EXPECT_TRUE(std::is_sorted(g.active.begin(), g.active.end()));
  for (int i = -grid::ghost_layers; i <= 30 + grid::ghost_layers; ++i)
    for (int j = -grid::ghost_layers; j <= 30 + grid::ghost_layers; ++j) {
      const Index k = g.node_index({i, j});
      ASSERT_GE(k, 0);
      EXPECT_EQ(g.node_ijk(k), (std::array<int, 2>{i, j}));
    }
}

TEST(Grid, AModelsNodeColumnIsSizedZeroedCountedAndWritten) {
  grid::Grid<2> g(square(6));
  g.add_column("temperature", 1, true);
  g.add_column("heat_flux", 2, false);
  g.add_column("temperature", 1, true);  // once
  ASSERT_EQ(g.columns.size(), 2u);
  g.activate_all();
  const std::size_t n = static_cast<std::size_t>(g.size());
  EXPECT_EQ(g.column("temperature")->values.size(), n);
  EXPECT_EQ(g.column("heat_flux")->values.size(), 2 * n);
  const auto node = static_cast<std::size_t>(g.node_index({3, 2}));
  g.column("temperature")->values[node] = 300;
  g.mass[node] = 1;
  const std::string vti = io::grid_vti(g);
  EXPECT_NE(vti.find("Name=\"temperature\" NumberOfComponents=\"1\""), std::string::npos);
  EXPECT_NE(vti.find("Name=\"heat_flux\" NumberOfComponents=\"2\""), std::string::npos);
  g.activate_all();  // a summed column starts every step at zero, like the mass
  EXPECT_EQ(g.column("temperature")->values[node], 0);
  EXPECT_EQ(g.mass[node], 0);
  // The list of fields is the one the memory accounting knows.
  std::size_t reals = 0;
  g.for_each_field([&](const auto&, auto& v, int, bool) {
    reals += v.size() * sizeof(typename std::decay_t<decltype(v)>::value_type) / sizeof(Real);
  });
  EXPECT_EQ(reals * sizeof(Real), n * (grid::Grid<2>::bytes_per_node() + 3 * sizeof(Real)));
}

TEST(Scratch, EachThreadHasItsOwnBuffersOneForEachTagAndType) {
  struct A;
  struct B;
  parallel::Scratch s;
  s.prepare();
  const int threads = parallel::max_threads();
  std::vector<int*> seen(static_cast<std::size_t>(threads), nullptr);
  bool zero = true;
#pragma omp parallel for schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    int* a = s.get<A, int>(100);
    for (int i = 0; i < 100; ++i) {
      if (a[i] != 0) zero = false;  // new buffers start zero
      a[i] = omp_get_thread_num() + 1;
    }
    seen[static_cast<std::size_t>(omp_get_thread_num())] = a;
  }
  EXPECT_TRUE(zero);
  std::set<int*> distinct(seen.begin(), seen.end());
  distinct.erase(nullptr);
  EXPECT_EQ(static_cast<std::ptrdiff_t>(distinct.size()),
            std::count_if(seen.begin(), seen.end(), [](int* p) { return p != nullptr; }));
  int* a = s.get<A, int>(100);  // the thread 0 buffer keeps its values, and grows keeping them
  EXPECT_EQ(a[5], 1);
  int* bigger = s.get<A, int>(100000);
  EXPECT_EQ(bigger[5], 1);
  EXPECT_EQ(bigger[99999], 0);
  double* b = s.get<B, double>(10);  // another tag: its own memory
  EXPECT_NE(static_cast<void*>(b), static_cast<void*>(bigger));
  EXPECT_EQ(b[0], 0.0);
  float* f = s.get<A, float>(10);  // the same tag with another type: its own memory too
  EXPECT_NE(static_cast<void*>(f), static_cast<void*>(bigger));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(f) % 64, 0u);
}
