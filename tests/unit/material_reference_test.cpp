// Every registered material model against reference files (tests/reference/materials/*.toml,
// written by closed_forms.py from closed-form solutions), run by one driver through the
// library's own stress update; and the check that each model has at least one file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "materia/materials/initial_state.hpp"
#include "materia/materials/kinematics.hpp"
#include "materia/materials/update_stress.hpp"
#include "materia/scene/material_catalog.hpp"

namespace {

namespace mm = materia::materials;
using materia::Mat;
using materia::Real;
using materia::Vec;

struct Check {
  long step = 0;
  std::vector<Real> stress;  ///< Pa, row-major D x D
  std::optional<Real> strain_energy;
  std::map<std::string, Real> state;  ///< state fields by name
};

struct Reference {
  std::string file;
  int dim = 3;
  Real dt = 0, tolerance = 0, scale = 1;
  mm::Material material;
  std::vector<std::pair<std::vector<Real>, long>> segments;  ///< (L row-major, steps)
  std::vector<Check> checks;
};

std::vector<Real> reals(const toml::node_view<toml::node>& n) {
  std::vector<Real> v;
  if (const toml::array* a = n.as_array())
    for (const auto& e : *a) v.push_back(static_cast<Real>(e.value<double>().value()));
  return v;
}

Reference load(const std::filesystem::path& path) {
  toml::table t = toml::parse_file(path.string());
  Reference r;
  r.file = path.filename().string();
  r.dim = static_cast<int>(t["dimension"].value<int64_t>().value());
  r.dt = static_cast<Real>(t["dt"].value<double>().value());
  r.tolerance = static_cast<Real>(t["tolerance"].value<double>().value());
  r.scale = static_cast<Real>(t["scale"].value<double>().value());
  r.material = materia::scene::parse_material(*t["material"].as_table(), path.string(), r.dim);
  for (const auto& s : *t["segment"].as_array()) {
    const toml::table& st = *s.as_table();
    r.segments.emplace_back(reals(toml::node_view<toml::node>(const_cast<toml::node*>(st.get("velocity_gradient")))),
                            st["steps"].value<int64_t>().value());
  }
  for (const auto& c : *t["check"].as_array()) {
    toml::table& ct = *const_cast<toml::table*>(c.as_table());
    Check k;
    k.step = ct["step"].value<int64_t>().value();
    k.stress = reals(ct["stress"]);
    if (auto e = ct["strain_energy"].value<double>()) k.strain_energy = static_cast<Real>(*e);
    for (const auto& [key, v] : ct)
      if (key != "step" && key != "stress" && key != "strain_energy")
        k.state[std::string(key.str())] = static_cast<Real>(v.value<double>().value());
    r.checks.push_back(k);
  }
  return r;
}

std::vector<Reference> all_references() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(MATERIA_REFERENCE_DIR "/materials"))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<Reference> refs;
  for (const auto& f : files) refs.push_back(load(f));
  return refs;
}

/// The registry's name of a material's model ("neo_hookean", "solid:linear+j2").
std::string model_key(const mm::Material& m) {
  return std::visit(
      [](const auto& p) {
        using M = typename mm::ModelOf<std::decay_t<decltype(p)>>::type;
        if constexpr (requires { typename M::Strength; })
          return std::string("solid:") + M::Eos::name + "+" + M::Strength::name;
        else
          return std::string(M::name);
      },
      m.params);
}

