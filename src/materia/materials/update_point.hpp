// The stress update of one particle, written once for every model: F = (I + dt L) F, then the
// model's update (with its State where it has one).
#pragma once
#include <type_traits>

#include "materia/materials/material.hpp"
#include "materia/materials/state_columns.hpp"
#include "materia/particles/particle_set.hpp"

namespace materia::materials {

/// F_new = (I + dt L) F = F + dt L F entry by entry (row-major D x D arrays), for T = Real (one
/// particle) or Lanes8 (eight, a particle per lane: the same operations in the same order).
template <int D, class T>
inline void deformation_step(const T* F, const T* L, Real dt, T* out) {
  for (int r = 0; r < D; ++r)
    for (int c = 0; c < D; ++c) {
      T lf = T{};
      for (int k = 0; k < D; ++k) lf += L[r * D + k] * F[k * D + c];
      out[r * D + c] = F[r * D + c] + dt * lf;
    }
}

/// F = (I + dt L) F of particle i, L its velocity gradient of the step, then the model's
/// regularize(F) where it has one (the Tait fluid keeps only J).
template <class Model, int D>
inline void advance_deformation(particles::ParticleSet<D>& p, std::size_t i, const Mat<D>& L, Real dt) {
  Mat<D>& F = p.deformation[i];
  Real f[D * D];  // formed in registers, then stored (no matrix temporaries in memory)
  deformation_step<D>(F.c.data(), L.c.data(), dt, f);
  for (int k = 0; k < D * D; ++k) F.c[static_cast<std::size_t>(k)] = f[k];
  if constexpr (requires { Model::template regularize<D>(F); }) Model::template regularize<D>(F);
}

/// The view of particle i's material state that a model updates (L its velocity gradient).
template <int D>
inline PointState<D> point_state(particles::ParticleSet<D>& p, std::size_t i, const Mat<D>& L) {
  return {p.deformation[i], L, p.volume0[i], p.stress[i], p.strain_energy[i], p.dissipated_energy[i]};
}

/// F = (I + dt L) F and the stress (Cauchy, Pa) of particle i with Model.
template <class Model, int D>
inline void update_point(const typename Model::Params& params, particles::ParticleSet<D>& p, std::size_t i,
                         const Mat<D>& L, Real dt) {
  advance_deformation<Model>(p, i, L, dt);
  PointState<D> s = point_state(p, i, L);
  Model::update(params, dt, s);
}

/// F = (I + dt L) F, the stress and the history (State) of particle i with a Model that has one.
template <class Model, int D>
inline void update_point(const typename Model::Params& params, particles::ParticleSet<D>& p, std::size_t i,
                         const Mat<D>& L, Real dt, const StateColumns<Model, D>& columns) {
  advance_deformation<Model>(p, i, L, dt);
  PointState<D> s = point_state(p, i, L);
  State<Model> st = columns.load(i);
  Model::update(params, dt, s, st);
  columns.store(i, st);
}

/// update_point for the particles index[0 .. n) of one material, one at a time (L of index[k] is
/// gradient(k)); a model's state columns are found once.
template <class Model, int D, class I, class Gradient>
void update_points(const typename Model::Params& params, particles::ParticleSet<D>& p, const I* index, std::size_t n,
                   Real dt, Gradient&& gradient) {
  if constexpr (has_state<Model>) {
    const StateColumns<Model, D> columns(p);
    for (std::size_t k = 0; k < n; ++k)
      update_point<Model>(params, p, static_cast<std::size_t>(index[k]), gradient(k), dt, columns);
  } else {
    for (std::size_t k = 0; k < n; ++k)
      update_point<Model>(params, p, static_cast<std::size_t>(index[k]), gradient(k), dt);
  }
}

}  // namespace materia::materials
