// What `check` and `run` refuse before anything is written: a scene whose clock cannot advance, or
// whose step, frame or energy-row count to the end passes its [limits].
#pragma once
#include <string>
#include <vector>

#include "materia/scene/scene.hpp"

namespace materia::app {

/// Throws InputError (exit 2, the reason and the key to change) when the time step at t = 0, dt0
/// (s), is not positive or is below the clock's resolution at end_time, when a fixed step exceeds
/// the stability limit at t = 0 (s, solver::stability_limit) without time_step.force, or when
/// end_time / dt0, the frames of output.every or the rows of output.energy_every exceed
/// scene.limits. `wave_speed` (m/s) is the largest c + |v| at t = 0, named in the messages.
void check_run_bounds(const scene::Scene& s, double dt0, double wave_speed, double stability_limit);

/// Warnings on the time step at t = 0, dt0 (s): an output interval shorter than it, which shortens
/// every step to land on the frames or energy rows.
std::vector<std::string> time_step_warnings(const scene::Scene& s, double dt0);

}  // namespace materia::app
