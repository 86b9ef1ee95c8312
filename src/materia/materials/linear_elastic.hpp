// Small-strain isotropic linear elasticity with the objective Jaumann stress rate.
#pragma once
#include <cmath>

#include "materia/materials/elastic_constants.hpp"
#include "materia/materials/model.hpp"
#include "materia/materials/point_state.hpp"

namespace materia::materials {

/// Hypoelastic linear elastic solid:
///   d(sigma)/dt = lambda tr(D) I + 2 mu D + W sigma - sigma W   (Jaumann rate, e.g. Belytschko et al.
///   2014, sec. 5.4), D = sym(L), W = skew(L), so a rigid rotation leaves an unstressed body unstressed.
/// 2D is plane strain; 1D is uniaxial strain (lambda + 2 mu = E for nu = 0).
struct LinearElastic {
  static constexpr const char* name = "linear_elastic";
  struct Params {
    Real density = 0;  ///< kg/m^3, rho0
    Real lambda = 0;   ///< Pa, first Lame parameter
    Real mu = 0;       ///< Pa, shear modulus
  };
  static constexpr const char* summary = "small-strain isotropic elasticity, Jaumann stress rate (objective)";
  static constexpr auto params = isotropic_elastic_keys<Params>();
  static Params read(const ParamSource& src) { return read_isotropic_elastic<Params>(src, params); }

  /// One step of the Jaumann rate, entry by entry (row-major D x D arrays):
  ///   sigma_ij = old_ij + dt (lambda tr(D) delta_ij + 2 mu D_ij + (W old - old W)_ij),
  ///   D = (L + L^T) / 2, W = (L - L^T) / 2,
  /// and the stored energy by the stress power, trapezoidal in time (Belytschko et al. 2014,
  /// sec. 5.4): energy += V dt (old + sigma) / 2 : D, V = V0 det F the current volume (F already
  /// advanced). T is Real (one particle) or lanes (a particle per lane: the same operations in the
  /// same order).
  template <int D, class T>
  static void rate_terms(const Params& p, const T* L, const T* old, const T& volume, Real dt, T* sigma, T& energy) {
    T d[D * D], w[D * D];
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) {
        d[i * D + j] = Real(0.5) * (L[i * D + j] + L[j * D + i]);
        w[i * D + j] = Real(0.5) * (L[i * D + j] - L[j * D + i]);
      }
    T tr = d[0];
    for (int i = 1; i < D; ++i) tr += d[i * D + i];
    const T lambda_tr = p.lambda * tr;
    T power = T{};  // (old + sigma) : D
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) {
        T rate = (2 * p.mu) * d[i * D + j];
        for (int k = 0; k < D; ++k) rate += w[i * D + k] * old[k * D + j] - old[i * D + k] * w[k * D + j];
        if (i == j) rate += lambda_tr;
        sigma[i * D + j] = old[i * D + j] + dt * rate;
        power += (old[i * D + j] + sigma[i * D + j]) * d[i * D + j];
      }
    energy += volume * dt * Real(0.5) * power;
  }

  template <int D>
  static void update(const Params& p, Real dt, PointState<D>& s) {
    const Mat<D> old = s.stress;
    rate_terms<D>(p, s.L.c.data(), old.c.data(), s.volume0 * det(s.F), dt, s.stress.c.data(), s.strain_energy);
  }

  /// P-wave speed sqrt((lambda + 2 mu) / rho) (m/s), rho = rho0 / J.
  template <int D>
  static Real wave_speed(const Params& p, const Mat<D>& F) {
    return std::sqrt((p.lambda + 2 * p.mu) * det(F) / p.density);
  }
};

}  // namespace materia::materials
