// Refusals of scenes that would not end (app/run_bounds.hpp).
#include "materia/app/run_bounds.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "materia/core/error.hpp"

namespace materia::app {

namespace {
std::string count(double n) {
  std::ostringstream s;
  s.precision(3);
  s << n;
  return s.str();
}
}  // namespace

void check_run_bounds(const scene::Scene& s, double dt0, double wave_speed) {
  const double end = s.settings.end_time;
  const bool fixed = s.settings.time_step.mode == solver::TimeStepMode::fixed;
  std::ostringstream m;
  m.precision(4);
  m << s.path << ": ";
  if (!(dt0 > 0) || !std::isfinite(dt0)) {
    m << "[simulation] time_step: the time step is " << dt0 << " s, so the clock cannot advance";
    if (!(wave_speed > 0))
      m << ": no body gives a signal speed at t = 0 (every body is rigid and at rest, or has no material "
           "wave speed); give a fixed step, time_step = { fixed = ... }, or a cap, time_step = { cfl = 0.3, max = "
           "... }";
    throw InputError(m.str());
  }
  const double steps = end / dt0;
  if (steps > s.limits.steps) {
    m << "[simulation] end_time = " << end << " s at a time step of " << dt0 << " s ("
      << (fixed ? "fixed" : "CFL, largest signal speed " + count(wave_speed) + " m/s") << ") is about " << count(steps)
      << " steps, more than limits.steps = " << count(s.limits.steps)
      << ": check the material constants (density, moduli, viscosity) and cell_size, or raise the bound with "
         "[limits] steps = ... (or --set limits.steps=...) if you mean it";
    throw InputError(m.str());
  }
  // The clock is a double: a step below its resolution at end_time would not move it.
  if (end + dt0 == end || dt0 < 4 * std::numeric_limits<double>::epsilon() * end) {
    m << "[simulation] time_step: the time step " << dt0
      << " s is below the resolution of the clock at end_time = " << end << " s (largest signal speed " << wave_speed
      << " m/s): check the material constants and cell_size";
    throw InputError(m.str());
  }
  if (s.output.every > 0 && end / s.output.every > s.limits.frames) {
    m << "[output] every = " << s.output.every << " s writes about " << count(end / s.output.every)
      << " particle files to end_time = " << end << " s, more than limits.frames = " << count(s.limits.frames)
      << ": choose a longer interval, or raise the bound with [limits] frames = ... if you mean it";
    throw InputError(m.str());
  }
  if (s.output.energy_every > 0 && end / s.output.energy_every > s.limits.energy_rows) {
    m << "[output] energy_every = " << s.output.energy_every << " s writes about " << count(end / s.output.energy_every)
      << " energy.csv rows to end_time = " << end
      << " s, more than limits.energy_rows = " << count(s.limits.energy_rows)
      << ": choose a longer interval (0 writes a row per step), or raise the bound with [limits] energy_rows = ...";
    throw InputError(m.str());
  }
}

}  // namespace materia::app
