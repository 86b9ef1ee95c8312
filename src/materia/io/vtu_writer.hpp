// Particle fields as a VTK XML unstructured grid (.vtu, inline binary), one VTK_VERTEX per particle.
#pragma once
#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "materia/io/files.hpp"
#include "materia/particles/particle_set.hpp"

namespace materia::io {

namespace detail {
template <class T>
const char* vtk_type();
template <>
inline const char* vtk_type<double>() {
  return "Float64";
}
template <>
inline const char* vtk_type<float>() {
  return "Float32";
}
template <>
inline const char* vtk_type<std::int64_t>() {
  return "Int64";
}
template <>
inline const char* vtk_type<std::int32_t>() {
  return "Int32";
}
template <>
inline const char* vtk_type<std::uint8_t>() {
  return "UInt8";
}

template <class T>
void data_array(std::ostringstream& s, const char* name, int components, const std::vector<T>& v) {
  s << "        <DataArray type=\"" << vtk_type<T>() << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
    << "\" format=\"binary\">\n          " << vtk_binary(v) << "\n        </DataArray>\n";
}

/// A D-vector field padded to 3 components.
template <int D>
std::vector<double> vec3(const std::vector<Vec<D>>& f) {
  std::vector<double> out(3 * f.size(), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i)
    for (int a = 0; a < D; ++a) out[3 * i + static_cast<std::size_t>(a)] = f[i][a];
  return out;
}

/// A D x D tensor field padded to 9 components (row-major 3 x 3).
template <int D>
std::vector<double> mat9(const std::vector<Mat<D>>& f, double pad_diagonal) {
  std::vector<double> out(9 * f.size(), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    for (int a = D; a < 3; ++a) out[9 * i + static_cast<std::size_t>(4 * a)] = pad_diagonal;
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) out[9 * i + static_cast<std::size_t>(3 * a + b)] = f[i](a, b);
  }
  return out;
}
}  // namespace detail

/// The .vtu document of the particles, with the fields named in `fields` (docs/output.md).
/// In 2D the out-of-plane components of stress are 0 and F_zz = 1 (plane strain).
/// Particles are written in id order: the solver reorders its arrays by grid block
/// (solver::sort_particles), and a file's point k is then still the same particle in every frame.
template <int D>
std::string particles_vtu(const particles::ParticleSet<D>& p, const std::set<std::string>& fields) {
  const std::size_t n = p.size();
  std::vector<std::size_t> perm;  // perm[k]: the index of the k-th particle by id (empty: identity)
  if (!std::is_sorted(p.id.begin(), p.id.end())) {
    perm.resize(n);
    for (std::size_t k = 0; k < n; ++k) perm[k] = k;
    std::sort(perm.begin(), perm.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  }
  // A field in id order (a copy only when the arrays are not in id order).
  auto by_id = [&](const auto& v) {
    std::vector<typename std::remove_cvref_t<decltype(v)>::value_type> out;
    if (perm.empty()) return decltype(out)(v.begin(), v.end());
    out.resize(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = v[perm[k]];
    return out;
  };
  auto at = [&](std::size_t k) { return perm.empty() ? k : perm[k]; };
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\""
    << n << "\" NumberOfCells=\"" << n << "\">\n      <Points>\n";
  detail::data_array(s, "position", 3, detail::vec3<D>(by_id(p.position)));
  s << "      </Points>\n      <Cells>\n";
  std::vector<std::int64_t> conn(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    conn[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  detail::data_array(s, "connectivity", 1, conn);
  detail::data_array(s, "offsets", 1, offsets);
  detail::data_array(s, "types", 1, std::vector<std::uint8_t>(n, 1));  // VTK_VERTEX
  s << "      </Cells>\n      <PointData>\n";
  auto want = [&](const char* f) { return fields.count(f) > 0; };
  if (want("id")) detail::data_array(s, "id", 1, by_id(p.id));
  if (want("body")) detail::data_array(s, "body", 1, by_id(p.body));
  if (want("material")) detail::data_array(s, "material", 1, by_id(p.material));
  if (want("mass")) detail::data_array(s, "mass", 1, by_id(p.mass));
  if (want("velocity")) detail::data_array(s, "velocity", 3, detail::vec3<D>(by_id(p.velocity)));
  if (want("displacement")) {
    std::vector<Vec<D>> u(n);
    for (std::size_t k = 0; k < n; ++k) u[k] = p.position[at(k)] - p.position0[at(k)];
    detail::data_array(s, "displacement", 3, detail::vec3<D>(u));
  }
  if (want("stress")) detail::data_array(s, "stress", 9, detail::mat9<D>(by_id(p.stress), 0.0));
  if (want("deformation_gradient"))
    detail::data_array(s, "deformation_gradient", 9, detail::mat9<D>(by_id(p.deformation), 1.0));
  std::vector<double> scalar(n);
  if (want("J")) {
    for (std::size_t k = 0; k < n; ++k) scalar[k] = det(p.deformation[at(k)]);
    detail::data_array(s, "J", 1, scalar);
  }
  if (want("volume")) {
    for (std::size_t k = 0; k < n; ++k) scalar[k] = p.volume(at(k));
    detail::data_array(s, "volume", 1, scalar);
  }
  if (want("pressure")) {
    for (std::size_t k = 0; k < n; ++k) scalar[k] = -trace(p.stress[at(k)]) / D;
    detail::data_array(s, "pressure", 1, scalar);
  }
  if (want("strain_energy_density")) {
    for (std::size_t k = 0; k < n; ++k) scalar[k] = p.strain_energy[at(k)] / p.volume0[at(k)];
    detail::data_array(s, "strain_energy_density", 1, scalar);
  }
  // The models' history (particles::Column), by name.
  for (const auto& c : p.columns) {
    if (!want(c.name.c_str())) continue;
    const auto k = static_cast<std::size_t>(c.components);
    std::vector<double> v(n * k);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t a = 0; a < k; ++a) v[j * k + a] = c.values[at(j) * k + a];
    detail::data_array(s, c.name.c_str(), c.components, v);
  }
  s << "      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return s.str();
}

/// About how many bytes one particles_vtu file of `p` takes (the base64 of each array as written,
/// 4 characters per 3 bytes, and the XML around it), for `materia check`'s disk estimate. Held to
/// the writer's output by tests/unit/io_test.cpp (within 1 %).
template <int D>
double vtu_bytes(const particles::ParticleSet<D>& p, const std::set<std::string>& fields) {
  const double n = static_cast<double>(p.size());
  double bytes = 600;  // the document's XML
  auto array = [&](double bytes_per_particle) { bytes += 120 + 4.0 / 3.0 * (8 + n * bytes_per_particle); };
  array(3 * 8);                  // position
  array(8), array(8), array(1);  // connectivity, offsets, types
  const std::pair<const char*, double> fixed[] = {
      {"id", 8},        {"body", 4},          {"material", 4}, {"mass", 8},
      {"velocity", 24}, {"displacement", 24}, {"stress", 72},  {"deformation_gradient", 72},
      {"J", 8},         {"volume", 8},        {"pressure", 8}, {"strain_energy_density", 8}};
  for (const auto& [name, b] : fixed)
    if (fields.count(name)) array(b);
  for (const auto& c : p.columns)
    if (fields.count(c.name)) array(8.0 * c.components);
  return bytes;
}

}  // namespace materia::io
