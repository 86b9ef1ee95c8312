// Fixed-size vectors and matrices with the dimension as a template parameter (no dimension macros).
#pragma once
#include <array>
#include <cmath>

#include "materia/core/types.hpp"

namespace materia {

/// Column vector of D components.
template <int D>
struct Vec {
  std::array<Real, D> c{};
  constexpr Real& operator[](int i) { return c[static_cast<std::size_t>(i)]; }
  constexpr Real operator[](int i) const { return c[static_cast<std::size_t>(i)]; }
  static constexpr Vec zero() { return Vec{}; }
  static constexpr Vec filled(Real v) {
    Vec r;
    for (int i = 0; i < D; ++i) r[i] = v;
    return r;
  }
  constexpr Vec& operator+=(const Vec& o) {
    for (int i = 0; i < D; ++i) c[i] += o.c[i];
    return *this;
  }
  constexpr Vec& operator-=(const Vec& o) {
    for (int i = 0; i < D; ++i) c[i] -= o.c[i];
    return *this;
  }
  constexpr Vec& operator*=(Real s) {
    for (int i = 0; i < D; ++i) c[i] *= s;
    return *this;
  }
};

template <int D>
constexpr Vec<D> operator+(Vec<D> a, const Vec<D>& b) {
  return a += b;
}
template <int D>
constexpr Vec<D> operator-(Vec<D> a, const Vec<D>& b) {
  return a -= b;
}
template <int D>
constexpr Vec<D> operator-(Vec<D> a) {
  return a *= Real(-1);
}
template <int D>
constexpr Vec<D> operator*(Real s, Vec<D> a) {
  return a *= s;
}
template <int D>
constexpr Vec<D> operator*(Vec<D> a, Real s) {
  return a *= s;
}
template <int D>
constexpr Real dot(const Vec<D>& a, const Vec<D>& b) {
  Real s = 0;
  for (int i = 0; i < D; ++i) s += a[i] * b[i];
  return s;
}
template <int D>
inline Real norm(const Vec<D>& a) {
  return std::sqrt(dot(a, a));
}

/// Square D x D matrix, row-major: m(i, j) is row i, column j.
template <int D>
struct Mat {
  std::array<Real, D * D> c{};
  constexpr Real& operator()(int i, int j) { return c[static_cast<std::size_t>(i * D + j)]; }
  constexpr Real operator()(int i, int j) const { return c[static_cast<std::size_t>(i * D + j)]; }
  static constexpr Mat zero() { return Mat{}; }
  static constexpr Mat identity() {
    Mat m;
    for (int i = 0; i < D; ++i) m(i, i) = 1;
    return m;
  }
  constexpr Mat& operator+=(const Mat& o) {
    for (int i = 0; i < D * D; ++i) c[i] += o.c[i];
    return *this;
  }
  constexpr Mat& operator-=(const Mat& o) {
    for (int i = 0; i < D * D; ++i) c[i] -= o.c[i];
    return *this;
  }
  constexpr Mat& operator*=(Real s) {
    for (int i = 0; i < D * D; ++i) c[i] *= s;
    return *this;
  }
};

template <int D>
constexpr Mat<D> operator+(Mat<D> a, const Mat<D>& b) {
  return a += b;
}
template <int D>
constexpr Mat<D> operator-(Mat<D> a, const Mat<D>& b) {
  return a -= b;
}
template <int D>
constexpr Mat<D> operator*(Real s, Mat<D> a) {
  return a *= s;
}
template <int D>
constexpr Mat<D> operator*(Mat<D> a, Real s) {
  return a *= s;
}
template <int D>
constexpr Mat<D> operator*(const Mat<D>& a, const Mat<D>& b) {
  Mat<D> r;
  for (int i = 0; i < D; ++i)
    for (int k = 0; k < D; ++k)
      for (int j = 0; j < D; ++j) r(i, j) += a(i, k) * b(k, j);
  return r;
}
template <int D>
constexpr Vec<D> operator*(const Mat<D>& a, const Vec<D>& v) {
  Vec<D> r;
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) r[i] += a(i, j) * v[j];
  return r;
}
/// Outer product a b^T.
template <int D>
constexpr Mat<D> outer(const Vec<D>& a, const Vec<D>& b) {
  Mat<D> r;
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) r(i, j) = a[i] * b[j];
  return r;
}
template <int D>
constexpr Mat<D> transpose(const Mat<D>& a) {
  Mat<D> r;
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) r(i, j) = a(j, i);
  return r;
}
template <int D>
constexpr Real trace(const Mat<D>& a) {
  Real s = 0;
  for (int i = 0; i < D; ++i) s += a(i, i);
  return s;
}
/// Double contraction A : B = sum_ij A_ij B_ij.
template <int D>
constexpr Real ddot(const Mat<D>& a, const Mat<D>& b) {
  Real s = 0;
  for (int i = 0; i < D * D; ++i) s += a.c[i] * b.c[i];
  return s;
}
template <int D>
constexpr Mat<D> sym(const Mat<D>& a) {
  return Real(0.5) * (a + transpose(a));
}
template <int D>
constexpr Mat<D> skew(const Mat<D>& a) {
  return Real(0.5) * (a - transpose(a));
}

template <int D>
constexpr Real det(const Mat<D>& a) {
  if constexpr (D == 1) {
    return a(0, 0);
  } else if constexpr (D == 2) {
    return a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
  } else {
    return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) - a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
           a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
  }
}

/// Inverse; precondition det(a) != 0.
template <int D>
constexpr Mat<D> inverse(const Mat<D>& a) {
  Mat<D> r;
  const Real inv_det = Real(1) / det(a);
  if constexpr (D == 1) {
    r(0, 0) = inv_det;
  } else if constexpr (D == 2) {
    r(0, 0) = a(1, 1) * inv_det;
    r(0, 1) = -a(0, 1) * inv_det;
    r(1, 0) = -a(1, 0) * inv_det;
    r(1, 1) = a(0, 0) * inv_det;
  } else {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
        r(i, j) = (a(i1, j1) * a(i2, j2) - a(i1, j2) * a(i2, j1)) * inv_det;
      }
  }
  return r;
}

}  // namespace materia
