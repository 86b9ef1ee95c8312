// Material catalog and [[material]] parsing.
#include "materia/scene/material_catalog.hpp"

#include <algorithm>

#include "materia/core/error.hpp"
#include "materia/scene/suggest.hpp"

namespace materia::scene {

namespace {
const std::vector<ParamInfo> elastic_params = {
    {"density", "kg/m^3", "reference density rho0", ""},
    {"youngs_modulus", "Pa", "Young's modulus E (with poisson_ratio)", ""},
    {"poisson_ratio", "-", "Poisson's ratio nu, -1 < nu < 0.5 (with youngs_modulus)", ""},
    {"bulk_modulus", "Pa", "bulk modulus K (with shear_modulus)", ""},
    {"shear_modulus", "Pa", "shear modulus G = mu (with bulk_modulus or lame_lambda)", ""},
    {"lame_lambda", "Pa", "first Lame parameter lambda (with shear_modulus)", ""},
};
const std::vector<ParamInfo> bar_params = {
    {"density", "kg/m^3", "reference density rho0", ""},
    {"youngs_modulus", "Pa", "E", ""},
};

std::vector<std::string> keys_of(const std::vector<ParamInfo>& p) {
  std::vector<std::string> k{"name", "model"};
  for (const auto& i : p) k.push_back(i.key);
  return k;
}

struct Lame {
  Real lambda, mu;
};

/// Isotropic constants from exactly one of the pairs (E, nu), (K, G), (lambda, G).
Lame read_lame(const TableReader& r) {
  const bool e = r.has("youngs_modulus"), nu = r.has("poisson_ratio"), k = r.has("bulk_modulus"),
             g = r.has("shear_modulus"), l = r.has("lame_lambda");
  const int pairs = (e || nu) + (k) + (l);
  const char* how =
      "give youngs_modulus and poisson_ratio, or bulk_modulus and shear_modulus, or lame_lambda and shear_modulus";
  if (pairs != 1 || ((e || nu) && g) || (!(e || nu) && !g))
    r.fail_at(nullptr, std::string("elastic constants: ") + how);
  if (e || nu) {
    if (!(e && nu)) r.fail_at(nullptr, std::string("elastic constants: ") + how);
    const Real E = r.real("youngs_modulus", "Pa"), v = r.real("poisson_ratio", "-");
    r.positive("youngs_modulus", E);
    if (!(v > -1 && v < 0.5)) r.fail("poisson_ratio", "must lie in (-1, 0.5)");
    return {E * v / ((1 + v) * (1 - 2 * v)), E / (2 * (1 + v))};
  }
  const Real mu = r.real("shear_modulus", "Pa");
  r.positive("shear_modulus", mu);
  if (k) {
    const Real K = r.real("bulk_modulus", "Pa");
    r.positive("bulk_modulus", K);
    return {K - 2 * mu / 3, mu};
  }
  const Real lambda = r.real("lame_lambda", "Pa");
  if (!(lambda + 2 * mu / 3 > 0)) r.fail("lame_lambda", "gives a bulk modulus <= 0");
  return {lambda, mu};
}
}  // namespace

const std::vector<ModelInfo>& material_catalog() {
  static const std::vector<ModelInfo> catalog = {
      {"linear_elastic", "small-strain isotropic elasticity, Jaumann stress rate (objective)", "1, 2, 3",
       elastic_params},
      {"neo_hookean", "compressible neo-Hookean: tau = mu (F F^T - I) + lambda ln(J) I", "1, 2, 3", elastic_params},
      {"tait_fluid",
       "weakly compressible Newtonian fluid: p = (K/gamma)[(rho/rho0)^gamma - 1], sigma = -p I + 2 eta dev(D)",
       "1, 2, 3",
       {{"density", "kg/m^3", "rest density rho0", ""},
        {"bulk_modulus", "Pa", "K = rho0 c0^2", ""},
        {"gamma", "-", "Tait exponent", "7"},
        {"viscosity", "Pa s", "dynamic viscosity eta", "0"}}},
      {"linear_in_f", "1D benchmark: P = E (F - 1)", "1", bar_params},
      {"hencky_1d", "1D benchmark: Kirchhoff stress tau = E ln F", "1", bar_params},
  };
  return catalog;
}

materials::Material parse_material(toml::table& t, const std::string& file, int dim) {
  std::vector<std::string> names;
  for (const auto& m : material_catalog()) names.push_back(m.name);
  TableReader pre(t, file, "[[material]]",
                  {"name", "model", "density", "youngs_modulus", "poisson_ratio", "bulk_modulus", "shear_modulus",
                   "lame_lambda", "gamma", "viscosity"});
  materials::Material m;
  m.name = pre.string("name");
  const std::string context = "[[material]] '" + m.name + "'";
  TableReader head(t, file, context,
                   {"name", "model", "density", "youngs_modulus", "poisson_ratio", "bulk_modulus", "shear_modulus",
                    "lame_lambda", "gamma", "viscosity"});
  const std::string model = head.choice("model", names);
  const ModelInfo& info = *std::find_if(material_catalog().begin(), material_catalog().end(),
                                        [&](const ModelInfo& i) { return i.name == model; });
  TableReader r(t, file, context + " (model " + model + ")", keys_of(info.params));
  const Real rho = r.real("density", "kg/m^3");
  r.positive("density", rho);
  if (model == "linear_elastic" || model == "neo_hookean") {
    const Lame l = read_lame(r);
    if (model == "linear_elastic")
      m.params = materials::LinearElastic::Params{rho, l.lambda, l.mu};
    else
      m.params = materials::NeoHookean::Params{rho, l.lambda, l.mu};
  } else if (model == "tait_fluid") {
    materials::TaitFluid::Params p;
    p.density = rho;
    p.bulk_modulus = r.real("bulk_modulus", "Pa");
    r.positive("bulk_modulus", p.bulk_modulus);
    p.gamma = r.real("gamma", "-", 7.0);
    if (!(p.gamma >= 1)) r.fail("gamma", "must be >= 1");
    if (p.gamma == 1) p.gamma = 1 + 1e-9;  // the energy formula's limit
    p.viscosity = r.real("viscosity", "Pa s", 0.0);
    r.non_negative("viscosity", p.viscosity);
    m.params = p;
  } else {
    if (dim != 1) r.fail("model", "is one-dimensional: use it with simulation.dimension = 1");
    const Real E = r.real("youngs_modulus", "Pa");
    r.positive("youngs_modulus", E);
    if (model == "linear_in_f")
      m.params = materials::LinearInF::Params{rho, E};
    else
      m.params = materials::Hencky1D::Params{rho, E};
  }
  return m;
}

}  // namespace materia::scene
