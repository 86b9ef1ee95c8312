// Two one-dimensional benchmark materials for which bar problems have closed-form solutions.
#pragma once
#include <cmath>

#include "materia/materials/model.hpp"

namespace materia::materials {

/// 1D material linear in F: first Piola stress P = E (F - 1), W = E/2 (F - 1)^2. The wave
/// equation is then linear in the displacement, so the bar solutions of verification/TARGETS.md
/// V1 and V3 are exact at any amplitude. Cauchy stress sigma = P F / J = P in 1D.
struct LinearInF {
  static constexpr const char* name = "linear_in_f";
  static constexpr const char* summary = "1D benchmark: P = E (F - 1)";
  struct Params {
    Real density = 0;         ///< kg/m^3
    Real youngs_modulus = 0;  ///< Pa, E
  };
  static constexpr bool one_dimensional = true;
  static constexpr Param<Params> params[] = {
      {"density", "kg/m^3", "reference density rho0", required, positive, &Params::density},
      {"youngs_modulus", "Pa", "E", required, positive, &Params::youngs_modulus},
  };
  template <int D>
  static void update(const Params& p, Real /*dt*/, PointState<D>& s) {
    static_assert(D == 1, "linear_in_f is one-dimensional");
    const Real F = s.F(0, 0);
    s.stress(0, 0) = p.youngs_modulus * (F - 1);
    s.strain_energy = s.volume0 * Real(0.5) * p.youngs_modulus * (F - 1) * (F - 1);
  }
  /// c = sqrt(E / rho0): the Lagrangian wave speed; in current length units c F.
  template <int D>
  static Real wave_speed(const Params& p, const Mat<D>& F) {
    return std::sqrt(p.youngs_modulus / p.density) * std::max(Real(1), std::abs(F(0, 0)));
  }
};

/// 1D Hencky material: Kirchhoff stress tau = E ln F, sigma = tau / F, W = E/2 (ln F)^2.
/// With it the single-point problem of verification/TARGETS.md V2 has a closed form.
struct Hencky1D {
  static constexpr const char* name = "hencky_1d";
  static constexpr const char* summary = "1D benchmark: Kirchhoff stress tau = E ln F";
  struct Params {
    Real density = 0;         ///< kg/m^3
    Real youngs_modulus = 0;  ///< Pa, E
  };
  static constexpr bool one_dimensional = true;
  static constexpr Param<Params> params[] = {
      {"density", "kg/m^3", "reference density rho0", required, positive, &Params::density},
      {"youngs_modulus", "Pa", "E", required, positive, &Params::youngs_modulus},
  };
  template <int D>
  static void update(const Params& p, Real /*dt*/, PointState<D>& s) {
    static_assert(D == 1, "hencky_1d is one-dimensional");
    const Real F = s.F(0, 0);
    const Real lf = std::log(F);
    s.stress(0, 0) = p.youngs_modulus * lf / F;
    s.strain_energy = s.volume0 * Real(0.5) * p.youngs_modulus * lf * lf;
  }
  /// c^2 = (1/rho0) dP/dF with P = E ln F / F: dP/dF = E (1 - ln F) / F^2 (bounded below by E/4).
  template <int D>
  static Real wave_speed(const Params& p, const Mat<D>& F) {
    const Real f = std::abs(F(0, 0));
    const Real dpdf = p.youngs_modulus * std::max(Real(1) - std::log(f), Real(0.25)) / (f * f);
    return std::sqrt(dpdf / p.density) * f;
  }
};

}  // namespace materia::materials
