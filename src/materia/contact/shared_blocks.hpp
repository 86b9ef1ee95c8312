// The grid blocks where velocity fields meet: stored by two or more fields, with each field's slot.
#pragma once
#include <cstdint>
#include <vector>

#include "materia/grid/velocity_field.hpp"

namespace materia::contact {

/// The nodes where fields meet: blocks stored by two or more fields, with each field's slot.
template <int D>
struct SharedBlocks {
  std::vector<grid::BlockKey> keys;
  std::vector<std::int32_t> slots;  ///< keys.size() x fields, no_slot where a field lacks the block
};

template <int D>
SharedBlocks<D> shared_blocks(const std::vector<grid::VelocityField<D>>& fields) {
  SharedBlocks<D> s;
  const std::size_t nf = fields.size();
  for (std::size_t a = 0; a < nf; ++a)
    for (grid::BlockKey key : fields[a].grid.active) {
      bool earlier = false;  // counted at the first field that stores it
      for (std::size_t b = 0; b < a && !earlier; ++b) earlier = fields[b].grid.slot(key) != grid::Grid<D>::no_slot;
      if (earlier) continue;
      int count = 0;
      for (std::size_t b = 0; b < nf; ++b) count += fields[b].grid.slot(key) != grid::Grid<D>::no_slot;
      if (count < 2) continue;
      s.keys.push_back(key);
      for (std::size_t b = 0; b < nf; ++b) s.slots.push_back(fields[b].grid.slot(key));
    }
  return s;
}

}  // namespace materia::contact
