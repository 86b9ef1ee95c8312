// One velocity field of the background grid: the nodes, the particles that map to it and their
// bins. A run has one field, or one per body (or per material) for multi-velocity-field contact
// (Bardenhagen et al. 2000): every field is its own sparse grid over the same geometry, so a field
// stores only the blocks its own particles reach.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "materia/grid/grid.hpp"
#include "materia/grid/particle_blocks.hpp"

namespace materia::grid {

template <int D>
struct VelocityField {
  explicit VelocityField(const GridGeometry<D>& g) : grid(g) {}

  Grid<D> grid;
  ParticleBlocks<D> blocks;        ///< this field's particles binned by block
  std::size_t begin = 0, end = 0;  ///< particles begin .. end - 1 map to this field (contiguous)
  int rigid = -1;                  ///< index of the rigid body that owns the field, or -1 (deformable)
  std::vector<int> bodies;         ///< the bodies whose particles map to this field
  std::string name;                ///< the body's (or material's) name, for contact.csv

  bool is_rigid() const { return rigid >= 0; }
  std::size_t particles() const { return end - begin; }
};

/// Bin each field's particles by block (every step), by the cell floor(x / h - shift).
template <int D, class A>
void bin_fields(std::vector<VelocityField<D>>& fields, const std::vector<Vec<D>, A>& x, Real shift = 0) {
  for (auto& f : fields) bin_particles(f.grid.geometry, x, f.blocks, f.begin, f.end, shift);
}

/// True when every field's particles are already in block order.
template <int D>
bool fields_in_block_order(const std::vector<VelocityField<D>>& fields) {
  for (const auto& f : fields)
    for (std::size_t j = 0; j < f.blocks.order.size(); ++j)
      if (f.blocks.order[j] != f.begin + j) return false;
  return true;
}

/// The permutation that puts every field's particles in block order (fields stay contiguous).
template <int D>
void block_order(const std::vector<VelocityField<D>>& fields, std::vector<std::uint32_t>& order) {
  order.clear();
  for (const auto& f : fields) order.insert(order.end(), f.blocks.order.begin(), f.blocks.order.end());
}

}  // namespace materia::grid
