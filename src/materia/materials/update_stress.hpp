// Stress update of every material group: one dispatch per group, then a loop over its particles.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "materia/core/prefetch.hpp"
#include "materia/core/vector_math.hpp"
#include "materia/materials/material.hpp"
#include "materia/particles/particle_set.hpp"

namespace materia::materials {

/// F = (I + dt L) F of particle i (and the Tait fluid's regularisation), L its velocity gradient
/// of the step.
template <class Model, int D>
inline void advance_deformation(particles::ParticleSet<D>& p, std::size_t i, const Mat<D>& L, Real dt) {
  // F_new = (I + dt L) F = F + dt L F, formed in registers (no matrix temporaries in memory).
  Mat<D>& F = p.deformation[i];
  Real f[D * D];
  for (int r = 0; r < D; ++r)
    for (int c = 0; c < D; ++c) {
      Real lf = 0;
      for (int k = 0; k < D; ++k) lf += L(r, k) * F(k, c);
      f[r * D + c] = F(r, c) + dt * lf;
    }
  for (int k = 0; k < D * D; ++k) F.c[static_cast<std::size_t>(k)] = f[k];
  if constexpr (std::is_same_v<Model, TaitFluid>) TaitFluid::regularize(F);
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

/// Models whose stress needs ln J: their update takes J and ln J, and the logs of a chunk of
/// particles are computed in one vectorised call (core/vector_math.hpp).
template <class Model, int D>
inline constexpr bool takes_log_of_j = requires(const typename Model::Params& p, PointState<D>& s) {
  Model::update_with_log(p, s, Real(1), Real(0));
};

/// Update the particles index[0 .. n) (all of one material m): one dispatch, then an inlined loop.
/// The velocity gradient of index[k] is gradients[k], or, without gradients, the particle's own
/// (ParticleSet::gradient).
template <int D, class I>
void update_stress_of(const Material& m, particles::ParticleSet<D>& p, const I* index, std::size_t n, Real dt,
                      const Mat<D>* gradients = nullptr) {
  auto gradient = [&](std::size_t k) -> const Mat<D>& {
    return gradients ? gradients[k] : p.gradient(static_cast<std::size_t>(index[k]));
  };
  std::visit(
      [&](const auto& params) {
        using Model = typename ModelOf<std::decay_t<decltype(params)>>::type;
        if constexpr (is_one_dimensional<Model> && D != 1) {
          // rejected when the scene loads
        } else if constexpr (takes_log_of_j<Model, D>) {
          constexpr std::size_t chunk = 64;  // a multiple of log_lanes
          alignas(64) Real J[chunk], lj[chunk];
          for (std::size_t c0 = 0; c0 < n; c0 += chunk) {
            const std::size_t len = std::min(chunk, n - c0);
            for (std::size_t k = 0; k < len; ++k) {
              const auto i = static_cast<std::size_t>(index[c0 + k]);
              if (c0 + k + 4 < n) {  // the state four particles ahead (core/prefetch.hpp)
                const auto ahead = static_cast<std::size_t>(index[c0 + k + 4]);
                prefetch_write(p.deformation[ahead]);
                prefetch_write(p.stress[ahead]);
              }
              advance_deformation<Model>(p, i, gradient(c0 + k), dt);
              J[k] = det(p.deformation[i]);
            }
            for (std::size_t k = len; k < chunk; ++k) J[k] = 1;
            log_array(J, lj, len);
            for (std::size_t k = 0; k < len; ++k) {
              PointState<D> s = point_state(p, static_cast<std::size_t>(index[c0 + k]), gradient(c0 + k));
              Model::update_with_log(params, s, J[k], lj[k]);
            }
          }
        } else {
          for (std::size_t k = 0; k < n; ++k)
            update_point<Model>(params, p, static_cast<std::size_t>(index[k]), gradient(k), dt);
        }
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
