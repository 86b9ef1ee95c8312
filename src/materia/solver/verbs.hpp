// The verbs of a step (transfer/, grid update, stress), each over every velocity field it concerns
// and timed. The schemes (step_usl.hpp, step_usf.hpp, step_musl.hpp) are lists of these.
#pragma once
#include <algorithm>

#include "materia/materials/update_stress.hpp"
#include "materia/materials/update_stress_reference.hpp"
#include "materia/solver/checks.hpp"
#include "materia/solver/grid_update.hpp"
#include "materia/solver/step_context.hpp"
#include "materia/transfer/reference/g2p.hpp"
#include "materia/transfer/reference/p2g.hpp"

namespace materia::solver {

/// Body forces of the [[load]]s at the step's start, then the particles binned by grid block and
/// the blocks they reach activated (positions stay fixed until the last pass).
template <int D>
void bin_and_activate(Simulation<D>& sim, const StepContext<D>& c) {
  if (c.body_forces) sim.loads(sim.time, sim.particles);
  timed(sim, Kernel::sort, [&] { sort_particles(sim); });
  timed(sim, Kernel::activate,
        [&] { each_field(sim, [&](auto& f) { grid::activate_blocks(f.blocks, f.grid, c.mirrored); }); });
}

/// Whether this run takes the plain reference kernels (solver/settings.hpp).
template <int D>
bool reference_kernels(const Simulation<D>& sim) {
  return sim.settings.kernels == Kernels::reference;
}

/// P2G of `what` of every particle into field f, by the run's kernels.
template <int D, class S>
void p2g_into(Simulation<D>& sim, const StepContext<D>& c, grid::VelocityField<D>& f, transfer::Deposit what) {
  if (reference_kernels(sim))
    transfer::reference::p2g<D, S>(sim.particles, f.blocks, f.grid, sim.settings.transfer, what, c.body_forces);
  else
    transfer::p2g<D, S>(sim.particles, f.blocks, f.grid, sim.settings.transfer, what, c.body_forces);
}

/// P2G of `what` into every field (a rigid field takes momentum only, and no force pass).
template <int D, class S>
void deposit(Simulation<D>& sim, const StepContext<D>& c, transfer::Deposit what) {
  using transfer::Deposit;
  timed(sim, Kernel::p2g, [&] {
    each_field(sim, [&](auto& f) {
      if (f.is_rigid() && what == Deposit::force) return;
      p2g_into<D, S>(sim, c, f, f.is_rigid() ? Deposit::momentum : what);
    });
  });
}

/// v_i = p_i / m_i with the ghosts folded and the walls at t imposed.
template <int D>
void grid_velocities_from_momentum(Simulation<D>& sim, const StepContext<D>& c) {
  timed(sim, Kernel::grid, [&] {
    each_deformable(sim, [&](auto& f) {
      boundary::fold_ghost_mass_momentum(c.walls, f.grid, f.grid.mass, f.grid.momentum, &f.grid.external_force,
                                         c.gravity);
      solver::grid_velocities(f.grid);
      boundary::apply_walls(c.walls, f.grid, f.grid.velocity);
    });
  });
}

/// v_i^new = v_i + dt (f_i / m_i + g) with the force ghosts folded and the walls at t + dt imposed.
template <int D>
void grid_update_from_forces(Simulation<D>& sim, const StepContext<D>& c) {
  timed(sim, Kernel::grid, [&] {
    each_deformable(sim, [&](auto& f) {
      boundary::fold_ghost_forces(c.walls, f.grid, f.grid.force, f.grid.external_force);
      integrate_grid(f.grid, c.gravity, sim.settings.damping, c.dt);
      boundary::apply_walls(c.walls_new, f.grid, f.grid.velocity_new);
    });
  });
}

/// grid_velocities_from_momentum and grid_update_from_forces in one pass (one fold, one visit of the walls for both);
/// the same values where nothing acts between the two (grid_update.hpp).
template <int D>
void grid_solve_fused(Simulation<D>& sim, const StepContext<D>& c) {
  timed(sim, Kernel::grid, [&] {
    each_deformable(sim, [&](auto& f) {
      boundary::fold_ghosts(c.walls, f.grid, c.gravity);
      solver::grid_velocities_and_update(f.grid, c.gravity, sim.settings.damping, c.dt);
      boundary::apply_walls(c.walls, c.walls_new, f.grid, f.grid.velocity, f.grid.velocity_new);
    });
  });
}

/// The work of gravity and body forces and the damping loss of the step (midpoint rule).
template <int D>
void book_grid_work(Simulation<D>& sim, const StepContext<D>& c) {
  timed(sim, Kernel::grid, [&] {
    each_deformable(sim, [&](auto& f) {
      const GridWork work = grid_work(f.grid, c.gravity, sim.settings.damping, c.dt);
      sim.external_work += work.external;
      sim.damping_loss += work.damping;
    });
  });
}

/// G2P of the velocity (and the position, with Advect::position).
template <int D, class S>
void g2p_velocity(Simulation<D>& sim, const StepContext<D>& c, transfer::Advect a) {
  timed(sim, Kernel::g2p, [&] {
    each_deformable(sim, [&](auto& f) {
      if (reference_kernels(sim))
        transfer::reference::g2p_velocity<D, S>(f.grid, f.blocks, sim.particles, c.update, c.dt, a);
      else
        transfer::g2p_velocity<D, S>(f.grid, f.blocks, sim.particles, c.update, c.dt, a);
    });
  });
}

/// G2P of the velocity gradient L_p from the grid's (old) velocity.
template <int D, class S>
void g2p_velocity_gradient(Simulation<D>& sim, const StepContext<D>& c, transfer::Advect a) {
  timed(sim, Kernel::g2p, [&] {
    each_deformable(sim, [&](auto& f) {
      if (reference_kernels(sim))
        transfer::reference::g2p_velocity_gradient<D, S>(f.grid, f.blocks, sim.particles, sim.settings.transfer, c.dt,
                                                         a);
      else
        transfer::g2p_velocity_gradient<D, S>(f.grid, f.blocks, sim.particles, sim.settings.transfer, c.dt, a);
    });
  });
}

/// F = (I + dt L) F and the stress of every particle with its material's model.
template <int D>
void update_stress(Simulation<D>& sim, const StepContext<D>& c) {
  timed(sim, Kernel::stress, [&] {
    if (reference_kernels(sim))
      materials::update_stress_reference(sim.materials, sim.groups, sim.particles, c.dt);
    else
      materials::update_stress(sim.materials, sim.groups, sim.particles, c.dt);
  });
}

/// MUSL's remap: the updated particle momentum back to the grid, whose velocities (walls at t + dt)
/// then give the strain rate.
template <int D, class S>
void remap_momentum(Simulation<D>& sim, const StepContext<D>& c) {
  timed(sim, Kernel::grid, [&] {
    each_deformable(sim, [&](auto& f) {
      std::fill(f.grid.mass.begin(), f.grid.mass.end(), Real(0));
      std::fill(f.grid.momentum.begin(), f.grid.momentum.end(), Vec<D>{});
    });
  });
  timed(sim, Kernel::p2g, [&] {  // the fold needs the ghost mass again
    each_deformable(sim, [&](auto& f) { p2g_into<D, S>(sim, c, f, transfer::Deposit::momentum); });
  });
  timed(sim, Kernel::grid, [&] {
    each_deformable(sim, [&](auto& f) {
      boundary::fold_ghost_mass_momentum(c.walls_new, f.grid, f.grid.mass, f.grid.momentum);
      solver::grid_velocities(f.grid);
      boundary::apply_walls(c.walls_new, f.grid, f.grid.velocity);
    });
  });
}

/// The clock of the step that ended.
template <int D>
void advance_clock(Simulation<D>& sim, const StepContext<D>& c) {
  sim.time += c.dt;
  sim.step += 1;
  sim.last_dt = c.dt;
}

/// The particle checks (NaN, outside the grid, J <= 0) in a pass of their own (USF, MUSL; USL
/// checks in its fused G2P pass).
template <int D>
void check_all_particles(Simulation<D>& sim) {
  timed(sim, Kernel::check, [&] { check_particles(sim); });
}

}  // namespace materia::solver
