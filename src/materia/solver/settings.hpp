// Run-time settings of the explicit solver, all chosen outside the particle loops.
#pragma once
#include <array>

#include "materia/core/names.hpp"
#include "materia/core/vec.hpp"
#include "materia/transfer/transfer.hpp"

namespace materia::solver {

/// How the time step is chosen.
enum class TimeStepMode { fixed, cfl };

/// Time-step control: dt fixed, or dt = cfl h / max_p (c_p + |v_p|), capped at max_dt.
struct TimeStepControl {
  TimeStepMode mode = TimeStepMode::cfl;
  Real value = 0.3;    ///< the fixed dt (s) or the CFL number
  Real max_dt = 0;     ///< s, 0 = no cap
  Real min_dt = 0;     ///< s, floor below which the run stops; 0 = 1e-6 of the first step
  bool force = false;  ///< take a fixed dt even above the stability limit at t = 0
};

/// Which kernels run P2G, the grid update, G2P and the stress update: the fast CPU passes, or the
/// plain reference loops (transfer/reference/, the scalar stress update), which the fast ones are
/// checked against (tests/integration/reference_path_test.py).
enum class Kernels { fast, reference };
inline constexpr std::array<Named<Kernels>, 2> kernel_choices = {{
    {Kernels::fast, "fast", "the CPU passes in vector lanes, local grids and colours (the default)"},
    {Kernels::reference, "reference", "plain textbook loops, serial: to check the fast passes against"},
}};

/// Solver settings of a run.
template <int D>
struct Settings {
  transfer::Transfer transfer = transfer::Transfer::apic;
  transfer::Scheme scheme = transfer::Scheme::usl;
  Real flip_ratio = 0.99;  ///< FLIP share with transfer = flip
  Vec<D> gravity{};        ///< m/s^2
  Real gravity_ramp = 0;   ///< s over which gravity grows linearly from zero
  Real damping = 0;        ///< 1/s, grid velocity damping a -= damping v
  Real end_time = 0;       ///< s
  TimeStepControl time_step;
  Kernels kernels = Kernels::fast;

  /// Gravity at time t (m/s^2), ramped linearly over gravity_ramp.
  Vec<D> gravity_at(Real t) const {
    if (gravity_ramp > 0 && t < gravity_ramp) return (t / gravity_ramp) * gravity;
    return gravity;
  }
};

}  // namespace materia::solver
