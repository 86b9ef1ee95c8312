// Compressible neo-Hookean hyperelasticity.
#pragma once
#include <algorithm>
#include <cmath>

#include "materia/materials/elastic_constants.hpp"
#include "materia/materials/model.hpp"
#include "materia/materials/point_state.hpp"

namespace materia::materials {

/// Compressible neo-Hookean solid (Bonet & Wood 2008, eq. 6.28):
///   W = mu/2 (tr(F^T F) - 3) - mu ln J + lambda/2 (ln J)^2
///   tau = J sigma = mu (F F^T - I) + lambda ln(J) I.
/// 2D is plane strain (F_zz = 1, so tr(C) gains 1); 1D is uniaxial strain.
struct NeoHookean {
  static constexpr const char* name = "neo_hookean";
  struct Params {
    Real density = 0;  ///< kg/m^3
    Real lambda = 0;   ///< Pa
    Real mu = 0;       ///< Pa
  };
  static constexpr const char* summary = "compressible neo-Hookean: tau = mu (F F^T - I) + lambda ln(J) I";
  static constexpr auto params = isotropic_elastic_keys<Params>();
  static Params read(const ParamSource& src) { return read_isotropic_elastic<Params>(src, params); }

  /// Stored energy per unit reference volume W(F) (J/m^3).
  template <int D>
  static Real energy_density(const Params& p, const Mat<D>& F) {
    const Real lj = std::log(det(F));
    const Real trc = ddot(F, F) + (3 - D);  // out-of-plane stretches are 1
    return Real(0.5) * p.mu * (trc - 3) - p.mu * lj + Real(0.5) * p.lambda * lj * lj;
  }

  /// Cauchy stress sigma = tau / J.
  template <int D>
  static Mat<D> cauchy(const Params& p, const Mat<D>& F) {
    const Real J = det(F);
    Mat<D> tau = p.mu * (F * transpose(F) - Mat<D>::identity());
    const Real lj = p.lambda * std::log(J);
    for (int i = 0; i < D; ++i) tau(i, i) += lj;
    return (Real(1) / J) * tau;
  }

  /// sigma_ij = (mu (b_ij - d_ij) + lambda ln J d_ij) / J with the symmetric b = F F^T formed once
  /// (the same values as cauchy()), and the stored energy V0 W, from F (row-major, D x D entries),
  /// J = det F and lj = ln J; sigma gets the D (D + 1) / 2 entries i <= j row by row. T is Real
  /// (one particle) or Lanes8 (eight, a particle per lane: the same operations in the same order).
  template <int D, class T>
  static void stress_terms(const Params& p, const T* F, const T& J, const T& lj, const T& volume0, T* sigma,
                           T& energy) {
    const T inv_j = Real(1) / J;
    const T mu_j = p.mu * inv_j;
    const T diag = (p.lambda * lj - p.mu) * inv_j;
    T trc = T{} + Real(3 - D);
    int n = 0;
    for (int i = 0; i < D; ++i)
      for (int j = i; j < D; ++j) {
        T b = T{};
        for (int k = 0; k < D; ++k) b += F[i * D + k] * F[j * D + k];
        sigma[n++] = mu_j * b + (i == j ? diag : T{});
        if (i == j) trc += b;
      }
    energy = volume0 * (Real(0.5) * p.mu * (trc - Real(3)) - p.mu * lj + Real(0.5) * p.lambda * lj * lj);
  }

  /// Stress and stored energy with J = det F and ln J given (the stress update computes the logs of
  /// a chunk of particles in one vector call).
  template <int D>
  static void update_with_log(const Params& p, PointState<D>& s, Real J, Real lj) {
    Real sigma[D * (D + 1) / 2];
    stress_terms<D>(p, s.F.c.data(), J, lj, s.volume0, sigma, s.strain_energy);
    int n = 0;
    for (int i = 0; i < D; ++i)
      for (int j = i; j < D; ++j, ++n) {
        s.stress(i, j) = sigma[n];
        s.stress(j, i) = sigma[n];
      }
  }

  template <int D>
  static void update(const Params& p, Real /*dt*/, PointState<D>& s) {
    const Real J = det(s.F);
    update_with_log(p, s, J, std::log(J));
  }

  /// Bound on the longitudinal wave speed in the current configuration (m/s). Along a principal
  /// stretch l, P = mu (l - 1/l) + lambda ln J / l gives rho0 c^2 = l^2 dP/dl
  ///   = lambda (1 - ln J) + mu (1 + l^2);
  /// l_max^2 is bounded by the largest Gershgorin row sum of b = F F^T (exact for a diagonal F),
  /// so at rest this is the P-wave speed sqrt((lambda + 2 mu) / rho0).
  template <int D>
  static Real wave_speed(const Params& p, const Mat<D>& F) {
    const Mat<D> b = F * transpose(F);
    Real stretch2 = 0;
    for (int i = 0; i < D; ++i) {
      Real row = 0;
      for (int j = 0; j < D; ++j) row += std::abs(b(i, j));
      stretch2 = std::max(stretch2, row);
    }
    const Real J = std::max(det(F), Real(1e-12));
    const Real rho0_c2 = std::max(p.lambda * (1 - std::log(J)), Real(0)) + p.mu * (1 + std::max(stretch2, Real(1)));
    return std::sqrt(rho0_c2 / p.density);
  }
};

}  // namespace materia::materials
