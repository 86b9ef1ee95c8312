// Thread count and OpenMP wait policy of `materia run` (app/threads.hpp).
#include "materia/app/threads.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace materia::app {

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

constexpr const char* chosen_marker = "MATERIA_CHOSE_WAIT_POLICY";

bool under_valgrind() {
  const char* p = env("LD_PRELOAD");
  return p && std::strstr(p, "vgpreload") != nullptr;
}

}  // namespace

void choose_wait_policy(int argc, char** argv) {
  if (env("OMP_WAIT_POLICY") || env("GOMP_SPINCOUNT") || under_valgrind()) return;
  bool is_run = false;
  for (int i = 1; i < argc && !is_run; ++i) is_run = std::strcmp(argv[i], "run") == 0;
  if (!is_run) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 1) != 0 || setenv(chosen_marker, "1", 1) != 0) return;
  execv("/proc/self/exe", argv);
  // The exec failed (no /proc): go on with the policy libgomp already read, and say so.
  unsetenv("OMP_WAIT_POLICY");
  unsetenv(chosen_marker);
}

std::string wait_policy() {
  const char* policy = env("OMP_WAIT_POLICY");
  if (policy && env(chosen_marker)) return std::string(policy) + " (materia's default)";
  if (policy) return std::string(policy) + " (OMP_WAIT_POLICY)";
  if (const char* spin = env("GOMP_SPINCOUNT")) return std::string("GOMP_SPINCOUNT=") + spin;
  return under_valgrind() ? "libgomp's default (under valgrind)" : "libgomp's default";
}

ThreadChoice choose_threads(int requested, std::size_t particles) {
  if (requested > 0) return {requested, "--threads"};
  if (env("OMP_NUM_THREADS")) return {omp_get_max_threads(), "OMP_NUM_THREADS"};
  const int cores = std::max(1, omp_get_num_procs());
  const std::size_t wanted = std::max<std::size_t>(1, particles / particles_per_thread);
  const int n = static_cast<int>(std::min<std::size_t>(wanted, static_cast<std::size_t>(cores)));
  return {n, "one per " + std::to_string(particles_per_thread) + " particles, at most one per core; " +
                 std::to_string(cores) + (cores == 1 ? " core" : " cores")};
}

}  // namespace materia::app
