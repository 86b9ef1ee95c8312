// Stress update of every material group: one dispatch per group, then a loop over its particles.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "materia/materials/material.hpp"
#include "materia/particles/particle_set.hpp"

namespace materia::materials {

/// F = (I + dt L) F and the stress (Cauchy, Pa) of particle i with Model. Precondition:
/// ParticleSet::gradient(i) holds L for the step.
template <class Model, int D>
inline void update_point(const typename Model::Params& params, particles::ParticleSet<D>& p, std::size_t i, Real dt) {
  const Mat<D>& L = p.gradient(i);
  p.deformation[i] = (Mat<D>::identity() + dt * L) * p.deformation[i];
  if constexpr (std::is_same_v<Model, TaitFluid>) TaitFluid::regularize(p.deformation[i]);
  PointState<D> s{p.deformation[i], L, p.volume0[i], p.stress[i], p.strain_energy[i], p.dissipated_energy[i]};
  Model::update(params, dt, s);
}

/// Update the particles index[0 .. n) (all of one material m): one dispatch, then an inlined loop.
template <int D, class I>
void update_stress_of(const Material& m, particles::ParticleSet<D>& p, const I* index, std::size_t n, Real dt) {
  std::visit(
      [&](const auto& params) {
        using Model = typename ModelOf<std::decay_t<decltype(params)>>::type;
        if constexpr (!(is_one_dimensional<Model> && D != 1))  // else rejected when the scene loads
          for (std::size_t k = 0; k < n; ++k) update_point<Model>(params, p, static_cast<std::size_t>(index[k]), dt);
      },
      m.params);
}

/// Advance F = (I + dt L) F and update the stress of every particle (Cauchy, Pa) with its model,
/// group by group (one dispatch per group and thread chunk).
template <int D>
void update_stress(const std::vector<Material>& materials, const std::vector<MaterialGroup>& groups,
                   particles::ParticleSet<D>& p, Real dt) {
  constexpr std::ptrdiff_t chunk = 1024;
  for (const MaterialGroup& group : groups) {
    const Material& m = materials[static_cast<std::size_t>(group.material)];
    const auto n = static_cast<std::ptrdiff_t>(group.particles.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t c = 0; c < n; c += chunk)
      update_stress_of(m, p, group.particles.data() + c, static_cast<std::size_t>(std::min(chunk, n - c)), dt);
  }
}

/// The largest signal speed c_p + |v_p| (m/s) over the particles, and the particle that has it.
struct FastestParticle {
  Real speed = 0;
  std::size_t particle = 0;
};

/// Largest c_p + |v_p| of all group members, used by the CFL condition. A NaN counts as fastest.
template <int D>
FastestParticle fastest_particle(const std::vector<Material>& materials, const std::vector<MaterialGroup>& groups,
                                 const particles::ParticleSet<D>& p) {
  FastestParticle f;
  for (const MaterialGroup& group : groups) {
    std::visit(
        [&](const auto& params) {
          using Model = typename ModelOf<std::decay_t<decltype(params)>>::type;
          if constexpr (!(is_one_dimensional<Model> && D != 1)) {
            for (std::size_t i : group.particles) {
              const Real c = Model::wave_speed(params, p.deformation[i]) + norm(p.velocity[i]);
              if (c > f.speed || std::isnan(c)) f = {c, i};
            }
          }
        },
        materials[static_cast<std::size_t>(group.material)].params);
  }
  return f;
}

/// Smallest time step (s) that a model's own stability limit allows (the Tait fluid's viscosity),
/// over all particles; infinite when no model has such a limit.
template <int D>
Real model_time_step_limit(const std::vector<Material>& materials, const std::vector<MaterialGroup>& groups,
                           const particles::ParticleSet<D>& p, Real h) {
  Real dt = std::numeric_limits<Real>::infinity();
  for (const MaterialGroup& group : groups) {
    std::visit(
        [&](const auto& params) {
          using Model = typename ModelOf<std::decay_t<decltype(params)>>::type;
          if constexpr (requires { Model::template max_time_step<D>(params, Mat<D>{}, h); }) {
            for (std::size_t i : group.particles)
              dt = std::min(dt, Model::template max_time_step<D>(params, p.deformation[i], h));
          }
        },
        materials[static_cast<std::size_t>(group.material)].params);
  }
  return dt;
}

/// Largest c_p + |v_p| (m/s).
template <int D>
Real max_wave_speed(const std::vector<Material>& materials, const std::vector<MaterialGroup>& groups,
                    const particles::ParticleSet<D>& p) {
  return fastest_particle(materials, groups, p).speed;
}

}  // namespace materia::materials
