// The state of one run: grid, particles, materials, settings, time, and the energy accounts.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "materia/boundary/walls.hpp"
#include "materia/core/kernel_timers.hpp"
#include "materia/grid/grid.hpp"
#include "materia/grid/particle_blocks.hpp"
#include "materia/materials/material.hpp"
#include "materia/particles/particle_set.hpp"
#include "materia/solver/settings.hpp"

namespace materia::solver {

/// Everything a step reads and writes.
template <int D>
struct Simulation {
  explicit Simulation(const grid::GridGeometry<D>& g) : grid(g) {}

  grid::Grid<D> grid;
  particles::ParticleSet<D> particles;
  grid::ParticleBlocks<D> blocks;  ///< particles binned by grid block at the start of each step
  /// Steps between reorderings of the particle arrays by block (binning itself runs every step).
  long sort_interval = 16;
  KernelTimers timers;                  ///< wall time per kernel of the step
  std::vector<std::byte> sort_scratch;  ///< kept between reorderings
  std::vector<materials::Material> materials;
  std::vector<materials::MaterialGroup> groups;
  std::vector<std::string> body_names;
  Settings<D> settings;
  /// Fills particles.body_force (m/s^2) at time t (s); empty when the scene has no loads.
  std::function<void(Real, particles::ParticleSet<D>&)> loads;
  /// Face conditions at time t (wall velocities evaluated).
  std::function<boundary::Walls<D>(Real)> walls;

  Real time = 0;           ///< s
  long step = 0;           ///< steps taken
  Real last_dt = 0;        ///< s, the last step's dt
  Real external_work = 0;  ///< J, work of gravity and body forces so far
  Real damping_loss = 0;   ///< J, energy removed by velocity damping so far

  const grid::GridGeometry<D>& geometry() const { return grid.geometry; }
};

/// Group particles by material, in particle order (call after seeding or reordering).
template <int D>
std::vector<materials::MaterialGroup> group_by_material(const particles::ParticleSet<D>& p, std::size_t materials);

/// Bin the particles by grid block; every sort_interval steps also reorder the particle arrays in
/// block order (ids are kept; outputs are written in id order), so that each block's particles lie
/// contiguous in memory.
template <int D>
void sort_particles(Simulation<D>& sim) {
  grid::bin_particles(sim.geometry(), sim.particles.position, sim.blocks);
  if (sim.sort_interval <= 0 || sim.step % sim.sort_interval != 0) return;
  bool sorted = true;
  for (std::size_t j = 0; j < sim.blocks.order.size() && sorted; ++j) sorted = sim.blocks.order[j] == j;
  if (sorted) return;
  ScopedTimer t(sim.timers, Kernel::reorder);
  sim.particles.permute(sim.blocks.order, sim.sort_scratch);
  for (std::size_t j = 0; j < sim.blocks.order.size(); ++j) sim.blocks.order[j] = static_cast<std::uint32_t>(j);
  sim.groups = group_by_material(sim.particles, sim.materials.size());
}

template <int D>
std::vector<materials::MaterialGroup> group_by_material(const particles::ParticleSet<D>& p, std::size_t materials) {
  std::vector<materials::MaterialGroup> groups(materials);
  for (std::size_t m = 0; m < materials; ++m) groups[m].material = static_cast<int>(m);
  for (std::size_t i = 0; i < p.size(); ++i) groups[static_cast<std::size_t>(p.material[i])].particles.push_back(i);
  std::erase_if(groups, [](const auto& g) { return g.particles.empty(); });
  return groups;
}

}  // namespace materia::solver
