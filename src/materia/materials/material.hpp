// The closed set of material models, and the stress update written once for all of them:
// the model is chosen once per material group, then an inlined loop runs over its particles.
#pragma once
#include <string>
#include <variant>
#include <vector>

#include "materia/materials/bar_1d.hpp"
#include "materia/materials/linear_elastic.hpp"
#include "materia/materials/neo_hookean.hpp"
#include "materia/materials/tait_fluid.hpp"

namespace materia::materials {

/// Parameters of one material, tagged by its model.
using ModelParams =
    std::variant<LinearElastic::Params, NeoHookean::Params, TaitFluid::Params, LinearInF::Params, Hencky1D::Params>;

/// Model type of a parameter struct.
template <class P>
struct ModelOf;
template <>
struct ModelOf<LinearElastic::Params> {
  using type = LinearElastic;
};
template <>
struct ModelOf<NeoHookean::Params> {
  using type = NeoHookean;
};
template <>
struct ModelOf<TaitFluid::Params> {
  using type = TaitFluid;
};
template <>
struct ModelOf<LinearInF::Params> {
  using type = LinearInF;
};
template <>
struct ModelOf<Hencky1D::Params> {
  using type = Hencky1D;
};

/// A material of the scene: its name and its model's parameters.
struct Material {
  std::string name;
  ModelParams params;
  Real density() const {
    return std::visit([](const auto& p) { return p.density; }, params);
  }
};

/// Particles that share one material, visited together.
struct MaterialGroup {
  int material = 0;
  std::vector<std::size_t> particles;
};

template <class Model>
inline constexpr bool is_one_dimensional = std::is_same_v<Model, LinearInF> || std::is_same_v<Model, Hencky1D>;

}  // namespace materia::materials
