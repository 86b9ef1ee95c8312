// One explicit MPM step: the scheme's verb list (step_usl.hpp, step_usf.hpp, step_musl.hpp).
#pragma once
#include "materia/solver/step_musl.hpp"
#include "materia/solver/step_usf.hpp"
#include "materia/solver/step_usl.hpp"
#include "materia/solver/time_step.hpp"

namespace materia::solver {

/// Advance the simulation by dt (s) with shape function S and the scene's scheme.
template <int D, class S>
void step(Simulation<D>& sim, Real dt) {
  switch (sim.settings.scheme) {
    case transfer::Scheme::usf: step_usf<D, S>(sim, dt); break;
    case transfer::Scheme::usl: step_usl<D, S>(sim, dt); break;
    case transfer::Scheme::musl: step_musl<D, S>(sim, dt); break;
  }
}

}  // namespace materia::solver
