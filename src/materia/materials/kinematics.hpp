// Kinematics shared by the composed models: a D x D tensor embedded in 3D, and the rotation of
// the polar decomposition F = R U.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "materia/core/vec.hpp"

namespace materia::materials {

/// A D x D tensor as the 3 x 3 one of plane strain (D = 2) or uniaxial strain (D = 1): the
/// missing diagonal entries are `fill` (1 for F, 0 for L), the rest zero.
template <int D>
Mat<3> embed3(const Mat<D>& a, Real fill) {
  Mat<3> r = fill * Mat<3>::identity();
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) r(i, j) = a(i, j);
  return r;
}

/// The in-plane D x D block of a 3 x 3 tensor.
template <int D>
Mat<D> block_of(const Mat<3>& a) {
  Mat<D> r;
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) r(i, j) = a(i, j);
  return r;
}

/// dev(A) = A - tr(A)/3 I.
inline Mat<3> deviator(const Mat<3>& a) {
  Mat<3> d = a;
  const Real t = trace(a) / 3;
  for (int i = 0; i < 3; ++i) d(i, i) -= t;
  return d;
}

/// The rotation R of F = R U (det F > 0). Where F keeps the z axis (plane strain, uniaxial
/// strain: F_xz = F_yz = F_zx = F_zy = 0) R is the in-plane rotation by
/// theta = atan2(F_yx - F_xy, F_xx + F_yy), exactly; otherwise Higham's scaled Newton iteration
/// R <- (g R + (g R)^-T) / 2, g = |det R|^(-1/3) (Higham 1986, Numer. Math.; Higham 2008, sec. 8.6),
/// to round-off.
inline Mat<3> polar_rotation(const Mat<3>& F) {
  if (F(0, 2) == 0 && F(1, 2) == 0 && F(2, 0) == 0 && F(2, 1) == 0) {
    const Real theta = std::atan2(F(1, 0) - F(0, 1), F(0, 0) + F(1, 1));
    const Real c = std::cos(theta), s = std::sin(theta);
    Mat<3> R = Mat<3>::identity();
    R(0, 0) = c, R(0, 1) = -s, R(1, 0) = s, R(1, 1) = c;
    return R;
  }
  Mat<3> R = F;
  for (int it = 0; it < 40; ++it) {
    const Real g = std::cbrt(Real(1) / std::abs(det(R)));
    const Mat<3> next = Real(0.5) * (g * R + (Real(1) / g) * transpose(inverse(R)));
    Real change = 0;
    for (int k = 0; k < 9; ++k) change = std::max(change, std::abs(next.c[k] - R.c[k]));
    R = next;
    if (change < 16 * std::numeric_limits<Real>::epsilon()) break;
  }
  return R;
}

}  // namespace materia::materials
