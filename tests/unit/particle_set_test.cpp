// The particle arrays' one list (ParticleSet::for_each_array): permute moves every array and every
// model column with the particles, and the memory count reads the same list.
#include <gtest/gtest.h>

#include <vector>

#include "materia/particles/particle_set.hpp"

using namespace materia;

TEST(ParticleSet, PermuteMovesEveryArrayAndColumnWithItsParticle) {
  particles::ParticleSet<2> p;
  const std::size_t n = 5;
  p.add_column("plastic_strain", 1);
  p.add_column("back_stress", 3);
  for (std::size_t i = 0; i < n; ++i) p.add(static_cast<Index>(i), 0, 0, 1.0, 1.0, {}, {}, Mat<2>{});
  for (std::size_t i = 0; i < n; ++i) p.body_force.push_back(Vec<2>{});
  // Every array: particle i's bytes all set to i + 1 (optional arrays too).
  p.for_each_array([&](const char*, auto& v, auto) {
    using T = typename std::remove_reference_t<decltype(v)>::value_type;
    ASSERT_EQ(v.size(), n);
    for (std::size_t i = 0; i < n; ++i) std::memset(static_cast<void*>(&v[i]), static_cast<int>(i + 1), sizeof(T));
  });
  for (auto& c : p.columns)
    for (std::size_t i = 0; i < n * static_cast<std::size_t>(c.components); ++i)
      c.values[i] = static_cast<Real>(i / static_cast<std::size_t>(c.components) + 1);
  const std::vector<std::uint32_t> order = {3, 0, 4, 1, 2};
  std::vector<std::byte> scratch;
  p.permute(order, scratch);
  int arrays = 0;
  p.for_each_array([&](const char* name, auto& v, auto) {
    ++arrays;
    for (std::size_t j = 0; j < n; ++j)
      EXPECT_EQ(reinterpret_cast<const unsigned char*>(&v[j])[0], order[j] + 1) << name << " of particle " << j;
  });
  EXPECT_EQ(arrays, 16);
  for (const auto& c : p.columns)
    for (std::size_t j = 0; j < n; ++j)
      for (int q = 0; q < c.components; ++q)
        EXPECT_EQ(c.values[j * static_cast<std::size_t>(c.components) + static_cast<std::size_t>(q)], order[j] + 1)
            << c.name;
  EXPECT_EQ(p.column_bytes(), 4 * sizeof(Real));
  EXPECT_EQ(particles::ParticleSet<2>::bytes_per_particle(),
            sizeof(Index) + 2 * sizeof(std::int32_t) + 4 * sizeof(Real) + 3 * sizeof(Vec<2>) + 3 * sizeof(Mat<2>));
}
