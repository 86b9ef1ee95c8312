// Output formats: base64 (RFC 4648 test vectors), VTK inline binary arrays, the particle .vtu
// document, atomic writes and the output directory's refusal to overwrite results.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "materia/core/error.hpp"
#include "materia/io/files.hpp"
#include "materia/io/output_directory.hpp"
#include "materia/io/vtu_writer.hpp"
#include "materia/scene/scene.hpp"
#include "test_files.hpp"

namespace {

namespace io = materia::io;
using materia::Mat;
using materia::Vec;

std::string b64(const std::string& s) {
  return io::base64(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

/// Decode base64 (test-side reference decoder; rejects bad characters and lengths).
std::vector<std::uint8_t> unbase64(const std::string& s) {
  static const std::string table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  if (s.size() % 4 != 0) throw std::runtime_error("base64 length not a multiple of 4");
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < s.size(); i += 4) {
    std::uint32_t v = 0;
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = s[i + static_cast<std::size_t>(k)];
      std::uint32_t d = 0;
      if (c == '=') {
        ++pad;
      } else {
        const auto p = table.find(c);
        if (p == std::string::npos || pad) throw std::runtime_error(std::string("bad base64 character ") + c);
        d = static_cast<std::uint32_t>(p);
      }
      v = (v << 6) | d;
    }
    out.push_back(static_cast<std::uint8_t>(v >> 16));
    if (pad < 2) out.push_back(static_cast<std::uint8_t>(v >> 8));
    if (pad < 1) out.push_back(static_cast<std::uint8_t>(v));
  }
  return out;
}

TEST(IoBase64, Rfc4648TestVectors) {
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foob"), "Zm9vYg==");
  EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
}

TEST(IoBase64, AllByteValuesRoundTrip) {
  std::vector<std::uint8_t> bytes(256 * 3 + 2);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>((i * 37 + 11) & 255);
  bytes[0] = 0xff;
  bytes[1] = 0x00;
  for (std::size_t n :
       {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(3), std::size_t(255), bytes.size()}) {
    const std::string enc = io::base64(bytes.data(), n);
    EXPECT_EQ(enc.size(), (n + 2) / 3 * 4);
    const auto dec = unbase64(enc);
    ASSERT_EQ(dec.size(), n);
    EXPECT_TRUE(std::equal(dec.begin(), dec.end(), bytes.begin()));
  }
  const std::uint8_t ff[3] = {0xff, 0xff, 0xff};
  EXPECT_EQ(io::base64(ff, 3), "////");
  EXPECT_EQ(io::base64(ff, 1), "/w==");
}

TEST(IoBase64, VtkBinaryHasUInt64ByteCountHeader) {
  const std::vector<double> v = {1.5, -2.0, 3.25};
  const auto dec = unbase64(io::vtk_binary(v));
  ASSERT_EQ(dec.size(), 8u + 24u);
  std::uint64_t n = 0;
  std::memcpy(&n, dec.data(), 8);
  EXPECT_EQ(n, 24u);
  double back[3];
  std::memcpy(back, dec.data() + 8, 24);
  EXPECT_EQ(back[0], 1.5);
  EXPECT_EQ(back[1], -2.0);
  EXPECT_EQ(back[2], 3.25);
  const auto empty = unbase64(io::vtk_binary(std::vector<double>{}));
  ASSERT_EQ(empty.size(), 8u);
  std::memcpy(&n, empty.data(), 8);
  EXPECT_EQ(n, 0u);
}

// ---- the .vtu document ---------------------------------------------------------------------

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  ///< character data directly inside (trimmed)
  std::vector<XmlElement> children;
};

/// A minimal XML parser for the writer's output: elements, attributes in double quotes, text;
/// the declaration is skipped. Throws on mismatched or unterminated tags.
class MiniXml {
 public:
  explicit MiniXml(const std::string& s) : s_(s) {}
  XmlElement parse() {
    skip_space();
    if (s_.compare(pos_, 5, "<?xml") == 0) {
      pos_ = s_.find("?>", pos_);
      if (pos_ == std::string::npos) throw std::runtime_error("unterminated declaration");
      pos_ += 2;
    }
    skip_space();
    XmlElement root = element();
    skip_space();
    if (pos_ != s_.size()) throw std::runtime_error("content after the root element");
    return root;
  }

