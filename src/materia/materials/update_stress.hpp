// Stress update of every material group: one dispatch per group, then a loop over its particles.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "materia/materials/cpu/update_lanes.hpp"
#include "materia/materials/material.hpp"
#include "materia/materials/state_columns.hpp"
#include "materia/materials/update_point.hpp"
#include "materia/parallel/exec.hpp"
#include "materia/particles/particle_set.hpp"

namespace materia::materials {

/// Update the particles index[0 .. n) (all of one material m): one dispatch, then an inlined loop.
/// The velocity gradient of index[k] is gradients[k], or, without gradients, the particle's own
/// (ParticleSet::gradient). A model that takes the lane update (cpu/update_lanes.hpp) takes N
/// particles at a time (update_lanes; N = lane_update_width unless a test asks for another): a run
/// of N consecutive particles (index[k + l] = index[k] + l, the usual case in bin order) in place,
/// the others gathered into a local block.
template <int D, class I, int N = lane_update_width>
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
        } else if constexpr (has_state<Model>) {
          update_points<Model>(params, p, index, n, dt, gradient);
        } else if constexpr (takes_lane_update<Model, D>) {
          constexpr std::size_t w = N;
          std::size_t done = 0;                 // index[0 .. done) updated
          auto gathered = [&](std::size_t e) {  // index[done .. e), N at a time
            for (; done < e; done += std::min(w, e - done))
              update_lanes_gathered<Model, N>(params, p, index + done, std::min(w, e - done), dt,
                                              [&](std::size_t l) -> const Mat<D>& { return gradient(done + l); });
          };
          for (std::size_t k = 0; k + w <= n;) {
            if (!consecutive<N>(index + k)) {
              ++k;
              continue;
            }
            gathered(k);
            const auto i = static_cast<std::size_t>(index[k]);
            if (k + 2 * w <= n)  // the next N particles' state (core/prefetch.hpp)
              for (std::size_t a = k + w; a < k + 2 * w; ++a) {
                prefetch_write(p.deformation[static_cast<std::size_t>(index[a])]);
                prefetch_write(p.stress[static_cast<std::size_t>(index[a])]);
              }
            update_lanes<Model, N>(params,
                                   {&p.deformation[i], &gradient(k), &p.volume0[i], &p.stress[i], &p.strain_energy[i],
                                    &p.dissipated_energy[i]},
                                   dt);
            k += w;
            done = k;
          }
          gathered(n);
        } else if constexpr (takes_log_of_j<Model, D>) {
          update_with_logs<Model>(params, p, index, n, dt, gradient);
        } else {
          update_points<Model>(params, p, index, n, dt, gradient);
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
    parallel::for_each((n + chunk - 1) / chunk, [&](std::ptrdiff_t q) {
      const std::ptrdiff_t c = q * chunk;
      update_stress_of(m, p, group.particles.data() + c, static_cast<std::size_t>(std::min(chunk, n - c)), dt);
    });
  }
}

}  // namespace materia::materials
