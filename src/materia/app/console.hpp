// What the user sees: stderr messages (mirrored into log.txt), the live progress line, signals.
#pragma once
#include <atomic>
#include <string>

namespace materia::app {

/// Set by SIGINT / SIGTERM: the run stops at the end of the current step.
extern std::atomic<int> stop_signal;
/// SIGINT and SIGTERM end the process at once (exit 128 + signal) until stop_at_end_of_step() is
/// called; from then on the first one sets stop_signal, which the run loop reads after every step.
void install_signal_handlers();
void stop_at_end_of_step();

/// Seconds since an arbitrary start (monotonic).
double wall_seconds();

/// Human-readable duration "1h 02m", "3m 05s", "12.3 s".
std::string format_duration(double seconds);

/// Build facts for --version and run.json.
std::string version();
std::string git_commit();
std::string build_type();
std::string compiler_flags();

}  // namespace materia::app