 private:
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  std::string name() {
    const std::size_t b = pos_;
    while (pos_ < s_.size() &&
           (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_' || s_[pos_] == ':'))
      ++pos_;
    if (b == pos_) throw std::runtime_error("expected a name at " + std::to_string(pos_));
    return s_.substr(b, pos_ - b);
  }
  XmlElement element() {
    if (s_[pos_] != '<') throw std::runtime_error("expected '<' at " + std::to_string(pos_));
    ++pos_;
    XmlElement e;
    e.name = name();
    for (;;) {
      skip_space();
      if (pos_ >= s_.size()) throw std::runtime_error("unterminated tag " + e.name);
      if (s_.compare(pos_, 2, "/>") == 0) {
        pos_ += 2;
        return e;
      }
      if (s_[pos_] == '>') {
        ++pos_;
        break;
      }
      const std::string key = name();
      if (s_[pos_] != '=' || s_[pos_ + 1] != '"') throw std::runtime_error("bad attribute " + key);
      pos_ += 2;
      const std::size_t end = s_.find('"', pos_);
      if (end == std::string::npos) throw std::runtime_error("unterminated attribute " + key);
      e.attributes[key] = s_.substr(pos_, end - pos_);
      pos_ = end + 1;
    }
    for (;;) {
      const std::size_t lt = s_.find('<', pos_);
      if (lt == std::string::npos) throw std::runtime_error("unterminated element " + e.name);
      e.text += s_.substr(pos_, lt - pos_);
      pos_ = lt;
      if (s_.compare(pos_, 2, "</") == 0) {
        pos_ += 2;
        if (name() != e.name) throw std::runtime_error("mismatched closing tag for " + e.name);
        skip_space();
        if (s_[pos_] != '>') throw std::runtime_error("bad closing tag " + e.name);
        ++pos_;
        const auto b = e.text.find_first_not_of(" \n\r\t"), en = e.text.find_last_not_of(" \n\r\t");
        e.text = b == std::string::npos ? "" : e.text.substr(b, en - b + 1);
        return e;
      }
      e.children.push_back(element());
    }
  }
  const std::string& s_;
  std::size_t pos_ = 0;
};

const XmlElement* child(const XmlElement& e, const std::string& name) {
  for (const auto& c : e.children)
    if (c.name == name) return &c;
  return nullptr;
}

template <class T>
std::vector<T> decode_array(const XmlElement& da) {
  const auto bytes = unbase64(da.text);
  if (bytes.size() < 8) throw std::runtime_error("array shorter than its header");
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  if (n + 8 != bytes.size() || n % sizeof(T) != 0) throw std::runtime_error("array byte count disagrees with its data");
  std::vector<T> v(n / sizeof(T));
  if (n) std::memcpy(v.data(), bytes.data() + 8, n);
  return v;
}

materia::particles::ParticleSet<2> three_particles() {
  materia::particles::ParticleSet<2> p;
  for (int i = 0; i < 3; ++i) {
    Vec<2> x, v;
    x[0] = 0.1 * i;
    x[1] = 1.0 + i;
    v[0] = -i;
    v[1] = 2.0 * i;
    p.add(10 + i, i % 2, 0, 1.5, 0.25, x, v, 0.05 * Mat<2>::identity());
    p.stress.back()(0, 1) = p.stress.back()(1, 0) = 100.0 * i;
  }
  return p;
}

TEST(IoVtu, DocumentStructureAndArrays) {
  const auto p = three_particles();
  const std::set<std::string> fields = {"id", "velocity", "stress", "J", "body"};
  const std::string doc = io::particles_vtu(p, fields);
  XmlElement root;
  ASSERT_NO_THROW(root = MiniXml(doc).parse()) << doc.substr(0, 400);
  EXPECT_EQ(root.name, "VTKFile");
  EXPECT_EQ(root.attributes["type"], "UnstructuredGrid");
  EXPECT_EQ(root.attributes["byte_order"], "LittleEndian");
  EXPECT_EQ(root.attributes["header_type"], "UInt64");
  const XmlElement* ug = child(root, "UnstructuredGrid");
  ASSERT_NE(ug, nullptr);
  const XmlElement* piece = child(*ug, "Piece");
  ASSERT_NE(piece, nullptr);
  EXPECT_EQ(piece->attributes.at("NumberOfPoints"), "3");
  EXPECT_EQ(piece->attributes.at("NumberOfCells"), "3");

  const XmlElement* points = child(*piece, "Points");
  ASSERT_NE(points, nullptr);
  ASSERT_EQ(points->children.size(), 1u);
  EXPECT_EQ(points->children[0].attributes.at("NumberOfComponents"), "3");
  const auto pos = decode_array<double>(points->children[0]);
  ASSERT_EQ(pos.size(), 9u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(pos[3 * i + 0], 0.1 * i);
    EXPECT_EQ(pos[3 * i + 1], 1.0 + i);
    EXPECT_EQ(pos[3 * i + 2], 0.0);  // 2D padded with z = 0
  }

  const XmlElement* cells = child(*piece, "Cells");
  ASSERT_NE(cells, nullptr);
  std::map<std::string, const XmlElement*> cell_arrays;
  for (const auto& c : cells->children) cell_arrays[c.attributes.at("Name")] = &c;
  ASSERT_EQ(cell_arrays.size(), 3u);
  ASSERT_TRUE(cell_arrays.count("connectivity") && cell_arrays.count("offsets") && cell_arrays.count("types"));
  EXPECT_EQ(decode_array<std::int64_t>(*cell_arrays["offsets"]), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(decode_array<std::int64_t>(*cell_arrays["connectivity"]), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(decode_array<std::uint8_t>(*cell_arrays["types"]), (std::vector<std::uint8_t>{1, 1, 1}));

  const XmlElement* pd = child(*piece, "PointData");
  ASSERT_NE(pd, nullptr);
  std::map<std::string, const XmlElement*> arrays;
  for (const auto& c : pd->children) {
    EXPECT_EQ(c.name, "DataArray");
    EXPECT_EQ(c.attributes.at("format"), "binary");
    arrays[c.attributes.at("Name")] = &c;
  }
  std::set<std::string> names;
  for (const auto& [n, e] : arrays) names.insert(n);
  EXPECT_EQ(names, fields);  // exactly the requested fields
  EXPECT_EQ(arrays["id"]->attributes.at("type"), "Int64");
  EXPECT_EQ(decode_array<std::int64_t>(*arrays["id"]), (std::vector<std::int64_t>{10, 11, 12}));
  EXPECT_EQ(arrays["velocity"]->attributes.at("NumberOfComponents"), "3");
  const auto vel = decode_array<double>(*arrays["velocity"]);
  ASSERT_EQ(vel.size(), 9u);
  EXPECT_EQ(vel[3 * 2 + 0], -2.0);
  EXPECT_EQ(vel[3 * 2 + 1], 4.0);
  EXPECT_EQ(arrays["stress"]->attributes.at("NumberOfComponents"), "9");
  const auto st = decode_array<double>(*arrays["stress"]);
  ASSERT_EQ(st.size(), 27u);
  EXPECT_EQ(st[9 * 2 + 1], 200.0);
  EXPECT_EQ(st[9 * 2 + 3], 200.0);
  EXPECT_EQ(decode_array<double>(*arrays["J"]), (std::vector<double>{1.0, 1.0, 1.0}));
  EXPECT_EQ(decode_array<std::int32_t>(*arrays["body"]), (std::vector<std::int32_t>{0, 1, 0}));
}

TEST(IoVtu, EveryFieldNameAndEmptySet) {
  const auto p = three_particles();
  const auto& all = materia::scene::particle_field_names();
  const std::string doc = io::particles_vtu(p, std::set<std::string>(all.begin(), all.end()));
  const XmlElement root = MiniXml(doc).parse();
  const XmlElement& pd = *child(*child(*child(root, "UnstructuredGrid"), "Piece"), "PointData");
  std::set<std::string> names;
  for (const auto& c : pd.children) {
    names.insert(c.attributes.at("Name"));
    const auto v = decode_array<std::uint8_t>(c);  // every array's header agrees with its data
    EXPECT_GT(v.size(), 0u);
  }
  EXPECT_EQ(names, std::set<std::string>(all.begin(), all.end()));
  // No particles: still a valid document.
  const XmlElement empty = MiniXml(io::particles_vtu(materia::particles::ParticleSet<3>{}, {"id"})).parse();
  EXPECT_EQ(child(*child(empty, "UnstructuredGrid"), "Piece")->attributes.at("NumberOfPoints"), "0");
}

TEST(IoVtu, SizeEstimateMatchesTheWriter) {
  // materia check's disk estimate (io::vtu_bytes) against the document the writer makes, for every
  // field and for a few, at 3 and 3000 particles.
  const auto& all = materia::scene::particle_field_names();
  const std::set<std::string> every(all.begin(), all.end()), some{"velocity", "J"};
  materia::particles::ParticleSet<3> big;
  for (int i = 0; i < 3000; ++i) {
    Vec<3> x, v;
    x[0] = 0.1 * i;
    v[0] = 1.0;
    big.add(i, 0, 0, 1.0, 1.0, x, v, 0.05 * Mat<3>::identity());
  }
  for (const auto* f : {&every, &some}) {
    const double actual = static_cast<double>(io::particles_vtu(big, *f).size());
    EXPECT_NEAR(io::vtu_bytes(big, *f) / actual, 1.0, 0.01) << f->size() << " fields";
  }
  const auto small = three_particles();
  const double actual = static_cast<double>(io::particles_vtu(small, every).size());
  EXPECT_NEAR(io::vtu_bytes(small, every) / actual, 1.0, 0.25);  // XML dominates at 3 particles
}

// ---- files and the output directory -----------------------------------------------------------

TEST(IoFiles, WriteAtomicallyReplacesWholeFile) {
  materia::test::TempDir dir;
  const std::string path = (dir.path() / "a.txt").string();
  io::write_atomically(path, "first version, longer");
  io::write_atomically(path, "second");
  EXPECT_EQ(materia::test::read_file(path), "second");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_THROW(io::write_atomically((dir.path() / "missing_dir" / "b.txt").string(), "x"), materia::RunError);
}

TEST(IoOutputDirectory, RefusesNonEmptyDirectoryUnlessOverwrite) {
  materia::test::TempDir dir;
  const std::string out = (dir.path() / "out").string();
  {
    io::OutputDirectory o(out, io::OutputDirectory::Existing::refuse);  // absent: created
    o.write_frame(0.0, "<VTKFile/>\n");
    o.write_frame(0.5, "<VTKFile/>\n");
    EXPECT_EQ(o.frames(), 2u);
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/particles_000000.vtu"));
  EXPECT_TRUE(std::filesystem::exists(out + "/particles_000001.vtu"));
  const std::string pvd = materia::test::read_file(out + "/particles.pvd");
  const XmlElement root = MiniXml(pvd).parse();
  ASSERT_NE(child(root, "Collection"), nullptr);
  ASSERT_EQ(child(root, "Collection")->children.size(), 2u);
  EXPECT_EQ(child(root, "Collection")->children[1].attributes.at("file"), "particles_000001.vtu");
  EXPECT_EQ(child(root, "Collection")->children[1].attributes.at("timestep"), "0.5");

  EXPECT_THROW(io::check_output_directory(out, io::OutputDirectory::Existing::refuse), materia::InputError);
  EXPECT_THROW({ io::OutputDirectory o(out, io::OutputDirectory::Existing::refuse); }, materia::InputError);
  EXPECT_NO_THROW(io::check_output_directory(out, io::OutputDirectory::Existing::overwrite));
  std::ofstream(out + "/keep.txt") << "user file";
  {
    io::OutputDirectory o(out, io::OutputDirectory::Existing::overwrite);
    o.write_frame(0.0, "<VTKFile/>\n");
  }
  // The old results are gone (frame 1 is not left behind to mix with the new run).
  EXPECT_FALSE(std::filesystem::exists(out + "/particles_000001.vtu"));
  EXPECT_TRUE(std::filesystem::exists(out + "/particles_000000.vtu"));
  EXPECT_TRUE(std::filesystem::exists(out + "/keep.txt"));  // not a result file: kept
  // A file in the way of the directory is refused.
  const std::string file = dir.write("plain_file", "x");
  EXPECT_THROW(io::check_output_directory(file, io::OutputDirectory::Existing::overwrite), materia::InputError);
}

}  // namespace
