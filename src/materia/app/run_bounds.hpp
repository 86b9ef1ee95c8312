// What `check` and `run` refuse before anything is written: a scene whose clock cannot advance, or
// whose step, frame or energy-row count to the end passes its [limits].
#pragma once
#include "materia/scene/scene.hpp"

namespace materia::app {

/// Throws InputError (exit 2, the reason and the key to change) when the time step at t = 0, dt0
/// (s), is not positive or is below the clock's resolution at end_time, or when end_time / dt0,
/// the frames of output.every or the rows of output.energy_every exceed scene.limits.
/// `wave_speed` (m/s) is the largest c + |v| at t = 0, named in the messages.
void check_run_bounds(const scene::Scene& s, double dt0, double wave_speed);

}  // namespace materia::app
