// What a material model is: its parameters (materials/params.hpp), an optional per-particle State
// of history variables, its update and its wave speed; and the traits the generic code reads.
#pragma once
#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <type_traits>

#include "materia/materials/params.hpp"
#include "materia/materials/point_state.hpp"

namespace materia::materials {

/// One history variable of a model's State, stored per particle under its name (models that share
/// a name share the storage), written to output by that name when `output` is set.
struct StateField {
  std::string_view name, unit, meaning;
  int components = 1;
  bool output = true;
};

/// A grid node field a model needs (for example a temperature carried to the nodes for heat
/// conduction): grid::Grid::columns holds it under its name (models that share a name share the
/// column), zeroed each step when `summed` (P2G adds into it), and the grid image writes it.
struct NodeField {
  std::string_view name, unit, meaning;
  int components = 1;
  bool summed = true;
};

/// The State of a model without history.
struct NoState {};

/// A model's State type (NoState when it declares none).
template <class Model>
struct state_of {
  using type = NoState;
};
template <class Model>
requires requires {
  typename Model::State;
}
struct state_of<Model> {
  using type = typename Model::State;
};
template <class Model>
using State = typename state_of<Model>::type;

/// A model's history fields, in the order of the Reals of its State.
template <class Model>
constexpr std::span<const StateField> state_fields() {
  if constexpr (requires { Model::state_fields; })
    return std::span<const StateField>(Model::state_fields);
  else
    return {};
}

/// A model's node fields (none unless it declares `node_fields`).
template <class Model>
constexpr std::span<const NodeField> node_fields() {
  if constexpr (requires { Model::node_fields; })
    return std::span<const NodeField>(Model::node_fields);
  else
    return {};
}

/// Reals in a model's State (0 for none).
template <class Model>
constexpr int state_size() {
  int n = 0;
  for (const auto& f : state_fields<Model>()) n += f.components;
  return n;
}

template <class Model>
inline constexpr bool has_state = state_size<Model>() > 0;

/// A State is a flat run of Reals, one field after the other: it is copied to and from the
/// particles' columns (particles::ParticleSet::columns) entry by entry.
template <class Model>
constexpr bool state_is_flat() {
  if constexpr (!has_state<Model>)
    return true;
  else
    return std::is_trivially_copyable_v<State<Model>> &&
           sizeof(State<Model>) == static_cast<std::size_t>(state_size<Model>()) * sizeof(Real);
}

/// Models valid only with simulation.dimension = 1 (uniaxial benchmark laws).
template <class Model>
constexpr bool one_dimensional_model() {
  if constexpr (requires { Model::one_dimensional; })
    return Model::one_dimensional;
  else
    return false;
}
template <class Model>
inline constexpr bool is_one_dimensional = one_dimensional_model<Model>();

/// Read a model's parameters: its own read() where it combines keys itself, else the declared ones.
template <class Model>
typename Model::Params read_params(const ParamSource& src) {
  if constexpr (requires { Model::read(src); })
    return Model::read(src);
  else
    return read_declared<typename Model::Params>(src, Model::params);
}

/// The concatenation of two constexpr arrays (the fields of a composed model).
template <class T, std::size_t A, std::size_t B>
constexpr std::array<T, A + B> join(const std::array<T, A>& a, const std::array<T, B>& b) {
  std::array<T, A + B> out{};
  for (std::size_t i = 0; i < A; ++i) out[i] = a[i];
  for (std::size_t i = 0; i < B; ++i) out[A + i] = b[i];
  return out;
}

/// A model's state fields as an array of fixed size (for join).
template <class Model>
constexpr auto state_field_array() {
  constexpr auto f = state_fields<Model>();
  std::array<StateField, f.size()> out{};
  for (std::size_t i = 0; i < f.size(); ++i) out[i] = f[i];
  return out;
}
/// A model's node fields as an array of fixed size (for join).
template <class Model>
constexpr auto node_field_array() {
  constexpr auto f = node_fields<Model>();
  std::array<NodeField, f.size()> out{};
  for (std::size_t i = 0; i < f.size(); ++i) out[i] = f[i];
  return out;
}

}  // namespace materia::materials
