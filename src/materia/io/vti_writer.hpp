// Grid node fields (inside the domain, ghosts left out) as a VTK XML image (.vti, inline binary).
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "materia/grid/grid.hpp"
#include "materia/io/files.hpp"

namespace materia::io {

/// Node mass (kg), velocity after the last grid update (m/s) and force (N) on nodes 0..cells, as a
/// dense image: nodes of blocks the sparse grid did not store are written as empty (zero).
template <int D>
std::string grid_vti(const grid::Grid<D>& g) {
  const auto& geo = g.geometry;
  std::array<int, 3> n{1, 1, 1};
  for (int a = 0; a < D; ++a) n[static_cast<std::size_t>(a)] = geo.cells[static_cast<std::size_t>(a)] + 1;
  std::vector<double> mass, vel, force;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {  // VTK order: x fastest
        std::array<int, D> ijk{};
        const int idx[3] = {i, j, k};
        for (int a = 0; a < D; ++a) ijk[static_cast<std::size_t>(a)] = idx[a];
        const Index q = g.node_index(ijk);  // -1 where no particle reached: an empty node
        const auto k = static_cast<std::size_t>(q);
        mass.push_back(q < 0 ? 0.0 : g.mass[k]);
        for (int a = 0; a < 3; ++a) {
          vel.push_back(q >= 0 && a < D ? g.velocity_new[k][a] : 0.0);
          force.push_back(q >= 0 && a < D ? g.force[k][a] : 0.0);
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
  s << "      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
  return s.str();
}

}  // namespace materia::io
