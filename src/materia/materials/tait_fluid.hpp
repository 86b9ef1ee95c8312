// Weakly compressible Newtonian fluid: Tait equation of state plus viscosity.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "materia/materials/model.hpp"

namespace materia::materials {

/// Weakly compressible fluid (Monaghan 1994; Becker & Teschner 2007):
///   p = (K / gamma) [(rho / rho0)^gamma - 1],  rho / rho0 = 1 / J
///   sigma = -p I + 2 eta dev(D),  dev(D) = D - tr(D)/3 I.
/// Stored energy per reference volume W(J) = -int_1^J p dJ'
///   = -(K/gamma) [(J^(1-gamma) - 1)/(1 - gamma) - (J - 1)];
/// viscous dissipation rate per current volume 2 eta dev(D) : dev(D).
/// Only J matters: after each update F is reset to J^(1/d) I so it stays well conditioned.
struct TaitFluid {
  static constexpr const char* name = "tait_fluid";
  struct Params {
    Real density = 0;       ///< kg/m^3, rho0
    Real bulk_modulus = 0;  ///< Pa, K = rho0 c0^2
    Real gamma = 7;         ///< dimensionless exponent
    Real viscosity = 0;     ///< Pa s, dynamic viscosity eta
  };
  static constexpr const char* summary =
      "weakly compressible Newtonian fluid: p = (K/gamma)[(rho/rho0)^gamma - 1], sigma = -p I + 2 eta dev(D)";
  static constexpr Param<Params> params[] = {
      {"density", "kg/m^3", "rest density rho0", required, positive, &Params::density},
      {"bulk_modulus", "Pa", "K = rho0 c0^2", required, positive, &Params::bulk_modulus},
      {"gamma", "-", "Tait exponent", 7, {1, no_bound}, &Params::gamma},
      {"viscosity", "Pa s", "dynamic viscosity eta", 0, non_negative, &Params::viscosity},
  };
  static Params read(const ParamSource& src) {
    Params p = read_declared<Params>(src, params);
    if (p.gamma == 1) p.gamma = 1 + 1e-9;  // the energy formula's limit
    return p;
  }

  static Real pressure(const Params& p, Real J) { return p.bulk_modulus / p.gamma * (std::pow(J, -p.gamma) - 1); }

  static Real energy_density(const Params& p, Real J) {
    // (J^(1-gamma) - 1) / (1 - gamma) via expm1, so that gamma -> 1 (the scene's gamma = 1 is stored
    // as 1 + 1e-9) keeps full precision instead of cancelling (limit: ln J).
    const Real a = 1 - p.gamma, lj = std::log(J);
    const Real integral = a == 0 ? lj : std::expm1(a * lj) / a;
    return -(p.bulk_modulus / p.gamma) * (integral - (J - 1));
  }

  template <int D>
  static void update(const Params& p, Real dt, PointState<D>& s) {
    const Real J = det(s.F);
    const Mat<D> d = sym(s.L);
    Mat<D> dev = d;
    const Real tr3 = trace(d) / 3;
    for (int i = 0; i < D; ++i) dev(i, i) -= tr3;
    s.stress = (2 * p.viscosity) * dev;
    const Real pr = pressure(p, J);
    for (int i = 0; i < D; ++i) s.stress(i, i) -= pr;
    s.strain_energy = s.volume0 * energy_density(p, J);
    const Real dev_zz = (D < 3) ? tr3 : Real(0);  // the out-of-plane deviator in plane strain
    s.dissipated_energy += s.volume0 * J * dt * 2 * p.viscosity * (ddot(dev, dev) + (3 - D) * dev_zz * dev_zz);
  }

  /// Sound speed c = sqrt(dp/drho) = sqrt(K/rho0 (rho/rho0)^(gamma - 1)) (m/s).
  template <int D>
  static Real wave_speed(const Params& p, const Mat<D>& F) {
    const Real J = std::max(det(F), Real(1e-12));
    return std::sqrt(p.bulk_modulus / p.density * std::pow(J, 1 - p.gamma));
  }

  /// Viscous stability limit of explicit diffusion, dt <= rho h^2 / (2 d eta) (s), rho = rho0 / J;
  /// infinite without viscosity. The time-step control scales it by the CFL number.
  template <int D>
  static Real max_time_step(const Params& p, const Mat<D>& F, Real h) {
    if (p.viscosity <= 0) return std::numeric_limits<Real>::infinity();
    const Real rho = p.density / std::max(det(F), Real(1e-12));
    return rho * h * h / (2 * D * p.viscosity);
  }

  /// Keep only the volume change: F = J^(1/d) I.
  template <int D>
  static void regularize(Mat<D>& F) {
    const Real s = std::pow(det(F), Real(1) / D);
    F = s * Mat<D>::identity();
  }
};

}  // namespace materia::materials
