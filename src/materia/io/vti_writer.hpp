// Grid node fields (inside the domain, ghosts left out) as a VTK XML image (.vti, inline binary).
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "materia/grid/grid.hpp"
#include "materia/io/files.hpp"

namespace materia::io {

/// Node mass (kg), velocity after the last grid update (m/s) and force (N) on nodes 0..cells, as a
/// dense image: nodes of blocks the sparse grid did not store are written as empty (zero). With
/// several velocity fields (contact) the image holds their sums: total mass, centre-of-mass
/// velocity sum m_k v_k / sum m_k, total internal force. The models' node fields (Grid::columns)
/// follow by name, summed over the velocity fields.
template <int D>
std::string grid_vti(const std::vector<const grid::Grid<D>*>& grids) {
  const auto& geo = grids.front()->geometry;
  std::array<int, 3> n{1, 1, 1};
  for (int a = 0; a < D; ++a) n[static_cast<std::size_t>(a)] = geo.cells[static_cast<std::size_t>(a)] + 1;
  std::vector<double> mass, vel, force;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {  // VTK order: x fastest
        std::array<int, D> ijk{};
        const int idx[3] = {i, j, k};
        for (int a = 0; a < D; ++a) ijk[static_cast<std::size_t>(a)] = idx[a];
        double m = 0, mv[3] = {0, 0, 0}, f[3] = {0, 0, 0}, v1[3] = {0, 0, 0};
        for (const auto* g : grids) {
          const Index q = g->node_index(ijk);  // -1 where no particle reached: an empty node
          if (q < 0) continue;
          const auto k = static_cast<std::size_t>(q);
          m += g->mass[k];
          for (int a = 0; a < D; ++a) {
            v1[a] = g->velocity_new[k][a];
            mv[a] += g->mass[k] * g->velocity_new[k][a];
            f[a] += g->force[k][a];
          }
        }
        mass.push_back(m);
        for (int a = 0; a < 3; ++a) {
          vel.push_back(grids.size() == 1 ? v1[a] : (m > 0 ? mv[a] / m : 0.0));
          force.push_back(f[a]);
        }
      }
  std::ostringstream s;
  s.precision(17);
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n  <ImageData WholeExtent=\"0 "
    << n[0] - 1 << " 0 " << n[1] - 1 << " 0 " << n[2] - 1 << "\" Origin=\"";
  for (int a = 0; a < 3; ++a) s << (a ? " " : "") << (a < D ? geo.origin[a] : 0.0);
  s << "\" Spacing=\"" << geo.cell_size << " " << geo.cell_size << " " << geo.cell_size << "\">\n    <Piece Extent=\"0 "
    << n[0] - 1 << " 0 " << n[1] - 1 << " 0 " << n[2] - 1 << "\">\n      <PointData>\n";
  auto arr = [&](const char* name, int comp, const std::vector<double>& v) {
    s << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"" << comp
      << "\" format=\"binary\">\n          " << vtk_binary(v) << "\n        </DataArray>\n";
  };
  arr("mass", 1, mass);
  arr("velocity", 3, vel);
  arr("internal_force", 3, force);
  for (const grid::NodeColumn& c : grids.front()->columns) {
    std::vector<double> v;
    v.reserve(static_cast<std::size_t>(n[0] * n[1] * n[2] * c.components));
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          std::array<int, D> ijk{};
          const int idx[3] = {i, j, k};
          for (int a = 0; a < D; ++a) ijk[static_cast<std::size_t>(a)] = idx[a];
          for (int q = 0; q < c.components; ++q) {
            double sum = 0;
            for (const auto* g : grids) {
              const Index node = g->node_index(ijk);
              const grid::NodeColumn* gc = g->column(c.name);
              if (node >= 0 && gc) sum += gc->values[static_cast<std::size_t>(node * c.components + q)];
            }
            v.push_back(sum);
          }
        }
    arr(c.name.c_str(), c.components, v);
  }
  s << "      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
  return s.str();
}

/// The image of one grid.
template <int D>
std::string grid_vti(const grid::Grid<D>& g) {
  return grid_vti<D>(std::vector<const grid::Grid<D>*>{&g});
}

}  // namespace materia::io
