// Memory estimate from the scene.
#include "materia/app/memory.hpp"

#include <unistd.h>

#include <cmath>
#include <sstream>

#include "materia/core/error.hpp"
#include "materia/grid/grid.hpp"
#include "materia/particles/particle_set.hpp"
#include "materia/scene/material_catalog.hpp"
#include "materia/scene/obstacle_lattice.hpp"
#include "materia/scene/scene.hpp"

namespace materia::app {

MemoryEstimate estimate_memory(const scene::Scene& s) {
  const int D = s.dimension;
  MemoryEstimate m;
  const auto cells = s.cells();
  double nodes = 1;
  for (int a = 0; a < D; ++a) nodes *= cells[static_cast<std::size_t>(a)] + 1.0 + 2 * grid::ghost_layers;
  std::size_t node_reals = 0;  // the models' node columns (materials::NodeField)
  for (const auto& f : scene::node_fields_of(s.materials)) node_reals += static_cast<std::size_t>(f.components);
  const double block_bytes = D == 1   ? grid::Grid<1>::bytes_per_block(node_reals)
                             : D == 2 ? grid::Grid<2>::bytes_per_block(node_reals)
                                      : grid::Grid<3>::bytes_per_block(node_reals);
  double history_bytes = 0;  // the models' state columns (materials/model.hpp)
  for (const auto& f : scene::state_fields_of(s.materials)) history_bytes += f.components * double(sizeof(Real));
  const double particle_bytes = (D == 1   ? particles::ParticleSet<1>::bytes_per_particle()
                                 : D == 2 ? particles::ParticleSet<2>::bytes_per_particle()
                                          : particles::ParticleSet<3>::bytes_per_particle()) +
                                history_bytes + 400.0;  // one output frame: ~40 numbers, base64 encoded
  // The grid is sparse: blocks of 8^D nodes where particles are, with their key -> slot table
  // (grid/grid.hpp); nothing is sized by the domain. The blocks are estimated from each body's
  // bounding box at the start, one block of margin each way.
  double domain_blocks = 1;
  for (int a = 0; a < D; ++a)
    domain_blocks *= std::ceil((cells[static_cast<std::size_t>(a)] + 1.0 + 2 * grid::ghost_layers) / 8);
  double count = 0, body_blocks = 0;
  for (const auto& b : s.bodies) {
    std::vector<Real> lo, hi;
    if (b.geometry.kind == scene::Geometry::Kind::file) {
      count += static_cast<double>(b.geometry.points.size());
      lo.assign(static_cast<std::size_t>(D), 1e300);
      hi.assign(static_cast<std::size_t>(D), -1e300);
      for (const auto& pt : b.geometry.points)
        for (int a = 0; a < D; ++a) {
          lo[static_cast<std::size_t>(a)] = std::min(lo[static_cast<std::size_t>(a)], pt[static_cast<std::size_t>(a)]);
          hi[static_cast<std::size_t>(a)] = std::max(hi[static_cast<std::size_t>(a)], pt[static_cast<std::size_t>(a)]);
        }
    } else {
      b.geometry.bounds(D, lo, hi);
    }
    double n = 1, blocks = 1;
    for (int a = 0; a < D; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const double l = std::max(lo[ua], s.origin[ua]), h = std::min(hi[ua], s.origin[ua] + s.size[ua]);
      const double c = std::max(0.0, std::ceil((h - l) / s.cell_size) + 1);
      if (b.geometry.kind != scene::Geometry::Kind::file) n *= c * b.particles_per_cell;
      blocks *= std::ceil(c / 8) + 2;
    }
    if (b.geometry.kind != scene::Geometry::Kind::file) count += n;
    body_blocks += blocks;
  }
  m.grid = std::min(body_blocks, domain_blocks) * block_bytes;
  if (s.output.grid) m.grid += nodes * 7 * 8 * 3;  // the dense grid image of each frame, while it is written
  m.particles = count * particle_bytes;
  if (D == 3) {
    Vec<3> lo, hi;
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      lo[a] = s.origin[ua];
      hi[a] = s.origin[ua] + s.cell_size * cells[ua];
    }
    for (const auto& ob : s.obstacles)
      m.obstacles += static_cast<double>(scene::obstacle_lattice(ob, lo, hi, s.cell_size).points()) * sizeof(float) +
                     static_cast<double>(ob.triangles.size() * sizeof(boundary::Triangle));
  }
  return m;
}

void check_memory(const scene::Scene& s) {
  const MemoryEstimate m = estimate_memory(s);
  const double physical = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (m.total() > 0.8 * physical) {
    std::ostringstream msg;
    msg.precision(3);
    msg << s.path << ": [grid] the scene needs about " << m.total() / 1073741824.0 << " GiB (grid "
        << m.grid / 1073741824.0 << " GiB, particles " << m.particles / 1073741824.0 << " GiB";
    if (m.obstacles > 0) msg << ", obstacle distance fields " << m.obstacles / 1073741824.0 << " GiB";
    msg << ") but this machine has " << physical / 1073741824.0
        << " GiB: use a larger cell_size, a smaller grid size or fewer particles_per_cell";
    throw InputError(msg.str());
  }
}

}  // namespace materia::app
