// A model's State read from and written to the particles' columns (particles::Column), one per
// declared state field.
#pragma once
#include <array>
#include <cstring>

#include "materia/core/error.hpp"
#include "materia/materials/model.hpp"
#include "materia/particles/particle_set.hpp"

namespace materia::materials {

/// The columns of Model's state fields in a particle set, found once per material group.
template <class Model, int D>
class StateColumns {
  static constexpr auto fields = state_field_array<Model>();
  static_assert(state_is_flat<Model>(), "a model's State must be its state_fields' Reals, in order");

 public:
  explicit StateColumns(particles::ParticleSet<D>& p) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      particles::Column* c = p.column(fields[k].name);
      if (!c || c->components != fields[k].components)
        throw RunError("internal: particle column '" + std::string(fields[k].name) + "' of the model is missing");
      base_[k] = c->values.data();
    }
  }
  State<Model> load(std::size_t i) const {
    Real r[state_size<Model>()];
    int n = 0;
    for (std::size_t k = 0; k < fields.size(); ++k)
      for (int c = 0; c < fields[k].components; ++c)
        r[n++] = base_[k][i * static_cast<std::size_t>(fields[k].components) + static_cast<std::size_t>(c)];
    State<Model> s;
    std::memcpy(&s, r, sizeof r);
    return s;
  }
  void store(std::size_t i, const State<Model>& s) const {
    Real r[state_size<Model>()];
    std::memcpy(r, &s, sizeof r);
    int n = 0;
    for (std::size_t k = 0; k < fields.size(); ++k)
      for (int c = 0; c < fields[k].components; ++c)
        base_[k][i * static_cast<std::size_t>(fields[k].components) + static_cast<std::size_t>(c)] = r[n++];
  }

 private:
  std::array<Real*, fields.size()> base_{};
};

}  // namespace materia::materials
