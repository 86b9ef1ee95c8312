// The plain reference stress update: every particle through its model's scalar update (no lanes,
// no batched logarithms, no threads), against which the fast update (update_stress.hpp) is checked.
#pragma once
#include "materia/materials/update_stress.hpp"

namespace materia::materials {

/// F = (I + dt L) F and the stress of every particle, one at a time, L_p read from
/// ParticleSet::gradient.
template <int D>
void update_stress_reference(const std::vector<Material>& materials, const std::vector<MaterialGroup>& groups,
                             particles::ParticleSet<D>& p, Real dt) {
  for (const MaterialGroup& group : groups)
    std::visit(
        [&](const auto& params) {
          using Model = typename ModelOf<std::decay_t<decltype(params)>>::type;
          if constexpr (!(is_one_dimensional<Model> && D != 1)) {
            const std::size_t* index = group.particles.data();
            update_points<Model>(params, p, index, group.particles.size(), dt,
                                 [&](std::size_t k) -> const Mat<D>& { return p.gradient(index[k]); });
          }
        },
        materials[static_cast<std::size_t>(group.material)].params);
}

}  // namespace materia::materials
