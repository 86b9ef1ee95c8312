// The nodes a particle reaches and its weights and weight gradients on them, for any shape
// function: tensor products of the 1D kernels, or CPDI corner averages. P2G and G2P are written
// once over this representation.
#pragma once
#include <array>
#include <cmath>
#include <type_traits>

#include "materia/core/vec.hpp"
#include "materia/grid/grid_geometry.hpp"
#include "materia/shape/kernels_1d.hpp"

namespace materia::shape {

constexpr int ipow(int b, int e) {
  return e == 0 ? 1 : b * ipow(b, e - 1);
}

/// Weights w (dimensionless) and gradients g (1/m) on the W^D nodes base + offset(n).
template <int D, int W>
struct Stencil {
  static constexpr int width = W;
  static constexpr int size = ipow(W, D);
  std::array<int, D> base{};
  std::array<Real, size> w{};
  std::array<Vec<D>, size> g{};
  /// Offset of stencil node n from base, per direction (n is row-major over directions).
  static constexpr std::array<int, D> offset(int n) {
    std::array<int, D> o{};
    for (int a = D - 1; a >= 0; --a) {
      o[static_cast<std::size_t>(a)] = n % W;
      n /= W;
    }
    return o;
  }
  std::array<int, D> node(int n) const {
    std::array<int, D> i = offset(n);
    for (int a = 0; a < D; ++a) i[static_cast<std::size_t>(a)] += base[static_cast<std::size_t>(a)];
    return i;
  }
};

template <int D, class S>
using StencilOf = Stencil<D, S::width>;

/// True if S is built as a tensor product of 1D kernels.
template <class S>
inline constexpr bool is_tensor_product = !std::is_same_v<S, Cpdi>;

/// Stencil of a particle at x (m). `domain` holds the particle's half-domain vectors as columns
/// (m): GIMP reads its diagonal as half-lengths, CPDI its columns r_a (current configuration).
/// Returns false if a CPDI or cpGIMP domain spans more nodes than the stencil holds.
template <int D, class S>
bool compute_stencil(const grid::GridGeometry<D>& geo, const Vec<D>& x, const Mat<D>& domain, StencilOf<D, S>& st) {
  constexpr int W = S::width;
  const Real inv_h = Real(1) / geo.cell_size;
  if constexpr (is_tensor_product<S>) {
    if constexpr (std::is_same_v<S, CpGimp>)
      for (int a = 0; a < D; ++a)
        if (!(domain(a, a) * inv_h <= CpGimp::max_half_length)) return false;
    Real w1[D][W], dw1[D][W];
    for (int a = 0; a < D; ++a) {
      const Real xi = (x[a] - geo.origin[a]) * inv_h;
      S::weights(xi, domain(a, a) * inv_h, st.base[static_cast<std::size_t>(a)], w1[a], dw1[a]);
    }
#pragma GCC unroll 64
    for (int n = 0; n < StencilOf<D, S>::size; ++n) {
      const auto o = StencilOf<D, S>::offset(n);
      Real w = 1;
      for (int a = 0; a < D; ++a) w *= w1[a][o[static_cast<std::size_t>(a)]];
      st.w[static_cast<std::size_t>(n)] = w;
      Vec<D> g = Vec<D>::filled(inv_h);
      for (int a = 0; a < D; ++a) {
        const int k = o[static_cast<std::size_t>(a)];
        for (int b = 0; b < D; ++b) g[b] *= (a == b ? dw1[a][k] : w1[a][k]);
      }
      st.g[static_cast<std::size_t>(n)] = g;
    }
    return true;
  } else {
    // CPDI1: corners x_c = x + sum_a s_ca r_a, s_c in {-1, 1}^D. With N multilinear in the
    // parametric coordinates of the parallelogram, S_i = 2^-D sum_c N_i(x_c) and
    // grad S_i = J^-T 2^-D sum_c N_i(x_c) s_c, J = [r_1 ... r_D]  (Sadeghirad et al. 2011, eq. 30-31).
    constexpr int corners = ipow(2, D);
    std::array<Vec<D>, corners> xc;
    std::array<int, D> lo{}, hi{};
    lo.fill(1 << 30);
    hi.fill(-(1 << 30));
    for (int c = 0; c < corners; ++c) {
      Vec<D> p = x;
      for (int a = 0; a < D; ++a) {
        const Real s = ((c >> a) & 1) ? Real(1) : Real(-1);
        for (int b = 0; b < D; ++b) p[b] += s * domain(b, a);
      }
      xc[static_cast<std::size_t>(c)] = p;
      for (int a = 0; a < D; ++a) {
        const int cell = static_cast<int>(std::floor((p[a] - geo.origin[a]) * inv_h));
        lo[static_cast<std::size_t>(a)] = std::min(lo[static_cast<std::size_t>(a)], cell);
        hi[static_cast<std::size_t>(a)] = std::max(hi[static_cast<std::size_t>(a)], cell + 1);
      }
    }
    for (int a = 0; a < D; ++a)
      if (hi[static_cast<std::size_t>(a)] - lo[static_cast<std::size_t>(a)] >= W) return false;
    st.base = lo;
    st.w.fill(0);
    st.g.fill(Vec<D>{});
    const Mat<D> jinv_t = transpose(inverse(domain));
    const Real avg = Real(1) / corners;
    std::array<Vec<D>, StencilOf<D, S>::size> gxi{};
    for (int c = 0; c < corners; ++c) {
      Real w1[D][2];
      int cb[D];
      for (int a = 0; a < D; ++a) {
        const Real xi = (xc[static_cast<std::size_t>(c)][a] - geo.origin[a]) * inv_h;
        cb[a] = static_cast<int>(std::floor(xi)) - lo[static_cast<std::size_t>(a)];
        const Real f = xi - std::floor(xi);
        w1[a][0] = 1 - f;
        w1[a][1] = f;
      }
      for (int m = 0; m < corners; ++m) {
        Real w = avg;
        int n = 0;
        for (int a = 0; a < D; ++a) {
          const int k = (m >> (D - 1 - a)) & 1;
          w *= w1[a][k];
          n = n * W + cb[a] + k;
        }
        st.w[static_cast<std::size_t>(n)] += w;
        for (int a = 0; a < D; ++a) gxi[static_cast<std::size_t>(n)][a] += w * (((c >> a) & 1) ? 1 : -1);
      }
    }
    for (int n = 0; n < StencilOf<D, S>::size; ++n)
      st.g[static_cast<std::size_t>(n)] = jinv_t * gxi[static_cast<std::size_t>(n)];
    return true;
  }
}

}  // namespace materia::shape
