// The contact verbs of the step: rigid velocities on the rigid fields' nodes, the contact pass with
// its bookkeeping (forces for contact.csv, energy, rigid-body reactions), and the rigid-body motion.
#pragma once
#include <sstream>
#include <utility>

#include "materia/boundary/penalty.hpp"
#include "materia/contact/multi_field.hpp"
#include "materia/materials/wave_speed.hpp"
#include "materia/parallel/exec.hpp"
#include "materia/solver/checks.hpp"
#include "materia/solver/simulation.hpp"
#include "materia/solver/step_context.hpp"

namespace materia::solver {

/// Write each rigid body's velocity at its nodes (m/s) into `velocity` of its field.
template <int D>
void set_rigid_velocities(Simulation<D>& sim, std::vector<Vec<D>> grid::Grid<D>::*velocity) {
  for (auto& f : sim.fields) {
    if (!f.is_rigid()) continue;
    const auto& r = sim.rigid_bodies[static_cast<std::size_t>(f.rigid)];
    auto& g = f.grid;
    auto& v = g.*velocity;
    const Index n = g.size();
    parallel::for_each(n, [&](Index k) {
      v[static_cast<std::size_t>(k)] = g.mass[static_cast<std::size_t>(k)] > 0
                                           ? r.velocity_at_point(g.geometry.node_position(g.node_ijk(k)))
                                           : Vec<D>{};
    });
  }
}

/// A warning, once per pair with a free body, when two rigid bodies first reach the same grid
/// nodes: there is no rigid-rigid contact, so they pass through each other.
template <int D>
void note_rigid_overlap(Simulation<D>& sim, const contact::ContactResult<D>& res) {
  const auto nr = sim.rigid_bodies.size();
  sim.rigid_pairs_met.resize(nr * nr);
  auto ra = static_cast<std::size_t>(sim.fields[static_cast<std::size_t>(res.rigid_a)].rigid);
  auto rb = static_cast<std::size_t>(sim.fields[static_cast<std::size_t>(res.rigid_b)].rigid);
  if (ra > rb) std::swap(ra, rb);
  if (sim.rigid_pairs_met[ra * nr + rb]) return;
  sim.rigid_pairs_met[ra * nr + rb] = 1;
  if (!sim.rigid_bodies[ra].free && !sim.rigid_bodies[rb].free) return;  // both follow their prescribed motion
  std::ostringstream m;
  m << "step " << sim.step + 1 << " (t = " << sim.time << " s): rigid bodies '" << sim.rigid_bodies[ra].name
    << "' and '" << sim.rigid_bodies[rb].name << "' reach the same grid nodes (" << res.rigid_overlap
    << " of them): materia has no contact between two rigid bodies, so they pass through each other; make one "
       "of them deformable (rigid = false) for contact";
  sim.warnings.push_back(m.str());
}

/// Which contact pass: MUSL's on the remapped velocities that give only the strain rate (applied,
/// not recorded); USF's on the mapped velocities at the step's start, which the grid update starts
/// from; the pass on the updated velocities at the end of every scheme.
enum class ContactPass { strain_rate_only, start_of_step, end_of_step };

/// The share of a pass's velocity change that reaches the particles' momentum. USF's start-of-step
/// change is in v_new, which PIC and APIC interpolate; FLIP adds v_new - v to the particle velocity,
/// where v already holds the change, so only the PIC part of the blend, 1 - flip_ratio, carries it.
template <int D>
Real momentum_share(const Simulation<D>& sim, ContactPass pass) {
  if (pass == ContactPass::strain_rate_only) return 0;
  if (pass == ContactPass::end_of_step) return 1;
  return sim.settings.transfer == transfer::Transfer::flip ? Real(1) - sim.settings.flip_ratio : Real(1);
}

/// The contact pass on `velocity`. The share of its change that reaches the particles' momentum
/// (momentum_share) is recorded: the contact forces go into the contact log (the contact nodes
/// counted by the end-of-step pass only), the energy removed into contact_loss, the work of
/// prescribed rigid bodies into external_work, and the reactions onto the rigid bodies (added to
/// their force and torque, zeroed by zero_rigid_reactions at the step's start).
template <int D>
void contact_pass(Simulation<D>& sim, std::vector<Vec<D>> grid::Grid<D>::*velocity, Real dt, ContactPass pass) {
  const auto res =
      contact::apply_contact<D>(sim.fields, sim.surfaces, sim.contact, velocity, dt, sim.rigid_bodies.size(),
                                sim.contact.logistic() ? &sim.logistic_fits : nullptr);
  if (res.rigid_overlap > 0 && pass == ContactPass::end_of_step) note_rigid_overlap(sim, res);
  const Real share = momentum_share(sim, pass);
  if (share == 0) return;
  sim.contact_loss += share * res.dissipated;
  auto& log = sim.contact_log.impulse;
  log.resize(res.pair.size());
  for (std::size_t k = 0; k < res.pair.size(); ++k) {
    log[k].normal += share * dt * res.pair[k].normal;
    log[k].tangential += share * dt * res.pair[k].tangential;
    if (pass == ContactPass::end_of_step) log[k].nodes += res.pair[k].nodes;
  }
  for (std::size_t r = 0; r < sim.rigid_bodies.size(); ++r) {
    auto& rb = sim.rigid_bodies[r];
    const Vec<D> force = share * res.rigid_force[r];
    rb.force += force;
    // Torque about the centre: sum (x_i - c) x f_i = sum x_i x f_i - c x sum f_i.
    rb.torque += share * res.rigid_torque[r] - contact::cross(contact::as_axial(rb.centre), contact::as_axial(force));
    if (!rb.free) sim.external_work += share * res.rigid_work[r];
  }
}

/// The contact reactions on the rigid bodies start each step at zero (contact_pass adds each
/// recorded pass's).
template <int D>
void zero_rigid_reactions(Simulation<D>& sim) {
  for (auto& rb : sim.rigid_bodies) {
    rb.force = Vec<D>{};
    rb.torque = decltype(rb.torque){};
  }
}

/// Move every rigid body and its particles over the step; the work of gravity on free bodies is
/// added to external_work. Throws RunError if a rigid particle leaves the grid.
template <int D>
void advance_rigid_bodies(Simulation<D>& sim, Real dt, const Vec<D>& gravity) {
  for (auto& rb : sim.rigid_bodies) {
    const auto& f = sim.fields[static_cast<std::size_t>(rb.field)];
    const Vec<D> v0 = rb.velocity;
    contact::advance_rigid_body<D>(rb, sim.particles, f.begin, f.end, sim.time, dt, gravity);
    if (rb.free) sim.external_work += dt * rb.mass * dot(gravity, Real(0.5) * (v0 + rb.velocity));
    for (std::size_t i = f.begin; i < f.end; ++i)
      if (particle_problem(sim.particles, i, sim.geometry()) != ParticleProblem::none) {
        report_particle_problem(sim, i);
      }
  }
}

/// The obstacles on the end-of-step velocities of every deformable field: the grid collider, or
/// the penalty springs' friction.
template <int D>
void collide_with_obstacles(Simulation<D>& sim) {
  if constexpr (D == 3) {
    const std::size_t no = sim.obstacles.size();
    auto& log = sim.contact_log;
    log.obstacle.resize(sim.fields.size() * no);
    for (std::size_t f = 0; f < sim.fields.size(); ++f) {
      if (sim.fields[f].is_rigid()) continue;
      for (std::size_t o = 0; o < no; ++o) {
        const auto& ob = sim.obstacles[o];
        auto& g = sim.fields[f].grid;
        const boundary::Collision c = ob.method == boundary::ObstacleMethod::grid
                                          ? boundary::collide_grid(ob, g, g.velocity_new)
                                          : boundary::penalty_friction(ob, ob.impulses[f], g, g.velocity_new);
        sim.contact_loss += c.removed;
        auto& q = log.obstacle[f * no + o];
        q.normal += c.normal;
        q.tangential += c.tangential;
        q.nodes += c.nodes;
      }
    }
  }
}

/// Put the particles that ended a step inside a grid-method obstacle back on its surface (the
/// penalty obstacles do it in their end-of-step pass).
template <int D>
void push_out_of_obstacles(Simulation<D>& sim) {
  if constexpr (D == 3) {
    const std::size_t no = sim.obstacles.size();
    auto& log = sim.contact_log;
    log.pushed.resize(sim.fields.size() * no);
    for (std::size_t f = 0; f < sim.fields.size(); ++f) {
      const auto& field = sim.fields[f];
      if (field.is_rigid()) continue;
      for (std::size_t o = 0; o < no; ++o) {
        if (sim.obstacles[o].method != boundary::ObstacleMethod::grid) continue;  // in find_penalty_contacts
        Real removed = 0;  // not booked: the grid collider already took the contact's energy
        log.pushed[f * no + o] += boundary::push_out(sim.obstacles[o], sim.particles, field.begin, field.end, removed);
      }
    }
  }
}

/// Whether any obstacle acts by its penalty force.
template <int D>
bool has_penalty_obstacles(const Simulation<D>& sim) {
  for (const auto& ob : sim.obstacles)
    if (ob.method == boundary::ObstacleMethod::penalty) return true;
  return false;
}

/// Calls fn(ob, o, f) for every penalty obstacle ob (index o) and deformable field f, with the
/// obstacle's per-field lists sized to the fields.
template <int D, class Fn>
void for_each_penalty_field(Simulation<D>& sim, Fn&& fn) {
  for (std::size_t o = 0; o < sim.obstacles.size(); ++o) {
    auto& ob = sim.obstacles[o];
    if (ob.method != boundary::ObstacleMethod::penalty) continue;
    ob.contacts.resize(sim.fields.size());
    ob.impulses.resize(sim.fields.size());
    for (std::size_t f = 0; f < sim.fields.size(); ++f)
      if (!sim.fields[f].is_rigid()) fn(ob, o, f);
  }
}

/// Record, per penalty obstacle and deformable field, the particles within reach of its springs
/// (boundary::find_penalty_contacts); at the end of a step (`end_of_step`) the particles that ended
/// inside are put back on the surface first, in the same pass.
template <int D, class S>
void find_penalty_contacts(Simulation<D>& sim, bool end_of_step) {
  if constexpr (D == 3) {
    const std::size_t no = sim.obstacles.size();
    auto& log = sim.contact_log;
    log.pushed.resize(sim.fields.size() * no);
    std::vector<Real> c0(sim.materials.size());
    for (std::size_t m = 0; m < c0.size(); ++m) c0[m] = materials::rest_wave_speed<D>(sim.materials[m]);
    auto wave_speed = [&](std::int32_t m) { return c0[static_cast<std::size_t>(m)]; };
    for_each_penalty_field(sim, [&](boundary::Obstacle& ob, std::size_t o, std::size_t f) {
      const auto& field = sim.fields[f];
      // The kinetic energy the push-out removes is not booked, as with the grid method:
      // dissipated_energy holds the friction work only (docs/output.md).
      const long pushed = boundary::find_penalty_contacts<S>(ob, sim.particles, field.begin, field.end, wave_speed,
                                                             end_of_step, ob.contacts[f]);
      log.pushed[f * no + o] += pushed;
      ob.pushed += pushed;
      ob.contacts_valid = true;
    });
  }
}

/// The penalty springs' forces on the grid of each deformable field, from the particles in reach at
/// the step's start (found at the end of the last step, or now on the first); each node's share of
/// their impulse is kept for the friction (collide_with_obstacles).
template <int D, class S>
void penalty_forces(Simulation<D>& sim, Real dt) {
  if constexpr (D == 3) {
    const std::size_t no = sim.obstacles.size();
    auto& log = sim.contact_log;
    log.obstacle.resize(sim.fields.size() * no);
    bool valid = true;
    for (const auto& ob : sim.obstacles)
      if (ob.method == boundary::ObstacleMethod::penalty) valid = valid && ob.contacts_valid;
    if (!valid) find_penalty_contacts<D, S>(sim, false);
    for_each_penalty_field(sim, [&](boundary::Obstacle& ob, std::size_t o, std::size_t f) {
      auto& q = log.obstacle[f * no + o];
      q.normal += boundary::deposit_penalty_forces<S>(ob.contacts[f], sim.fields[f].grid, dt, ob.impulses[f]);
      q.nodes += static_cast<long>(ob.contacts[f].size());
      ob.contacts_valid = false;  // the particles move in this step
    });
  }
}

/// The contact faces' springs on the grid of each deformable field, from the particles that touch
/// a face at the step's start (boundary/contact_walls.hpp); each node's share of their impulse is
/// kept for the friction (contact_wall_friction).
template <int D, class S>
void contact_wall_forces(Simulation<D>& sim, const StepContext<D>& c) {
  constexpr std::size_t nw = 2 * D;
  const std::size_t nf = sim.fields.size();
  std::vector<Real> c0(sim.materials.size());
  for (std::size_t m = 0; m < c0.size(); ++m) c0[m] = materials::rest_wave_speed<D>(sim.materials[m]);
  auto wave_speed = [&](std::int32_t m) { return c0[static_cast<std::size_t>(m)]; };
  sim.wall_shares.resize(nf);
  sim.contact_log.wall.resize(nf * nw);
  std::vector<boundary::WallSpring<D>> springs;
  for (std::size_t f = 0; f < nf; ++f) {
    auto& field = sim.fields[f];
    sim.wall_shares[f].clear();
    if (field.is_rigid()) continue;  // rigid bodies do not meet the walls
    springs.clear();
    boundary::find_wall_springs<D, S>(c.walls, sim.geometry(), sim.particles, field.begin, field.end, wave_speed,
                                      springs);
    std::array<Vec<D>, nw> impulse{};
    boundary::deposit_wall_springs<D, S>(springs, field.grid, c.dt, sim.wall_shares[f], impulse);
    for (std::size_t w = 0; w < nw; ++w) sim.contact_log.wall[f * nw + w].normal += impulse[w];
    for (const auto& s : springs) sim.contact_log.wall[f * nw + static_cast<std::size_t>(s.face)].nodes += 1;
  }
}

/// The contact faces' Coulomb friction on the end-of-step velocities of every deformable field.
template <int D>
void contact_wall_friction(Simulation<D>& sim, const StepContext<D>& c) {
  constexpr std::size_t nw = 2 * D;
  for (std::size_t f = 0; f < sim.fields.size() && f < sim.wall_shares.size(); ++f) {
    auto& g = sim.fields[f].grid;
    std::array<Vec<D>, nw> tangential{};
    sim.contact_loss += boundary::wall_friction(c.walls_new, sim.wall_shares[f], g, g.velocity_new, tangential);
    for (std::size_t w = 0; w < nw; ++w) sim.contact_log.wall[f * nw + w].tangential += tangential[w];
  }
}

}  // namespace materia::solver
