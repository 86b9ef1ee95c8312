// Artificial bulk viscosity of a composed solid: a pressure that spreads shocks over a few cells.
#pragma once
#include <algorithm>
#include <cmath>

#include "materia/materials/params.hpp"

namespace materia::materials {

/// Linear + quadratic artificial bulk viscosity, on in compression only (von Neumann & Richtmyer
/// 1950 quadratic, Landshoff 1955 linear; the form of Uintah and NairnMPM):
///   q = rho h |tr D| (A1 c + A2 h |tr D|)  when tr D < 0, else 0,
/// with rho = rho0 / J, c the bulk sound speed of the equation of state, tr D = tr L = dJ/dt / J and h
/// the grid's cell size. q adds to the pressure of the stress (sigma = s - (p + q) I). Its work per
/// reference volume over a step, -q (J_{n+1} - J_n) >= 0, heats the material (added to an equation
/// of state's internal energy) or goes into the dissipated energy.
struct Viscosity {
  enum class Work { heat, dissipated };
  bool on = false;
  Real linear = Real(0.2);     ///< -, A1
  Real quadratic = Real(2.0);  ///< -, A2
  Work work = Work::heat;
  Real length = 0;  ///< m, h: the grid's cell size (set when the scene loads)

  /// q (Pa) at density rho, bulk sound speed c and tr D (1/s).
  Real pressure(Real rho, Real c, Real trace_d) const {
    if (!on || !(trace_d < 0)) return 0;
    const Real rate = -trace_d;
    return rho * length * rate * (linear * c + quadratic * length * rate);
  }
};

}  // namespace materia::materials
