// The [contact] table and the bodies' `rigid` key (docs/scene.md, "Contact and rigid bodies").
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "materia/core/error.hpp"
#include "materia/scene/contact_reader.hpp"
#include "materia/scene/reader.hpp"
#include "materia/scene/scene.hpp"
#include "materia/scene/stl.hpp"
#include "materia/scene/suggest.hpp"

namespace materia::scene {

namespace {

/// A friction coefficient: a number >= 0 or "stick".
Real read_friction(const TableReader& r, const std::string& key, Real fallback) {
  const toml::node* n = r.get(key);
  if (!n) {
    r.raw().insert(key, fallback);
    return fallback;
  }
  if (n->is_string()) {
    if (n->value_or(std::string{}) == "stick") return contact::stick;
    r.fail(key, "must be a number >= 0 (Coulomb coefficient) or \"stick\"");
  }
  const Real mu = r.real(key, "1");
  if (!(mu >= 0)) r.fail(key, "must be >= 0 (Coulomb coefficient) or \"stick\"");
  return mu;
}

int index_of(const TableReader& r, const std::string& key, const toml::node& n, const std::vector<std::string>& names,
             const char* what) {
  const auto nm = n.value<std::string>();
  if (!nm) r.fail_at(&n, "'" + key + "' must list two " + what + " names (strings)");
  const auto it = std::find(names.begin(), names.end(), *nm);
  if (it == names.end()) r.fail_at(&n, "no " + std::string(what) + " is named '" + *nm + "'" + suggestion(*nm, names));
  return static_cast<int>(it - names.begin());
}

}  // namespace

void read_rigid(toml::table& body, const std::string& file, const std::string& context, int dim, Body& b) {
  toml::node* n = body.get("rigid");
  if (!n) return;
  TableReader parent(body, file, context, {"name", "material", "particles_per_cell", "geometry", "velocity", "rigid"});
  if (auto flag = n->value_exact<bool>()) {
    if (*flag) parent.fail("rigid", "must be false, \"fixed\", \"free\" or { velocity = [...] } (which rigid motion)");
    return;
  }
  if (n->is_string()) {
    const std::string v = n->value_or(std::string{});
    if (v == "free") {
      b.rigid = RigidKind::free;
    } else if (v == "fixed") {
      b.rigid = RigidKind::prescribed;
      for (int a = 0; a < dim; ++a) b.rigid_velocity.emplace_back(Real(0));
    } else {
      parent.fail("rigid", "must be false, \"fixed\", \"free\" or { velocity = [...] }, not \"" + v + "\"");
    }
    return;
  }
  if (toml::table* t = n->as_table()) {
    TableReader r(*t, file, context + " rigid", {"velocity"});
    if (!r.has("velocity"))
      r.fail("velocity", "is required: the prescribed velocity (m/s), numbers or expressions of t");
    b.rigid = RigidKind::prescribed;
    b.rigid_velocity = r.expressions("velocity", dim, "t");
    return;
  }
  parent.fail("rigid", "must be false, \"fixed\", \"free\" or { velocity = [...] }");
}

void read_contact(toml::table& root, const std::string& file, Scene& s) {
  std::vector<std::string> body_names, material_names;
  for (const auto& b : s.bodies) body_names.push_back(b.name);
  for (const auto& m : s.materials) material_names.push_back(m.name);
  const bool any_rigid =
      std::any_of(s.bodies.begin(), s.bodies.end(), [](const Body& b) { return b.rigid != RigidKind::none; });
  toml::node* cn = root.get("contact");
  if (!cn) {
    if (any_rigid)
      throw InputError(file +
                       ": a rigid body needs contact to act on the others: add a [contact] table "
                       "(fields = \"body\" by default)");
    return;
  }
  toml::table* ct = cn->as_table();
  if (!ct) throw InputError(file + ": 'contact' must be a table ([contact])");
  TableReader r(*ct, file, "[contact]",
                {"fields", "normal", "detection", "friction", "pair", "surface_offset", "compression",
                 "penalty_exponent", "smoothing_alpha", "smoothing_beta"});
  Contact& c = s.contact;
  auto pick = [&](const char* key, const auto& table, const char* fallback) {
    return *value_of(table, r.choice(key, names_of(table), fallback));
  };
  c.fields = pick("fields", contact::fields_choices, "body");
  c.normal = pick("normal", contact::normal_choices, "average");
  c.detection = pick("detection", contact::detection_choices, "logistic");
  c.friction = read_friction(r, "friction", 0);
  // The extrapolated positions of two touching bodies lie about this far apart (cells): Nairn's 0.8
  // for linear and GIMP shapes at 2 particles per cell; the wider B-spline stencils reach deeper
  // into each body (0.84 to 0.95 for bspline2, 0.96 to 1.05 for bspline3 depending on where the
  // surface lies between nodes).
  const Real offset = s.shape == ShapeKind::bspline2 ? 0.85 : (s.shape == ShapeKind::bspline3 ? 1.0 : 0.8);
  c.surface_offset = r.real("surface_offset", "cells", offset);
  r.non_negative("surface_offset", c.surface_offset);
  c.compression = r.boolean("compression", false);
  c.penalty_exponent = r.real("penalty_exponent", "1", 2);
  r.positive("penalty_exponent", c.penalty_exponent);
  c.smoothing_alpha = r.real("smoothing_alpha", "1", 1);
  if (!(c.smoothing_alpha > 0 && c.smoothing_alpha <= 1)) r.fail("smoothing_alpha", "must lie in (0, 1]");
  c.smoothing_beta = r.real("smoothing_beta", "1", 2);
  if (!(c.smoothing_beta >= 2)) r.fail("smoothing_beta", "must be >= 2 (Gao et al. 2022)");
  const bool by_material = c.fields == contact::FieldsBy::material;
  if (toml::node* pn = ct->get("pair")) {
    toml::array* pairs = pn->as_array();
    if (!pairs) r.fail("pair", "must be an array of tables ([[contact.pair]])");
    for (auto& e : *pairs) {
      if (!e.is_table()) r.fail("pair", "must be an array of tables ([[contact.pair]])");
      const char* key = by_material ? "materials" : "bodies";
      TableReader pr(*e.as_table(), file, "[[contact.pair]]", {key, "friction"});
      const toml::array* names = pr.get(key) ? pr.get(key)->as_array() : nullptr;
      if (!names || names->size() != 2)
        pr.fail(key, std::string("must list exactly two ") + (by_material ? "material" : "body") + " names" +
                         (by_material ? "" : " (contact.fields = \"material\" pairs list materials)"));
      ContactPair p;
      p.a = index_of(pr, key, *names->get(0), by_material ? material_names : body_names,
                     by_material ? "material" : "body");
      p.b = index_of(pr, key, *names->get(1), by_material ? material_names : body_names,
                     by_material ? "material" : "body");
      if (p.a == p.b) pr.fail(key, "must name two different " + std::string(by_material ? "materials" : "bodies"));
      p.friction = read_friction(pr, "friction", c.friction);
      c.pairs.push_back(p);
    }
  }
  // A rigid body needs its own field.
  for (const Body& b : s.bodies) {
    if (b.rigid == RigidKind::none) continue;
    if (c.fields == contact::FieldsBy::single)
      r.fail("fields", "must be \"body\" or \"material\": body '" + b.name + "' is rigid and needs its own field");
    if (by_material)
      for (const Body& o : s.bodies)
        if (&o != &b && o.material == b.material)
          r.fail("fields", "= \"material\" puts rigid body '" + b.name + "' and body '" + o.name +
                               "' in one field (both use material '" +
                               material_names[static_cast<std::size_t>(b.material)] +
                               "'): give the rigid body its own material, or use fields = \"body\"");
  }
}

void read_obstacles(toml::table& root, const std::string& file, const std::string& dir, Scene& s) {
  toml::node* on = root.get("obstacle");
  if (!on) return;
  toml::array* list = on->as_array();
  if (!list) throw InputError(file + ": 'obstacle' must be an array of tables ([[obstacle]])");
  for (auto& e : *list) {
    if (!e.is_table()) throw InputError(file + ": 'obstacle' must be an array of tables ([[obstacle]])");
    TableReader r(*e.as_table(), file, "[[obstacle]]", {"name", "mesh", "friction", "method", "scale", "translate"});
    ObstacleSpec o;
    o.name = r.name("name");
    for (const auto& other : s.obstacles)
      if (other.name == o.name) r.fail("name", "is used by two obstacles");
    for (const auto& b : s.bodies)
      if (b.name == o.name) r.fail("name", "is also a body's name: contact.csv names both, so they must differ");
    if (s.dimension != 3) r.fail("mesh", "needs a 3D scene (simulation.dimension = 3): an STL mesh is a surface in 3D");
    const std::filesystem::path mesh = r.string("mesh");
    o.mesh = mesh.is_absolute() ? mesh.string() : (std::filesystem::path(dir) / mesh).string();
    try {
      o.triangles = read_stl(o.mesh);
    } catch (const InputError& err) {
      r.fail("mesh", std::string("cannot be used: ") + err.what());
    } catch (const std::exception& err) {
      r.fail("mesh", "cannot be read: " + excerpt(err.what(), 200));
    }
    o.friction = read_friction(r, "friction", 0);
    o.method = r.choice("method", {"penalty", "grid"}, "penalty") == "grid" ? boundary::ObstacleMethod::grid
                                                                            : boundary::ObstacleMethod::penalty;
    const Real scale = r.real("scale", "1", 1);
    r.positive("scale", scale);
    std::vector<Real> shift = {0, 0, 0};
    if (r.has("translate")) shift = r.reals("translate", 3, "m");
    for (auto& t : o.triangles)
      for (auto& v : t)
        for (int a = 0; a < 3; ++a) {
          v[a] = scale * v[a] + shift[static_cast<std::size_t>(a)];
          if (!(std::abs(v[a]) < 1e12))
            r.fail("mesh", "has a vertex at " + std::to_string(v[a]) +
                               " m after scale and translate: coordinates must lie within 1e12 m (wrong units?)");
        }
    // Facets of zero area (collinear or repeated vertices) have no normal: left out, and counted.
    const std::size_t before = o.triangles.size();
    std::erase_if(o.triangles, [](const boundary::Triangle& t) {
      const Vec<3> e1 = t[1] - t[0], e2 = t[2] - t[0];
      const Vec<3> n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
      const Real scale2 = std::max(dot(e1, e1), dot(e2, e2));
      return !(dot(n, n) > 1e-24 * scale2 * scale2);
    });
    o.degenerate = before - o.triangles.size();
    if (o.triangles.empty()) r.fail("mesh", "has only facets of zero area");
    s.obstacles.push_back(std::move(o));
  }
}

}  // namespace materia::scene
