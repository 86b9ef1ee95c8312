// The two kinds of failure a user sees: bad input (exit code 2) and a failure during a run (exit 1).
#pragma once
#include <stdexcept>
#include <string>

namespace materia {

/// Bad input: a malformed scene, an unknown key, a bad command line. Exit code 2, no output.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failure during a run (NaN, particle leaving the grid, J <= 0, time step below its floor).
/// Exit code 1; the output written so far stays valid.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace materia
