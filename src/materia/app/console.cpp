// Signals, clocks and build facts.
#include "materia/app/console.hpp"

#include <cmath>

#include <unistd.h>
#include <chrono>

#include <csignal>
#include <cstdio>

#include "materia/build_info.hpp"

namespace materia::app {

std::atomic<int> stop_signal{0};

namespace {
std::atomic<bool> graceful{false};

/// Before the run loop (set-up, the first files) a signal ends the process at once: nothing a user
/// needs is written yet. In the loop the first signal asks for a clean stop at the end of the step
/// (the final frame, run.json); a second one ends the process at once.
void on_signal(int sig) {  // C++ linkage: one handler per precision build
  if (!graceful.load() || stop_signal.load() != 0) _exit(128 + sig);
  stop_signal.store(sig);
}
}  // namespace

void stop_at_end_of_step() {
  graceful.store(true);
}

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

double wall_seconds() {
  using clock = std::chrono::steady_clock;
  static const auto start = clock::now();
  return std::chrono::duration<double>(clock::now() - start).count();
}

std::string format_duration(double s) {
  char buf[64];
  if (!(s >= 0) || !std::isfinite(s)) return "unknown";  // no rate yet, or the clock does not advance
  if (s >= 3600.0 * 1e5)
    std::snprintf(buf, sizeof buf, "%.3g h", s / 3600);  // beyond an int's seconds
  else if (s < 60)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm %02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh %02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) % 3600) / 60);
  return buf;
}

std::string version() {
  return MATERIA_VERSION;
}
std::string git_commit() {
  return MATERIA_GIT_COMMIT;
}
std::string build_type() {
  return MATERIA_BUILD_TYPE;
}
std::string compiler_flags() {
  return MATERIA_COMPILER_FLAGS;
}

}  // namespace materia::app
