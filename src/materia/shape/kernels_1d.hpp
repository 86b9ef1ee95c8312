// One-dimensional shape functions and their derivatives, in grid units (xi = (x - origin) / h).
// Each fills `width` weights for the nodes base .. base + width - 1 and d(weight)/d(xi).
// `base_shift`: the stencil base is fixed by the cell floor(xi - base_shift), so particles in one
// such cell share their stencil (binning and the grouped G2P use it; grid/particle_blocks.hpp).
#pragma once
#include <algorithm>
#include <cmath>

#include "materia/core/types.hpp"

namespace materia::shape {

/// Linear hat function N(u) = 1 - |u| on |u| < 1.
struct Linear {
  static constexpr int width = 2;
  static constexpr const char* name = "linear";
  static constexpr Real base_shift = 0;
  /// lp: particle half-length in cells (unused).
  static void weights(Real xi, Real /*lp*/, int& base, Real* w, Real* dw) {
    base = base_of(xi);
    weights_of_fraction(xi - base, w, dw);
  }
  /// The stencil base: the node below xi.
  static int base_of(Real xi) { return static_cast<int>(std::floor(xi - base_shift)); }
  /// The weights from f = xi - base in [0, 1), for a Real or a vector of them (transfer/cpu/group_sums.hpp).
  template <class T>
  static void weights_of_fraction(T f, T* w, T* dw) {
    w[0] = Real(1) - f;
    w[1] = f;
    dw[0] = T{} - Real(1);
    dw[1] = T{} + Real(1);
  }
};

/// Uniform GIMP (Bardenhagen & Kober 2004, eq. for the uGIMP weight), particle half-length lp
/// (cells, lp <= 1/2) held constant. d = xi_p - i:
///   |d| < lp:            S = 1 - (d^2 + lp^2) / (2 lp)
///   lp <= |d| < 1 - lp:  S = 1 - |d|
///   1 - lp <= |d| < 1 + lp: S = (1 + lp - |d|)^2 / (4 lp)
struct Gimp {
  static constexpr int width = 3;
  static constexpr const char* name = "gimp";
  static constexpr Real base_shift = Real(0.5);
  static void weights(Real xi, Real lp, int& base, Real* w, Real* dw) {
    base = static_cast<int>(std::floor(xi - base_shift));
    for (int k = 0; k < width; ++k) {
      const Real d = xi - (base + k);
      const Real a = std::abs(d);
      const Real s = d < 0 ? Real(-1) : Real(1);
      if (a < lp) {
        w[k] = 1 - (d * d + lp * lp) / (2 * lp);
        dw[k] = -d / lp;
      } else if (a < 1 - lp) {
        w[k] = 1 - a;
        dw[k] = -s;
      } else if (a < 1 + lp) {
        const Real r = 1 + lp - a;
        w[k] = r * r / (4 * lp);
        dw[k] = -s * r / (2 * lp);
      } else {
        w[k] = 0;
        dw[k] = 0;
      }
    }
  }
};

/// Contiguous-particle GIMP (cpGIMP; Bardenhagen & Kober 2004, Wallstedt & Guilkey 2008): the GIMP
/// weight, the hat function averaged over the particle's domain [x_p - lp, x_p + lp],
///   S(d) = [Phi(d + lp) - Phi(d - lp)] / (2 lp),  dS/dd = [N(d + lp) - N(d - lp)] / (2 lp),
/// Phi the antiderivative of the hat N, written for any lp <= 1 cell, because here the half-length
/// follows the deformation (lp_a = lp0 |F e_a|, see transfer::particle_domain), so the particle
/// domains keep tiling the body as it stretches.
struct CpGimp {
  static constexpr int width = 4;
  static constexpr const char* name = "cpgimp";
  static constexpr Real base_shift = 0;  // base floor(xi) - 1
  /// Largest half-length (cells) the 4-node stencil holds.
  static constexpr Real max_half_length = 1;
  static Real hat(Real u) { return std::max(Real(0), 1 - std::abs(u)); }
  static Real hat_integral(Real u) {
    if (u <= -1) return 0;
    if (u <= 0) return Real(0.5) * (1 + u) * (1 + u);
    if (u < 1) return 1 - Real(0.5) * (1 - u) * (1 - u);
    return 1;
  }
  static void weights(Real xi, Real lp, int& base, Real* w, Real* dw) {
    base = static_cast<int>(std::floor(xi)) - 1;
    const Real inv = 1 / (2 * lp);
    for (int k = 0; k < width; ++k) {
      const Real d = xi - (base + k);
      w[k] = (hat_integral(d + lp) - hat_integral(d - lp)) * inv;
      dw[k] = (hat(d + lp) - hat(d - lp)) * inv;
    }
  }
};

/// Quadratic B-spline: N(u) = 3/4 - u^2 (|u| < 1/2), (3/2 - |u|)^2 / 2 (1/2 <= |u| < 3/2).
struct BSpline2 {
  static constexpr int width = 3;
  static constexpr const char* name = "bspline2";
  static constexpr Real base_shift = Real(0.5);
  /// APIC inertia tensor D_p = h^2 / 4 I (Jiang et al. 2015), in cells^2.
  static constexpr Real inertia = Real(0.25);
  static void weights(Real xi, Real /*lp*/, int& base, Real* w, Real* dw) {
    base = base_of(xi);
    weights_of_fraction(xi - base, w, dw);
  }
  /// The stencil base: the node below xi - 1/2.
  static int base_of(Real xi) { return static_cast<int>(std::floor(xi - base_shift)); }
  /// The weights from f = xi - base in [0.5, 1.5) (distances f, f - 1, f - 2 to the three nodes),
  /// for a Real or a vector of them (transfer/cpu/group_sums.hpp).
  template <class T>
  static void weights_of_fraction(T f, T* w, T* dw) {
    w[0] = Real(0.5) * (Real(1.5) - f) * (Real(1.5) - f);
    w[1] = Real(0.75) - (f - Real(1)) * (f - Real(1));
    w[2] = Real(0.5) * (f - Real(0.5)) * (f - Real(0.5));
    dw[0] = f - Real(1.5);
    dw[1] = Real(-2) * (f - Real(1));
    dw[2] = f - Real(0.5);
  }
};

/// Cubic B-spline: N(u) = |u|^3/2 - u^2 + 2/3 (|u| < 1), (2 - |u|)^3 / 6 (1 <= |u| < 2).
struct BSpline3 {
  static constexpr int width = 4;
  static constexpr const char* name = "bspline3";
  static constexpr Real base_shift = 0;  // base floor(xi) - 1
  /// APIC inertia tensor D_p = h^2 / 3 I (Jiang et al. 2015), in cells^2.
  static constexpr Real inertia = Real(1) / 3;
  static void weights(Real xi, Real /*lp*/, int& base, Real* w, Real* dw) {
    base = static_cast<int>(std::floor(xi)) - 1;
    for (int k = 0; k < width; ++k) {
      const Real d = xi - (base + k);
      const Real a = std::abs(d);
      const Real s = d < 0 ? Real(-1) : Real(1);
      if (a < 1) {
        w[k] = Real(0.5) * a * a * a - a * a + Real(2) / 3;
        dw[k] = s * (Real(1.5) * a * a - 2 * a);
      } else if (a < 2) {
        const Real r = 2 - a;
        w[k] = r * r * r / 6;
        dw[k] = -s * r * r / 2;
      } else {
        w[k] = 0;
        dw[k] = 0;
      }
    }
  }
};

/// CPDI (Sadeghirad, Brannon & Burghardt 2011): linear shape functions averaged over a
/// parallelogram particle domain; the stencil spans the nodes its corners reach (up to `width`).
struct Cpdi {
  static constexpr int width = 4;
  static constexpr const char* name = "cpdi";
  /// CPDI's stencil follows the particle domain; binning uses the cell of x.
  static constexpr Real base_shift = 0;
};

}  // namespace materia::shape
