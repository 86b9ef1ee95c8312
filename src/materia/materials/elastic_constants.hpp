// Isotropic elastic constants as a scene gives them: exactly one of the pairs (E, nu), (K, G),
// (lambda, G), turned into the Lame parameters.
#pragma once
#include <array>
#include <string>

#include "materia/materials/params.hpp"

namespace materia::materials {

struct Lame {
  Real lambda = 0, mu = 0;  ///< Pa
};

/// The keys of the three pairs, declared by every model that reads them with read_lame.
template <class Params>
constexpr std::array<Param<Params>, 5> elastic_constant_keys() {
  return {{
      {"youngs_modulus", "Pa", "Young's modulus E (with poisson_ratio)", optional_key},
      {"poisson_ratio", "-", "Poisson's ratio nu, -1 < nu < 0.5 (with youngs_modulus)", optional_key},
      {"bulk_modulus", "Pa", "bulk modulus K (with shear_modulus)", optional_key},
      {"shear_modulus", "Pa", "shear modulus G = mu (with bulk_modulus or lame_lambda)", optional_key},
      {"lame_lambda", "Pa", "first Lame parameter lambda (with shear_modulus)", optional_key},
  }};
}

/// lambda = E nu / ((1 + nu)(1 - 2 nu)), mu = E / (2 (1 + nu)); or lambda = K - 2 G / 3, mu = G.
inline Lame read_lame(const ParamSource& r) {
  const bool e = r.has("youngs_modulus"), nu = r.has("poisson_ratio"), k = r.has("bulk_modulus"),
             g = r.has("shear_modulus"), l = r.has("lame_lambda");
  const int pairs = (e || nu) + (k) + (l);
  const std::string how =
      "elastic constants: give youngs_modulus and poisson_ratio, or bulk_modulus and shear_modulus, or lame_lambda "
      "and shear_modulus";
  if (pairs != 1 || ((e || nu) && g) || (!(e || nu) && !g)) r.fail("", how);
  if (e || nu) {
    if (!(e && nu)) r.fail("", how);
    const Real E = r.real("youngs_modulus", "Pa"), v = r.real("poisson_ratio", "-");
    if (!(E > 0)) r.fail("youngs_modulus", "must be > 0");
    if (!(v > -1 && v < 0.5)) r.fail("poisson_ratio", "must lie in (-1, 0.5)");
    return {E * v / ((1 + v) * (1 - 2 * v)), E / (2 * (1 + v))};
  }
  const Real mu = r.real("shear_modulus", "Pa");
  if (!(mu > 0)) r.fail("shear_modulus", "must be > 0");
  if (k) {
    const Real K = r.real("bulk_modulus", "Pa");
    if (!(K > 0)) r.fail("bulk_modulus", "must be > 0");
    return {K - 2 * mu / 3, mu};
  }
  const Real lambda = r.real("lame_lambda", "Pa");
  if (!(lambda + 2 * mu / 3 > 0)) r.fail("lame_lambda", "gives a bulk modulus <= 0");
  return {lambda, mu};
}

/// The keys of an isotropic elastic model: density and one pair of elastic constants.
template <class Params>
constexpr auto isotropic_elastic_keys() {
  constexpr std::array<Param<Params>, 1> density{
      {{"density", "kg/m^3", "reference density rho0", required, positive, &Params::density}}};
  std::array<Param<Params>, 6> all{};
  all[0] = density[0];
  const auto pairs = elastic_constant_keys<Params>();
  for (std::size_t i = 0; i < pairs.size(); ++i) all[i + 1] = pairs[i];
  return all;
}

/// Params {density, lambda, mu} of an isotropic elastic model from its declared keys.
template <class Params, std::size_t N>
Params read_isotropic_elastic(const ParamSource& src, const std::array<Param<Params>, N>& keys) {
  Params p = read_declared<Params>(src, keys);
  const Lame l = read_lame(src);
  p.lambda = l.lambda;
  p.mu = l.mu;
  return p;
}

}  // namespace materia::materials
