// Weakly compressible Newtonian fluid: Tait equation of state plus viscosity.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "materia/core/vector_math.hpp"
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

  /// p = (K / gamma) (J^-gamma - 1) with J^-gamma = exp(-gamma ln J), from lj = ln J; T is Real
  /// or lanes (a particle per lane).
  template <class T>
  static T pressure_of_log(const Params& p, const T& lj) {
    return p.bulk_modulus / p.gamma * (exp_of(-p.gamma * lj) - Real(1));
  }

  /// W(J) = -(K/gamma) [(J^(1-gamma) - 1)/(1 - gamma) - (J - 1)] from J and lj = ln J, with
  /// (J^(1-gamma) - 1)/(1 - gamma) = expm1((1 - gamma) ln J)/(1 - gamma), so that gamma -> 1 (the
  /// scene's gamma = 1 is stored as 1 + 1e-9) keeps full precision instead of cancelling (limit:
  /// ln J). T is Real or lanes.
  template <class T>
  static T energy_density_of_log(const Params& p, const T& J, const T& lj) {
    const Real a = 1 - p.gamma;
    T integral = lj;
    if (a != 0) integral = expm1_of(a * lj) / a;
    return -(p.bulk_modulus / p.gamma) * (integral - (J - Real(1)));
  }

  static Real pressure(const Params& p, Real J) { return pressure_of_log(p, std::log(J)); }
  static Real energy_density(const Params& p, Real J) { return energy_density_of_log(p, J, std::log(J)); }

  /// The stress sigma = -p(J) I + 2 eta dev(D) (row-major D x D entries), the stored energy
  /// V0 W(J) and the viscous dissipation of the step added,
  ///   dissipated += V0 J dt 2 eta [dev(D) : dev(D) + (3 - d) (tr(D)/3)^2]
  /// (the second term the out-of-plane deviator in plane strain), from J = det F, lj = ln J and L.
  /// T is Real (one particle) or lanes (a particle per lane: the same operations in the same
  /// order; the vector exp and expm1 of core/vector_math.hpp).
  template <int D, class T>
  static void fluid_terms(const Params& p, const T& J, const T& lj, const T* L, const T& volume0, Real dt, T* sigma,
                          T& energy, T& dissipated) {
    T dev[D * D];
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) dev[i * D + j] = Real(0.5) * (L[i * D + j] + L[j * D + i]);
    T tr = dev[0];
    for (int i = 1; i < D; ++i) tr += dev[i * D + i];
    const T tr3 = tr / Real(3);
    for (int i = 0; i < D; ++i) dev[i * D + i] -= tr3;
    const T pr = pressure_of_log(p, lj);
    T dd = T{};  // dev(D) : dev(D)
    for (int e = 0; e < D * D; ++e) {
      sigma[e] = (2 * p.viscosity) * dev[e];
      dd += dev[e] * dev[e];
    }
    for (int i = 0; i < D; ++i) sigma[i * D + i] -= pr;
    energy = volume0 * energy_density_of_log(p, J, lj);
    if constexpr (D < 3) dd += Real(3 - D) * tr3 * tr3;
    dissipated += volume0 * J * dt * Real(2) * p.viscosity * dd;
  }

  template <int D>
  static void update(const Params& p, Real dt, PointState<D>& s) {
    const Real J = det(s.F);
    fluid_terms<D>(p, J, std::log(J), s.L.c.data(), s.volume0, dt, s.stress.c.data(), s.strain_energy,
                   s.dissipated_energy);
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

  /// The regularised deformation gradient F = J^(1/d) I (row-major D x D entries) from J = det F:
  /// only the volume change is kept. T is Real or lanes (the vector cube root in 3D).
  template <int D, class T>
  static void regularized(const T& J, T* F) {
    T s;
    if constexpr (D == 3)
      s = cbrt_of(J);
    else
      s = std::pow(J, Real(1) / D);
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) F[i * D + j] = s * (i == j ? Real(1) : Real(0));
  }

  /// Keep only the volume change: F = J^(1/d) I.
  template <int D>
  static void regularize(Mat<D>& F) {
    regularized<D>(det(F), F.c.data());
  }
};

}  // namespace materia::materials
