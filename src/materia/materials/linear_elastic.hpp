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

  template <int D>
  static void update(const Params& p, Real dt, PointState<D>& s) {
    const Mat<D> d = sym(s.L), w = skew(s.L);
    const Mat<D> old = s.stress;
    Mat<D> rate = (2 * p.mu) * d + w * old - old * w;
    const Real tr = trace(d);
    for (int i = 0; i < D; ++i) rate(i, i) += p.lambda * tr;
    s.stress = old + dt * rate;
    // Stored energy by the stress power, trapezoidal in time: dW = V (sigma : D) dt.
    const Real volume = s.volume0 * det(s.F);
    s.strain_energy += volume * dt * Real(0.5) * ddot(old + s.stress, d);
  }

  /// P-wave speed sqrt((lambda + 2 mu) / rho) (m/s), rho = rho0 / J.
  template <int D>
  static Real wave_speed(const Params& p, const Mat<D>& F) {
    return std::sqrt((p.lambda + 2 * p.mu) * det(F) / p.density);
  }
};

}  // namespace materia::materials
