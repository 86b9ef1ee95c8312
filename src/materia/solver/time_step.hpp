// The time step: the CFL condition on the fastest signal, the models' own limits, the cap.
#pragma once
#include <algorithm>
#include <cmath>

#include "materia/materials/wave_speed.hpp"
#include "materia/solver/simulation.hpp"

namespace materia::solver {

/// The stable time step (s) from the time-step control at the current state.
template <int D>
Real stable_time_step(Simulation<D>& sim) {
  ScopedTimer timer(sim.timers, Kernel::time_step);
  const auto& c = sim.settings.time_step;
  if (c.mode == TimeStepMode::fixed) return c.value;
  // The fastest signal: the particles' c + |v|, and the rigid bodies' surface speeds (a rigid body
  // crosses at most cfl cells per step too).
  Real speed = materials::max_wave_speed(sim.materials, sim.groups, sim.particles);
  for (const auto& rb : sim.rigid_bodies) speed = std::max(speed, rb.max_speed());
  const Real h = sim.geometry().cell_size;
  Real dt = speed > 0 ? c.value * h / speed : c.max_dt;
  // Models with their own explicit limit (viscosity): dt <= cfl dt_model.
  const Real model_dt = materials::model_time_step_limit(sim.materials, sim.groups, sim.particles, h);
  if (std::isfinite(model_dt) && (c.value * model_dt < dt || dt <= 0)) dt = c.value * model_dt;
  if (c.max_dt > 0 && dt > c.max_dt) dt = c.max_dt;
  return dt;
}

}  // namespace materia::solver
