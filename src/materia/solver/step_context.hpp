// What every verb of one step reads: the step size, gravity, the wall conditions at the step's start
// and end, and the velocity update of the transfer.
#pragma once
#include <vector>

#include "materia/boundary/walls.hpp"
#include "materia/solver/simulation.hpp"
#include "materia/transfer/g2p.hpp"

namespace materia::solver {

template <int D>
struct StepContext {
  Real dt = 0;                          ///< s
  Vec<D> gravity{};                     ///< m/s^2 at the step's start
  boundary::Walls<D> walls, walls_new;  ///< face conditions at t and t + dt
  std::vector<int> mirrored;            ///< faces whose ghosts mirror the interior (activation)
  transfer::VelocityUpdate update;
  bool body_forces = false;  ///< the scene has [[load]]s (particles.body_force is filled)
};

/// The context of the step from t to t + dt. The old grid velocity is constrained with the walls
/// at t, the updated (and remapped) one with those at t + dt.
template <int D>
StepContext<D> begin_step(const Simulation<D>& sim, Real dt) {
  const auto& set = sim.settings;
  StepContext<D> c{dt,
                   set.gravity_at(sim.time),
                   sim.walls(sim.time),
                   sim.walls(sim.time + dt),
                   {},
                   transfer::VelocityUpdate{set.transfer, set.flip_ratio},
                   static_cast<bool>(sim.loads)};
  c.mirrored = boundary::mirrored_faces(c.walls);
  return c;
}

/// Run `verb` with the wall time booked to kernel k.
template <int D, class Verb>
void timed(Simulation<D>& sim, Kernel k, Verb&& verb) {
  ScopedTimer t(sim.timers, k);
  verb();
}

/// `verb(field)` for every velocity field, or for the deformable ones (rigid fields carry the rigid
/// motion and take no stress, G2P or walls).
template <int D, class Verb>
void each_field(Simulation<D>& sim, Verb&& verb) {
  for (auto& f : sim.fields) verb(f);
}
template <int D, class Verb>
void each_deformable(Simulation<D>& sim, Verb&& verb) {
  for (auto& f : sim.fields)
    if (!f.is_rigid()) verb(f);
}

}  // namespace materia::solver
