// The time step: the CFL condition on the fastest signal, the models' own limits, the cap.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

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
  // Gravity alone moves a body at rest by g dt^2 / 2 in a step: dt <= cfl sqrt(h / |g|) keeps that
  // within cfl^2 h / 2 (it binds only where c < sqrt(g h), a body of almost no stiffness).
  const Real g = norm(sim.settings.gravity);
  if (g > 0 && dt > c.value * std::sqrt(h / g)) dt = c.value * std::sqrt(h / g);
  if (c.max_dt > 0 && dt > c.max_dt) dt = c.max_dt;
  return dt;
}

/// The explicit stability limit (s) at the current state, whatever the time-step control: the
/// step at a CFL number of 1, min(h / max(c + |v|), dt_model); infinite where nothing bounds it
/// (every body rigid and at rest). A fixed step above it is refused at check (app/run_bounds.cpp).
template <int D>
Real stability_limit(Simulation<D>& sim) {
  Real speed = materials::max_wave_speed(sim.materials, sim.groups, sim.particles);
  for (const auto& rb : sim.rigid_bodies) speed = std::max(speed, rb.max_speed());
  const Real h = sim.geometry().cell_size;
  const Real model_dt = materials::model_time_step_limit(sim.materials, sim.groups, sim.particles, h);
  const Real wave_dt = speed > 0 ? h / speed : std::numeric_limits<Real>::infinity();
  return std::min(wave_dt, std::isfinite(model_dt) ? model_dt : std::numeric_limits<Real>::infinity());
}

}  // namespace materia::solver
