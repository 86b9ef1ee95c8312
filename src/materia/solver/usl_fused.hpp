// USL's last pass: G2P, and per chunk of 64 particles of a bin, while they are in cache, the
// stress update (one dispatch per run of one material) and the particle checks.
#pragma once
#include <algorithm>
#include <vector>

#include "materia/core/prefetch.hpp"
#include "materia/solver/verbs.hpp"

namespace materia::solver {

/// The stress update and the checks of a chunk [j0, j1) of a field's bin, with the chunk's
/// velocity gradients L (L[j - j0]; null with MLS, whose L_p is the affine matrix C_p). The first
/// invalid particle of each bin is kept in `first[bin]`.
template <int D>
struct StressAndCheck {
  Simulation<D>& sim;
  grid::VelocityField<D>& field;
  Real dt;
  Vec<D> upper;
  std::vector<std::size_t>& first;

  template <class Bin>
  void operator()(const Bin& bin, std::size_t j0, std::size_t j1, const Mat<D>* L) const {
    auto& p = sim.particles;
    const auto* order = field.blocks.order.data();
    for (std::size_t j = j0; j < j1;) {
      const int m = p.material[order[j]];
      std::size_t e = j + 1;
      while (e < j1 && p.material[order[e]] == m) ++e;
      materials::update_stress_of(sim.materials[static_cast<std::size_t>(m)], p, order + j, e - j, dt,
                                  L ? L + (j - j0) : nullptr);
      j = e;
    }
    std::size_t& f = first[static_cast<std::size_t>(&bin - field.blocks.bins.data())];
    if (!particles_are_valid(p, order + j0, j1 - j0, field.grid.geometry, upper))
      for (std::size_t j = j0; j < j1; ++j)
        if (!particle_is_valid(p, order[j], field.grid.geometry, upper)) f = std::min<std::size_t>(f, order[j]);
  }
};

/// G2P of velocity and position with the stress update and the checks fused in; returns the
/// smallest index of an invalid particle (no_problem if none).
template <int D, class S>
std::size_t g2p_stress_and_check(Simulation<D>& sim, const StepContext<D>& c) {
  std::size_t first_problem = no_problem;
  if (reference_kernels(sim)) {  // the three passes one after the other, plainly
    g2p_velocity<D, S>(sim, c, transfer::Advect::position);
    update_stress(sim, c);
    check_all_particles(sim);  // throws for the first invalid particle, as USF and MUSL
    return no_problem;
  }
  timed(sim, Kernel::g2p, [&] {
    each_deformable(sim, [&](auto& f) {
      std::vector<std::size_t> first(f.blocks.bins.size(), no_problem);
      const StressAndCheck<D> stress_and_check{sim, f, c.dt, f.grid.geometry.upper(), first};
      auto& p = sim.particles;
      auto state_ahead = [&](std::size_t n) {  // what the stress update reads and writes
        prefetch_write(p.deformation[n]);
        prefetch_write(p.stress[n]);
      };
      transfer::g2p_velocity<D, S>(f.grid, f.blocks, p, c.update, c.dt, transfer::Advect::position, stress_and_check,
                                   state_ahead);
      for (std::size_t b : first) first_problem = std::min(first_problem, b);
    });
  });
  return first_problem;
}

}  // namespace materia::solver
