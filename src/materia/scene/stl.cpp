// STL reader: binary (80-byte header, uint32 count, 50 bytes per facet) or ASCII ("solid ...
// facet normal ... outer loop vertex x y z ... endloop endfacet ... endsolid").
#include "materia/scene/stl.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "materia/core/error.hpp"

namespace materia::scene {

namespace {

std::vector<boundary::Triangle> read_binary(const std::string& path, const std::string& data) {
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  std::vector<boundary::Triangle> t(n);
  for (std::uint32_t f = 0; f < n; ++f) {
    const char* rec = data.data() + 84 + 50 * static_cast<std::size_t>(f) + 12;  // skip the normal
    for (int v = 0; v < 3; ++v)
      for (int a = 0; a < 3; ++a) {
        float x = 0;
        std::memcpy(&x, rec + 4 * (3 * v + a), 4);
        if (!std::isfinite(x)) throw InputError(path + ": facet " + std::to_string(f + 1) + " has a non-finite vertex");
        t[f][static_cast<std::size_t>(v)][a] = x;
      }
  }
  return t;
}

std::vector<boundary::Triangle> read_ascii(const std::string& path, const std::string& data) {
  std::istringstream in(data);
  std::vector<boundary::Triangle> t;
  std::string word;
  boundary::Triangle tri;
  int v = 0;
  while (in >> word) {
    if (word == "vertex") {
      if (v > 2) throw InputError(path + ": a facet has more than three vertices");
      for (int a = 0; a < 3; ++a) {
        double x = 0;
        if (!(in >> x) || !std::isfinite(x)) throw InputError(path + ": a vertex needs three finite numbers");
        tri[static_cast<std::size_t>(v)][a] = x;
      }
      ++v;
    } else if (word == "endfacet") {
      if (v != 3) throw InputError(path + ": a facet without three vertices");
      t.push_back(tri);
      v = 0;
    }
  }
  if (t.empty()) throw InputError(path + ": no facets found (not an ASCII or binary STL file?)");
  return t;
}

}  // namespace

std::vector<boundary::Triangle> read_stl(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such STL file");
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory, not an STL file");
  std::ifstream f(path, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (!f.good() && !f.eof()) throw InputError(path + ": cannot read the file");
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50 * static_cast<std::size_t>(n) && n > 0) return read_binary(path, data);
  }
  if (data.compare(0, 5, "solid") == 0) return read_ascii(path, data);
  throw InputError(path +
                   ": not an STL file (neither binary, whose size must be 84 + 50 x facets bytes, nor "
                   "ASCII starting with 'solid')");
}

}  // namespace materia::scene
