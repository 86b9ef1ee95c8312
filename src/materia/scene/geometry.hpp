// Body geometry of a scene: primitives and boolean combinations, tested point by point at seeding.
#pragma once
#include <string>
#include <vector>

#include "materia/core/types.hpp"

namespace materia::scene {

/// A geometry tree. Coordinates have one component per dimension (m).
struct Geometry {
  enum class Kind { box, sphere, cylinder, unite, difference, intersection, file };
  Kind kind = Kind::box;
  std::vector<Real> min, max;      ///< box corners
  std::vector<Real> center;        ///< sphere / cylinder centre
  Real radius = 0;                 ///< sphere / cylinder radius
  std::vector<Real> axis;          ///< cylinder axis (3D; normalised at load)
  Real length = 0;                 ///< cylinder length along the axis, centred on `center`
  std::vector<Geometry> children;  ///< operands of union / difference / intersection
  /// file: particles listed in a CSV (columns x, y[, z], volume), read at load.
  std::string file;
  std::vector<std::vector<Real>> points;  ///< file: positions
  std::vector<Real> volumes;              ///< file: volumes (m^dim)

  /// True if point x (dim components) is inside (closed primitives).
  bool contains(const Real* x, int dim) const;
  /// Axis-aligned bounding box; false if unbounded (difference keeps its first operand's box).
  void bounds(int dim, std::vector<Real>& lo, std::vector<Real>& hi) const;
};

}  // namespace materia::scene
