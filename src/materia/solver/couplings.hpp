// What acts on the grid and the particles beside the stress: multi-field contact, rigid bodies,
// mesh obstacles, penalty obstacles and contact walls. Each scheme calls these hook points at fixed places; each
// hook does nothing for what the scene does not have.
#pragma once
#include <vector>

#include "materia/contact/surface.hpp"
#include "materia/solver/contact_verbs.hpp"
#include "materia/solver/step_context.hpp"

namespace materia::solver {

/// The hook points of a step, in the order a scheme reaches them:
///   after_p2g            the deposits are on the grid (penalty and contact-wall springs, contact surfaces)
///   splits_grid_solve    whether anything acts between the grid velocities and their update
///   on_grid_velocity     the rigid fields' velocities at t (every scheme, after v_i = p_i / m_i)
///   on_strain_rate_velocity  contact on the velocities that give the strain rate (USF, recorded; MUSL)
///   after_grid_update    rigid velocities at t + dt, contact on v^new (recorded), mesh obstacles,
///                        contact-wall friction
///   end_of_step          the rigid bodies moved, mesh push-out, penalty contacts found again
template <int D, class S>
class Couplings {
 public:
  Couplings(const Simulation<D>& sim, const StepContext<D>& c)
      : contact_(sim.contact.multi_field()),
        penalty_(has_penalty_obstacles(sim)),
        obstacles_(!sim.obstacles.empty()),
        walls_(boundary::has_contact_walls(c.walls)) {}

  void after_p2g(Simulation<D>& sim, const StepContext<D>& c) const {
    if (penalty_) timed(sim, Kernel::contact, [&] { penalty_forces<D, S>(sim, c.dt); });
    if (walls_) timed(sim, Kernel::contact, [&] { contact_wall_forces<D, S>(sim, c); });
    if (contact_)
      timed(sim, Kernel::contact, [&] {
        zero_rigid_reactions(sim);
        sim.surfaces.resize(sim.fields.size());
        for (std::size_t k = 0; k < sim.fields.size(); ++k)
          contact::deposit_surface<D, S>(sim.particles, sim.fields[k], sim.contact.normal, sim.contact.compression,
                                         sim.surfaces[k]);
        if (sim.contact.logistic()) contact::fit_logistic<D, S>(sim.particles, sim.fields, sim.logistic_fits);
      });
  }

  /// Contact acts between the grid velocities and their update: the grid solve cannot be fused.
  bool splits_grid_solve() const { return contact_; }

  void on_grid_velocity(Simulation<D>& sim) const {
    timed(sim, Kernel::grid, [&] { set_rigid_velocities(sim, &grid::Grid<D>::velocity); });
  }

  /// Bardenhagen et al. (2000): contact on the mapped velocities too, which give the strain rate.
  /// In USF (`starts_update`) the grid update starts from these velocities, so the pass changes
  /// the particles' momentum (recorded by its share, contact_verbs.hpp); in MUSL it acts on the
  /// remapped velocities only.
  void on_strain_rate_velocity(Simulation<D>& sim, const StepContext<D>& c, bool starts_update) const {
    if (contact_)
      timed(sim, Kernel::contact, [&] {
        contact_pass(sim, &grid::Grid<D>::velocity, c.dt,
                     starts_update ? ContactPass::start_of_step : ContactPass::strain_rate_only);
      });
  }

  void after_grid_update(Simulation<D>& sim, const StepContext<D>& c) const {
    if (contact_) {
      timed(sim, Kernel::grid, [&] {
        // A prescribed body moves at V(t + dt) at the end of the step; a free one keeps V(t) until
        // the contact forces of this step move it (explicit coupling).
        for (auto& rb : sim.rigid_bodies)
          if (!rb.free) rb.velocity = rb.velocity_at(sim.time + c.dt);
        set_rigid_velocities(sim, &grid::Grid<D>::velocity_new);
      });
      timed(sim, Kernel::contact,
            [&] { contact_pass(sim, &grid::Grid<D>::velocity_new, c.dt, ContactPass::end_of_step); });
      timed(sim, Kernel::grid, [&] {
        each_deformable(sim, [&](auto& f) { boundary::apply_walls(c.walls_new, f.grid, f.grid.velocity_new); });
      });
    }
    if (obstacles_) timed(sim, Kernel::contact, [&] { collide_with_obstacles(sim); });
    if (walls_) timed(sim, Kernel::contact, [&] { contact_wall_friction(sim, c); });
  }

  void end_of_step(Simulation<D>& sim, const StepContext<D>& c) const {
    if (!sim.rigid_bodies.empty()) timed(sim, Kernel::contact, [&] { advance_rigid_bodies(sim, c.dt, c.gravity); });
    if (obstacles_) timed(sim, Kernel::contact, [&] { push_out_of_obstacles(sim); });
    if (penalty_) timed(sim, Kernel::contact, [&] { find_penalty_contacts<D, S>(sim, true); });
  }

 private:
  bool contact_, penalty_, obstacles_, walls_;
};

}  // namespace materia::solver
