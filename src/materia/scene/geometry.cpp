// Point-in-geometry tests and bounding boxes.
#include "materia/scene/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace materia::scene {

bool Geometry::contains(const Real* x, int dim) const {
  switch (kind) {
    case Kind::box:
      for (int a = 0; a < dim; ++a)
        if (x[a] < min[a] || x[a] > max[a]) return false;
      return true;
    case Kind::sphere: {
      Real r2 = 0;
      for (int a = 0; a < dim; ++a) r2 += (x[a] - center[a]) * (x[a] - center[a]);
      return r2 <= radius * radius;
    }
    case Kind::cylinder: {
      if (dim < 3) {  // a disk in 2D
        Real r2 = 0;
        for (int a = 0; a < dim; ++a) r2 += (x[a] - center[a]) * (x[a] - center[a]);
        return r2 <= radius * radius;
      }
      Real d[3], along = 0;
      for (int a = 0; a < 3; ++a) {
        d[a] = x[a] - center[a];
        along += d[a] * axis[a];
      }
      if (std::abs(along) > length / 2) return false;
      Real r2 = 0;
      for (int a = 0; a < 3; ++a) r2 += (d[a] - along * axis[a]) * (d[a] - along * axis[a]);
      return r2 <= radius * radius;
    }
    case Kind::unite:
      return std::any_of(children.begin(), children.end(), [&](const Geometry& g) { return g.contains(x, dim); });
    case Kind::intersection:
      return std::all_of(children.begin(), children.end(), [&](const Geometry& g) { return g.contains(x, dim); });
    case Kind::difference: return children[0].contains(x, dim) && !children[1].contains(x, dim);
    case Kind::file: return false;
  }
  return false;
}

void Geometry::bounds(int dim, std::vector<Real>& lo, std::vector<Real>& hi) const {
  lo.assign(static_cast<std::size_t>(dim), 0);
  hi.assign(static_cast<std::size_t>(dim), 0);
  switch (kind) {
    case Kind::box:
      lo = min;
      hi = max;
      return;
    case Kind::sphere:
    case Kind::cylinder: {
      // A cylinder's box is the box of the sphere through its rim (loose but safe).
      const Real r = kind == Kind::sphere ? radius : std::sqrt(radius * radius + length * length / 4);
      for (int a = 0; a < dim; ++a) {
        lo[static_cast<std::size_t>(a)] = center[static_cast<std::size_t>(a)] - r;
        hi[static_cast<std::size_t>(a)] = center[static_cast<std::size_t>(a)] + r;
      }
      return;
    }
    case Kind::unite:
    case Kind::intersection: {
      std::vector<Real> l, h;
      for (std::size_t c = 0; c < children.size(); ++c) {
        children[c].bounds(dim, l, h);
        for (std::size_t a = 0; a < static_cast<std::size_t>(dim); ++a) {
          const bool first = c == 0;
          if (kind == Kind::unite) {
            lo[a] = first ? l[a] : std::min(lo[a], l[a]);
            hi[a] = first ? h[a] : std::max(hi[a], h[a]);
          } else {
            lo[a] = first ? l[a] : std::max(lo[a], l[a]);
            hi[a] = first ? h[a] : std::min(hi[a], h[a]);
          }
        }
      }
      return;
    }
    case Kind::difference: children[0].bounds(dim, lo, hi); return;
    case Kind::file:
      for (std::size_t i = 0; i < points.size(); ++i)
        for (std::size_t a = 0; a < static_cast<std::size_t>(dim); ++a) {
          lo[a] = i == 0 ? points[i][a] : std::min(lo[a], points[i][a]);
          hi[a] = i == 0 ? points[i][a] : std::max(hi[a], points[i][a]);
        }
      return;
  }
}

}  // namespace materia::scene