/// Run one particle along the reference's path with the library's stress update (the path the
/// solver takes: update_stress_of); compare at every check; return the stress at the checks.
template <int D>
std::vector<Mat<D>> run(const Reference& r) {
  materia::particles::ParticleSet<D> p;
  p.keep_domain = false;
  p.add(0, 0, 0, 1.0, 1.0, Vec<D>{}, Vec<D>{}, Mat<D>::identity());
  for (const auto& f : materia::scene::state_fields_of({r.material})) p.add_column(f.name, f.components);
  const std::size_t index[1] = {0};
  mm::set_initial_state(r.material, p, index, 1);
  std::vector<Mat<D>> at_checks;
  long step = 0;
  std::size_t next = 0;
  Real worst = 0;
  const Real tol = r.tolerance * r.scale;
  for (const auto& [L, steps] : r.segments) {
    EXPECT_EQ(L.size(), static_cast<std::size_t>(D * D)) << r.file;
    Mat<D> l;
    for (int k = 0; k < D * D; ++k) l.c[static_cast<std::size_t>(k)] = L[static_cast<std::size_t>(k)];
    for (long n = 0; n < steps; ++n) {
      p.velocity_gradient[0] = l;
      mm::update_stress_of(r.material, p, index, 1, r.dt);
      ++step;
      for (; next < r.checks.size() && r.checks[next].step == step; ++next) {
        const Check& c = r.checks[next];
        SCOPED_TRACE(r.file + " at step " + std::to_string(step));
        for (int k = 0; k < D * D; ++k) {
          const Real got = p.stress[0].c[static_cast<std::size_t>(k)], want = c.stress[static_cast<std::size_t>(k)];
          EXPECT_NEAR(got, want, tol) << "stress component " << k;
          worst = std::max(worst, std::abs(got - want));
        }
        if (c.strain_energy) {
          EXPECT_NEAR(p.strain_energy[0], *c.strain_energy, tol) << "strain energy";
        }
        for (const auto& [name, value] : c.state) {
          const auto* col = p.column(name);
          EXPECT_NE(col, nullptr) << "state field " << name;
          if (col) {
            EXPECT_NEAR(col->values[0], value, r.tolerance) << name;
          }
        }
        at_checks.push_back(p.stress[0]);
      }
    }
  }
  EXPECT_EQ(next, r.checks.size()) << r.file << ": a check beyond the path's end";
  std::printf("  %-40s max |stress - closed form| / scale = %.2e (tolerance %.0e)\n", r.file.c_str(), worst / r.scale,
              r.tolerance);
  return at_checks;
}

std::vector<Real> shear_stress_at_checks(const Reference& r) {
  std::vector<Real> xy;
  if (r.dim == 3)
    for (const auto& s : run<3>(r)) xy.push_back(s(0, 1));
  return xy;
}

TEST(MaterialReference, EveryFileMatchesItsClosedForm) {
  const auto refs = all_references();
  ASSERT_GE(refs.size(), 10u);
  for (const Reference& r : refs) {
    SCOPED_TRACE(r.file);
    if (r.dim == 1)
      run<1>(r);
    else if (r.dim == 2)
      run<2>(r);
    else
      run<3>(r);
  }
}

// LAMMPS' check of its force-style tests, for materials: a model added to the registry without a
// reference file fails here.
TEST(MaterialReference, EveryRegisteredModelHasAReferenceFile) {
  std::set<std::string> covered;
  for (const Reference& r : all_references()) covered.insert(model_key(r.material));
  std::vector<std::string> registered;
  mm::for_each_type(mm::WholeModels{}, [&](auto t) { registered.emplace_back(decltype(t)::type::name); });
  mm::for_each_type(mm::Solids{}, [&](auto t) {
    using S = typename decltype(t)::type;
    registered.push_back(std::string("solid:") + S::Eos::name + "+" + S::Strength::name);
  });
  for (const auto& name : registered) EXPECT_TRUE(covered.count(name)) << "no reference file uses " << name;
}

Reference reference(const std::string& file) {
  return load(std::filesystem::path(MATERIA_REFERENCE_DIR "/materials") / file);
}

// Simple shear to gamma = 10: the Green-Naghdi shear stress grows monotonically, the Jaumann one
// oscillates (sigma_xy = G sin gamma changes sign), as Dienes (1979) showed.
TEST(MaterialReference, SimpleShearGreenNaghdiMonotonicJaumannOscillates) {
  const auto gn = shear_stress_at_checks(reference("j2_simple_shear_green_naghdi.toml"));
  ASSERT_GE(gn.size(), 5u);
  for (std::size_t k = 1; k < gn.size(); ++k) EXPECT_GT(gn[k], gn[k - 1]) << "check " << k;
  const auto jm = shear_stress_at_checks(reference("j2_simple_shear_jaumann.toml"));
  ASSERT_GE(jm.size(), 5u);
  EXPECT_TRUE(std::any_of(jm.begin(), jm.end(), [](Real s) { return s < 0; }));
  EXPECT_TRUE(std::any_of(jm.begin(), jm.end(), [](Real s) { return s > 0; }));
}

// The polar rotation of a general 3D F (the iteration): orthogonal, det 1, and R^T F symmetric.
TEST(Kinematics, PolarRotationOfGeneralDeformation) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int trial = 0; trial < 50; ++trial) {
    Mat<3> F = Mat<3>::identity();
    for (auto& c : F.c) c += u(rng);
    if (materia::det(F) <= 0.05) continue;
    const Mat<3> R = mm::polar_rotation(F);
    const Mat<3> RtR = materia::transpose(R) * R, U = materia::transpose(R) * F;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(RtR(i, j), i == j ? 1.0 : 0.0, 1e-12);
        EXPECT_NEAR(U(i, j), U(j, i), 1e-12);
      }
    EXPECT_NEAR(materia::det(R), 1.0, 1e-12);
  }
}

}  // namespace
