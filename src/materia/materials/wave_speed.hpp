// The wave speeds and time-step limits of the material groups (for the CFL condition).
#pragma once
#include <cmath>
#include <limits>
#include <vector>

#include "materia/materials/material.hpp"
#include "materia/particles/particle_set.hpp"

namespace materia::materials {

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

/// The longitudinal wave speed of material m at rest (m/s): its model's bound at F = I.
template <int D>
Real rest_wave_speed(const Material& m) {
  return std::visit(
      [](const auto& params) {
        using Model = typename ModelOf<std::decay_t<decltype(params)>>::type;
        if constexpr (is_one_dimensional<Model> && D != 1)
          return Real(0);
        else
          return Model::wave_speed(params, Mat<D>::identity());
      },
      m.params);
}

}  // namespace materia::materials
