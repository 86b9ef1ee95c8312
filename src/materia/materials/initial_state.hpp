// The models' history at t = 0: a model's initial_state (a temperature) written into the state
// columns of its particles; zero where a model declares none.
#pragma once
#include <type_traits>
#include <variant>

#include "materia/materials/material.hpp"
#include "materia/materials/state_columns.hpp"
#include "materia/particles/particle_set.hpp"

namespace materia::materials {

/// Write material m's initial state into the columns of the particles index[0 .. n) (the columns
/// exist: particles::ParticleSet::add_column for every state field).
template <int D, class I>
void set_initial_state(const Material& m, particles::ParticleSet<D>& p, const I* index, std::size_t n) {
  std::visit(
      [&](const auto& params) {
        using Model = typename ModelOf<std::decay_t<decltype(params)>>::type;
        if constexpr (has_state<Model> && requires { Model::initial_state(params); }) {
          const StateColumns<Model, D> columns(p);
          const State<Model> st = Model::initial_state(params);
          for (std::size_t k = 0; k < n; ++k) columns.store(static_cast<std::size_t>(index[k]), st);
        }
      },
      m.params);
}

}  // namespace materia::materials
