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

void check_run_bounds(const scene::Scene& s, double dt0, double wave_speed, double stability_limit) {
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
  // Explicit MPM is unstable above a CFL number of 1: a fixed step past it blows up in a few steps.
  if (fixed && !s.settings.time_step.force && std::isfinite(stability_limit) && dt0 > stability_limit) {
    m << "[simulation] time_step: the fixed step " << dt0 << " s is above the stability limit " << stability_limit
      << " s at t = 0 (a CFL number of " << dt0 / stability_limit
      << ": h / (c + |v|) with the largest signal speed c + |v| = " << wave_speed
      << " m/s, or a model's own limit), so the run would blow up; take fixed <= " << stability_limit
      << " s, or a step that follows the state, time_step = { cfl = 0.3 }, or keep it with time_step = { fixed = "
      << dt0 << ", force = true }";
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

std::vector<std::string> time_step_warnings(const scene::Scene& s, double dt0) {
  std::vector<std::string> w;
  const bool fixed = s.settings.time_step.mode == solver::TimeStepMode::fixed;
  auto shorter = [&](const char* key, double every) {
    if (!(every > 0 && every < dt0 && every < s.settings.end_time)) return;
    std::ostringstream m;
    m.precision(4);
    m << "the " << (fixed ? "fixed" : "CFL") << " time step " << dt0 << " s" << (fixed ? "" : " (at t = 0)")
      << " is longer than [output] " << key << " = " << every
      << " s: every step is shortened to land on the output times, about " << count(s.settings.end_time / every)
      << " steps instead of " << count(s.settings.end_time / dt0);
    w.push_back(m.str());
  };
  shorter("every", s.output.every);
  if (!(s.output.every > 0 && s.output.every <= s.output.energy_every)) shorter("energy_every", s.output.energy_every);
  return w;
}

}  // namespace materia::app
