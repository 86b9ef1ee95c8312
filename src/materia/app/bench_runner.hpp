// The timed stepping loop of `materia bench` for one dimension: no output, one JSON result.
#pragma once
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <string>

#include "materia/app/runner.hpp"

namespace materia::app {

/// What one benchmark run measured.
struct BenchResult {
  std::size_t particles = 0;
  long steps = 0;
  double seconds = 0;             ///< wall time of the stepping loop only
  double bytes_per_particle = 0;  ///< peak resident memory / particles
  std::array<double, 3> mean_velocity{};
  double velocity_rms = 0;  ///< RMS of particle velocities about their mean
  KernelTimers timers;      ///< seconds per kernel of the stepping loop
};

/// Peak resident memory of this process (bytes).
inline double peak_resident_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;  // Linux reports KiB
}

template <int D, class S>
BenchResult bench_loop(const scene::Scene& sc, long steps) {
  auto sim = scene::build_simulation<D>(sc);
  BenchResult r;
  r.particles = sim->particles.size();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) solver::step<D, S>(*sim, solver::stable_time_step(*sim));
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = steps;
  r.timers = sim->timers;
  r.bytes_per_particle = peak_resident_bytes() / static_cast<double>(r.particles);
  // Moments of the particle velocities (all particles of the decks have the same mass).
  const auto& v = sim->particles.velocity;
  for (const auto& vi : v)
    for (int a = 0; a < D; ++a) r.mean_velocity[static_cast<std::size_t>(a)] += vi[a];
  for (auto& m : r.mean_velocity) m /= static_cast<double>(v.size());
  double s = 0;
  for (const auto& vi : v)
    for (int a = 0; a < D; ++a)
      s += (vi[a] - r.mean_velocity[static_cast<std::size_t>(a)]) *
           (vi[a] - r.mean_velocity[static_cast<std::size_t>(a)]);
  r.velocity_rms = std::sqrt(s / static_cast<double>(v.size()));
  return r;
}

template <int D>
BenchResult bench_dimension(const scene::Scene& sc, long steps) {
  return with_shape(sc.shape, [&]<class S>() { return bench_loop<D, S>(sc, steps); });
}

}  // namespace materia::app
