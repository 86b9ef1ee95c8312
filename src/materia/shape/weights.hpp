// Per-particle weights in the form the transfer kernels consume: for the tensor-product shapes the
// 1D weights per direction (the W^D node weights are formed on the fly, so nothing of size W^D is
// stored), for CPDI the full stencil. One visitor walks the nodes either way.
#pragma once
#include "materia/shape/stencil.hpp"

namespace materia::shape {

/// The weights of one particle: base node, 1D weights w and derivatives dw (1/m) per direction.
template <int D, class S>
struct Weights {
  static constexpr int width = S::width;
  static constexpr int size = ipow(S::width, D);
  std::array<int, D> base{};
  Real w[D][S::width]{};
  Real dw[D][S::width]{};
  StencilOf<D, S> stencil;  ///< CPDI only
};

/// Weights of a particle at x (m) with half-domain `domain` (see compute_stencil). False if a CPDI
/// or cpGIMP domain spans more nodes than the stencil holds.
template <int D, class S>
inline bool compute_weights(const grid::GridGeometry<D>& geo, const Vec<D>& x, const Mat<D>& domain,
                            Weights<D, S>& wt) {
  if constexpr (is_tensor_product<S>) {
    const Real inv_h = Real(1) / geo.cell_size;
    if constexpr (std::is_same_v<S, CpGimp>)
      for (int a = 0; a < D; ++a)
        if (!(domain(a, a) * inv_h <= CpGimp::max_half_length)) return false;
    for (int a = 0; a < D; ++a) {
      const Real xi = (x[a] - geo.origin[a]) * inv_h;
      S::weights(xi, domain(a, a) * inv_h, wt.base[static_cast<std::size_t>(a)], wt.w[a], wt.dw[a]);
      for (int k = 0; k < S::width; ++k) wt.dw[a][k] *= inv_h;
    }
    return true;
  } else {
    if (!compute_stencil<D, S>(geo, x, domain, wt.stencil)) return false;
    wt.base = wt.stencil.base;
    return true;
  }
}

/// Calls fn(n, w, grad_w, offset) for the W^D stencil nodes n (row-major, last direction fastest),
/// offset(n) the node's offset from the base per direction. With Grad = false grad_w is zero for
/// the tensor-product shapes (passes that read only w). Unrolled: the products of 1D weights
/// shared between nodes are formed once.
template <int D, class S, bool Grad, class Fn>
inline void for_each_weight(const Weights<D, S>& wt, Fn&& fn) {
  using St = StencilOf<D, S>;
#pragma GCC unroll 64
  for (int n = 0; n < St::size; ++n) {
    constexpr auto offset = [](int q) { return St::offset(q); };
    const std::array<int, D> o = offset(n);
    if constexpr (is_tensor_product<S>) {
      Real w = 1;
      for (int a = 0; a < D; ++a) w *= wt.w[a][o[static_cast<std::size_t>(a)]];
      Vec<D> g;
      if constexpr (Grad) {
        for (int b = 0; b < D; ++b) {
          Real gb = 1;
          for (int a = 0; a < D; ++a)
            gb *= (a == b ? wt.dw[a][o[static_cast<std::size_t>(a)]] : wt.w[a][o[static_cast<std::size_t>(a)]]);
          g[b] = gb;
        }
      }
      fn(n, w, g, o);
    } else {
      fn(n, wt.stencil.w[static_cast<std::size_t>(n)], wt.stencil.g[static_cast<std::size_t>(n)], o);
    }
  }
}

}  // namespace materia::shape
