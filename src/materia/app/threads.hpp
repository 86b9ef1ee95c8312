// How many OpenMP threads a run uses, and how the idle ones wait (docs/performance.md, "Threads
// and the wait policy": the measurements behind both defaults).
#pragma once
#include <cstddef>
#include <string>

namespace materia::app {

/// Particles per thread below which `materia run` uses fewer threads than cores by default.
inline constexpr std::size_t particles_per_thread = 50000;

/// First thing in main. libgomp reads its wait policy once, when it loads, and by default its idle
/// threads spin, which collapses a run when the cores are shared (two threads beside one busy
/// process: several times slower than one). A `materia run` whose environment sets neither
/// OMP_WAIT_POLICY nor GOMP_SPINCOUNT therefore executes itself again with OMP_WAIT_POLICY=passive.
/// Not under valgrind (whose tools would not follow the new image). Returns when nothing was
/// re-executed (or the exec failed, in which case the run goes on with libgomp's default).
void choose_wait_policy(int argc, char** argv);

/// The wait policy in effect and who chose it, e.g. "passive (materia's default)" or
/// "active (OMP_WAIT_POLICY)": for log.txt and run.json.
std::string wait_policy();

struct ThreadChoice {
  int threads;
  std::string why;  ///< "--threads", "OMP_NUM_THREADS", or the default's reason
};

/// The threads of a run of `particles` particles: --threads (requested > 0), else OMP_NUM_THREADS,
/// else one per `particles_per_thread` particles, at least one, at most one per available core.
ThreadChoice choose_threads(int requested, std::size_t particles);

}  // namespace materia::app
