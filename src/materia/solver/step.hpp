// One explicit MPM step as a list of verbs; USF, USL and MUSL reorder the same verbs.
#pragma once
#include <algorithm>
#include <vector>

#include "materia/boundary/walls.hpp"
#include "materia/materials/update_stress.hpp"
#include "materia/solver/checks.hpp"
#include "materia/solver/grid_update.hpp"
#include "materia/transfer/g2p.hpp"

namespace materia::solver {

/// Advance the simulation by dt (s) with shape function S.
/// USL (Sulsky et al. 1994): stress updated after the grid solve, from the new grid velocity.
/// USF (Bardenhagen 2002): stress updated first, from the velocity mapped at the start of the step.
/// MUSL (Sulsky et al. 1995; Nairn 2003): particle velocities updated, momentum remapped to the
/// grid, and the stress updated from the remapped velocity.
template <int D, class S>
void step(Simulation<D>& sim, Real dt) {
  using transfer::Advect;
  using transfer::Deposit;
  auto& g = sim.grid;
  auto& p = sim.particles;
  const auto& set = sim.settings;
  const Vec<D> gravity = set.gravity_at(sim.time);
  // Wall velocities at the start and at the end of the step: the old grid velocity is constrained
  // with the first, the updated (and remapped) one with the second.
  const boundary::Walls<D> walls = sim.walls(sim.time), walls_new = sim.walls(sim.time + dt);
  const transfer::VelocityUpdate update{set.transfer, set.flip_ratio};
  const bool body = static_cast<bool>(sim.loads);
  if (body) sim.loads(sim.time, p);

  auto timed = [&](Kernel k, auto&& verb) {
    ScopedTimer t(sim.timers, k);
    verb();
  };
  timed(Kernel::sort, [&] { sort_particles(sim); });  // positions fixed until the last pass
  timed(Kernel::activate, [&] { grid::activate_blocks(sim.blocks, g, boundary::mirrored_faces(walls)); });
  // USF updates the stress between the two deposits; USL and MUSL deposit everything at once.
  const bool usf = set.scheme == transfer::Scheme::usf;
  std::size_t first_problem = no_problem;  // found by the fused USL pass
  bool checked = false;
  auto deposit = [&](Deposit what) {
    timed(Kernel::p2g, [&] { transfer::p2g<D, S>(p, sim.blocks, g, set.transfer, what, body); });
  };
  auto stress = [&] { timed(Kernel::stress, [&] { materials::update_stress(sim.materials, sim.groups, p, dt); }); };
  auto g2p_velocity = [&](Advect a) {
    timed(Kernel::g2p, [&] { transfer::g2p_velocity<D, S>(g, sim.blocks, p, update, dt, a); });
  };
  auto g2p_gradient = [&](Advect a) {
    timed(Kernel::g2p, [&] { transfer::g2p_velocity_gradient<D, S>(g, sim.blocks, p, set.transfer, dt, a); });
  };
  auto grid_solve = [&](auto&& verbs) { timed(Kernel::grid, verbs); };

  deposit(usf ? Deposit::momentum : Deposit::all);
  grid_solve([&] {
    boundary::fold_ghost_mass_momentum(walls, g, g.mass, g.momentum, &g.external_force, gravity);
    grid_velocities(g);
    boundary::apply_walls(walls, g, g.velocity);
  });
  if (usf) {
    g2p_gradient(Advect::none);
    stress();
    deposit(Deposit::force);
  }
  grid_solve([&] {
    boundary::fold_ghost_forces(walls, g, g.force, g.external_force);
    integrate_grid(g, gravity, set.damping, dt);
    boundary::apply_walls(walls_new, g, g.velocity_new);
    const GridWork work = grid_work(g, gravity, set.damping, dt);
    sim.external_work += work.external;
    sim.damping_loss += work.damping;
  });

  switch (set.scheme) {
    case transfer::Scheme::usf: g2p_velocity(Advect::position); break;
    case transfer::Scheme::usl:
      // G2P, and per chunk of 64 particles of a bin, while they are in cache, the stress update
      // (one dispatch per run of one material) and the particle checks.
      checked = true;
      timed(Kernel::g2p, [&] {
        std::vector<std::size_t> bad(sim.blocks.bins.size(), no_problem);
        auto stress_and_check = [&](const auto& bin, std::size_t j0, std::size_t j1) {
          const auto* order = sim.blocks.order.data();
          for (std::size_t j = j0; j < j1;) {
            const int m = p.material[order[j]];
            std::size_t e = j + 1;
            while (e < j1 && p.material[order[e]] == m) ++e;
            materials::update_stress_of(sim.materials[static_cast<std::size_t>(m)], p, order + j, e - j, dt);
            j = e;
          }
          std::size_t& first = bad[static_cast<std::size_t>(&bin - sim.blocks.bins.data())];
          for (std::size_t j = j0; j < j1; ++j)
            if (particle_problem(p, order[j], g.geometry) != ParticleProblem::none)
              first = std::min<std::size_t>(first, order[j]);
        };
        transfer::g2p_velocity<D, S>(g, sim.blocks, p, update, dt, Advect::position, stress_and_check);
        for (std::size_t b : bad) first_problem = std::min(first_problem, b);
      });
      break;
    case transfer::Scheme::musl:
      g2p_velocity(Advect::none);
      grid_solve([&] {
        std::fill(g.mass.begin(), g.mass.end(), Real(0));
        std::fill(g.momentum.begin(), g.momentum.end(), Vec<D>{});
      });
      deposit(Deposit::momentum);  // the fold needs the ghost mass again
      grid_solve([&] {
        boundary::fold_ghost_mass_momentum(walls_new, g, g.mass, g.momentum);
        grid_velocities(g);
        boundary::apply_walls(walls_new, g, g.velocity);
      });
      g2p_gradient(Advect::position);
      stress();
      break;
  }
  sim.time += dt;
  sim.step += 1;
  sim.last_dt = dt;
  if (checked)
    report_particle_problem(sim, first_problem);
  else
    timed(Kernel::check, [&] { check_particles(sim); });
}

/// The stable time step (s) from the time-step control at the current state.
template <int D>
Real stable_time_step(Simulation<D>& sim) {
  ScopedTimer timer(sim.timers, Kernel::time_step);
  const auto& c = sim.settings.time_step;
  if (c.mode == TimeStepMode::fixed) return c.value;
  const Real speed = materials::max_wave_speed(sim.materials, sim.groups, sim.particles);
  const Real h = sim.geometry().cell_size;
  Real dt = speed > 0 ? c.value * h / speed : c.max_dt;
  // Models with their own explicit limit (viscosity): dt <= cfl dt_model.
  const Real model_dt = materials::model_time_step_limit(sim.materials, sim.groups, sim.particles, h);
  if (std::isfinite(model_dt) && (c.value * model_dt < dt || dt <= 0)) dt = c.value * model_dt;
  if (c.max_dt > 0 && dt > c.max_dt) dt = c.max_dt;
  return dt;
}

}  // namespace materia::solver
