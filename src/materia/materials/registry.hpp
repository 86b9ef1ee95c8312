// The one list of material models. Everything that names models derives from it: the parameter
// variant of a material, the scene reader, `materia list materials`, the output of model state and
// the tests (tests/unit/material_reference_test.cpp checks that each model has a reference file).
#pragma once
#include <type_traits>
#include <variant>

#include "materia/materials/bar_1d.hpp"
#include "materia/materials/eos/linear.hpp"
#include "materia/materials/eos/mie_gruneisen.hpp"
#include "materia/materials/linear_elastic.hpp"
#include "materia/materials/neo_hookean.hpp"
#include "materia/materials/solid.hpp"
#include "materia/materials/strength/j2.hpp"
#include "materia/materials/strength/johnson_cook.hpp"
#include "materia/materials/tait_fluid.hpp"

namespace materia::materials {

template <class... T>
struct TypeList {};

// ---- the lists: add a model, an equation of state or a strength model here -----------------
/// Models complete in themselves ([[material]] model = NAME).
using WholeModels = TypeList<LinearElastic, NeoHookean, TaitFluid, LinearInF, Hencky1D>;
/// Parts of a composed solid ([[material]] model = "solid" with [material.eos] and
/// [material.strength] tables): every equation of state pairs with every strength model.
using EquationsOfState = TypeList<eos::Linear, eos::MieGruneisen>;
using StrengthModels = TypeList<strength::J2, strength::JohnsonCook>;
// ---------------------------------------------------------------------------------------------

namespace detail {
template <class A, class B>
struct Concat;
template <class... A, class... B>
struct Concat<TypeList<A...>, TypeList<B...>> {
  using type = TypeList<A..., B...>;
};
template <class E, class Strengths>
struct SolidsOf;
template <class E, class... S>
struct SolidsOf<E, TypeList<S...>> {
  using type = TypeList<Solid<E, S>...>;
};
template <class Eoses, class Strengths>
struct AllSolids;
template <class Strengths>
struct AllSolids<TypeList<>, Strengths> {
  using type = TypeList<>;
};
template <class E, class... Rest, class Strengths>
struct AllSolids<TypeList<E, Rest...>, Strengths> {
  using type = typename Concat<typename SolidsOf<E, Strengths>::type,
                               typename AllSolids<TypeList<Rest...>, Strengths>::type>::type;
};
template <class List>
struct ParamsVariant;
template <class... M>
struct ParamsVariant<TypeList<M...>> {
  using type = std::variant<typename M::Params...>;
};
}  // namespace detail

/// Every composed solid: one per (equation of state, strength model) pair.
using Solids = typename detail::AllSolids<EquationsOfState, StrengthModels>::type;
/// Every model a material group can have.
using Models = typename detail::Concat<WholeModels, Solids>::type;

/// Parameters of one material, tagged by its model.
using ModelParams = typename detail::ParamsVariant<Models>::type;

/// Call f(std::type_identity<T>{}) for each type of a list, in order.
template <class... T, class Fn>
void for_each_type(TypeList<T...>, Fn&& f) {
  (f(std::type_identity<T>{}), ...);
}

namespace detail {
template <class P, class List>
struct FindModel;
template <class P, class M, class... Rest>
struct FindModel<P, TypeList<M, Rest...>> {
  using type =
      std::conditional_t<std::is_same_v<P, typename M::Params>, M, typename FindModel<P, TypeList<Rest...>>::type>;
};
template <class P>
struct FindModel<P, TypeList<>> {
  using type = void;
};
}  // namespace detail

/// Model type of a parameter struct.
template <class P>
struct ModelOf {
  using type = typename detail::FindModel<P, Models>::type;
  static_assert(!std::is_void_v<type>, "a parameter struct of no registered model");
};

}  // namespace materia::materials
