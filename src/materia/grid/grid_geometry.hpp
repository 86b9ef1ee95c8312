// Geometry of the uniform background grid: origin, cell size, cell counts and ghost node layers.
#pragma once
#include <array>
#include <cmath>

#include "materia/core/vec.hpp"

namespace materia::grid {

/// Ghost node layers outside each face: they give B-spline, GIMP and CPDI stencils full support
/// next to the boundary; boundary conditions set them by reflection (see boundary/walls.hpp).
inline constexpr int ghost_layers = 2;

/// Uniform grid over [origin, origin + cells * cell_size] (m) with ghost layers outside.
template <int D>
struct GridGeometry {
  Vec<D> origin;               ///< m, position of node 0 in every direction
  Real cell_size = 0;          ///< m, h
  std::array<int, D> cells{};  ///< cells per direction (nodes 0..cells are inside the domain)

  /// Nodes per direction including ghost layers.
  int nodes(int a) const { return cells[static_cast<std::size_t>(a)] + 1 + 2 * ghost_layers; }
  Index node_count() const {
    Index n = 1;
    for (int a = 0; a < D; ++a) n *= nodes(a);
    return n;
  }
  /// Storage index of node (i_0, ..., i_{D-1}), where i_a may be negative (ghost) down to -ghost_layers.
  Index node_index(const std::array<int, D>& i) const {
    Index k = 0;
    for (int a = 0; a < D; ++a) k = k * nodes(a) + (i[static_cast<std::size_t>(a)] + ghost_layers);
    return k;
  }
  /// Grid index triple of a storage index.
  std::array<int, D> node_ijk(Index k) const {
    std::array<int, D> i{};
    for (int a = D - 1; a >= 0; --a) {
      i[static_cast<std::size_t>(a)] = static_cast<int>(k % nodes(a)) - ghost_layers;
      k /= nodes(a);
    }
    return i;
  }
  /// Position of node i (m).
  Vec<D> node_position(const std::array<int, D>& i) const {
    Vec<D> x;
    for (int a = 0; a < D; ++a) x[a] = origin[a] + cell_size * i[static_cast<std::size_t>(a)];
    return x;
  }
  /// Upper corner of the domain (m).
  Vec<D> upper() const {
    Vec<D> x;
    for (int a = 0; a < D; ++a) x[a] = origin[a] + cell_size * cells[static_cast<std::size_t>(a)];
    return x;
  }
  /// True if x lies inside the closed domain [origin, upper].
  bool contains(const Vec<D>& x) const {
    const Vec<D> u = upper();
    for (int a = 0; a < D; ++a)
      if (!(x[a] >= origin[a] && x[a] <= u[a])) return false;
    return true;
  }
};

}  // namespace materia::grid
