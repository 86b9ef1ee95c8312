// G2P sums of a group of particles that share their stencil base, one particle per vector lane
// (the tensor-product shapes). All particles of a group read the same W^D node records, so a
// node's record is loaded once and broadcast to the lanes, and every multiply-add serves the
// whole group: per node and record lane one multiply-add for up to 8 particles (double; 16 in
// single precision) instead of one per particle. The sums are those of separable_sums
// (separable.hpp), the same association per lane.
#pragma once
#include <concepts>
#include <cstddef>

#include "materia/shape/weights.hpp"
#include "materia/transfer/local_grid.hpp"

namespace materia::transfer {

/// Shapes whose weights G2P computes for a whole group at once: tensor-product shapes that give
/// the stencil base of xi (base_of) and the weights from xi - base for a vector of particles
/// (weights_of_fraction). Their stencil never depends on a particle domain.
template <class S>
inline constexpr bool groups_particles = requires(Real f, Real* w) {
  { S::base_of(f) } -> std::same_as<int>;
  S::weights_of_fraction(f, w, w);
};

/// Particles per group: one 512-bit register of Real.
inline constexpr int group_lanes = 64 / static_cast<int>(sizeof(Real));
using GroupLanes = Lanes<group_lanes>;

/// The 1D weights (and derivatives, 1/m) of a group's particles, lane l = the group's l-th particle.
/// The lanes are independent: a group of fewer particles leaves whatever its unused lanes hold
/// (finite stale values), and their sums are not read.
///
/// WL = W + 1: a pair of groups whose stencil bases differ by one node along the last axis (the
/// axis of stride 1, along which the bin order by base runs), the second group's particles in the
/// lanes from some split on. Along the last axis each lane's W weights then sit at its own base's
/// place among the pair's W + 1 nodes (a zero weight at the other end), and wo holds each lane's
/// w times the node's offset from its own base, for the moments: every lane sums the same terms in
/// the same order as in its own group, plus products with a zero weight, so its sums are those of
/// its own group (transfer/g2p.hpp). The other axes use entries 0 .. W - 1.
template <int D, int W, int WL = W>
struct GroupWeights {
  GroupLanes w[D][WL];
  GroupLanes dw[D][WL];
  GroupLanes wo[WL];  ///< last axis, WL > W only
};

/// The mask of the lanes from `split` on (a pair's second group).
inline auto lanes_from(int split) {
  static const GroupLanes index = [] {
    GroupLanes l;
    for (int k = 0; k < group_lanes; ++k) l[k] = static_cast<Real>(k);
    return l;
  }();
  return index >= static_cast<Real>(split);
}

/// The pair weights (WL = W + 1) from the lanes' weights about their own bases: lanes from `split`
/// on move one node up along the last axis.
template <int D, int W>
[[gnu::always_inline]] inline void pair_weights(const GroupWeights<D, W>& own, int split,
                                                GroupWeights<D, W, W + 1>& pair) {
  const auto upper = lanes_from(split);  // lanes of the second group
  const GroupLanes zero{};
  for (int a = 0; a < D - 1; ++a)
    for (int o = 0; o < W; ++o) {
      pair.w[a][o] = own.w[a][o];
      pair.dw[a][o] = own.dw[a][o];
    }
  constexpr int A = D - 1;
  for (int o = 0; o <= W; ++o) {
    const GroupLanes w_lo = o < W ? own.w[A][o] : zero, w_hi = o > 0 ? own.w[A][o - 1] : zero;
    const GroupLanes d_lo = o < W ? own.dw[A][o] : zero, d_hi = o > 0 ? own.dw[A][o - 1] : zero;
    const GroupLanes m_lo = w_lo * static_cast<Real>(o), m_hi = o > 0 ? w_hi * static_cast<Real>(o - 1) : zero;
    pair.w[A][o] = upper ? w_hi : w_lo;
    pair.dw[A][o] = upper ? d_hi : d_lo;
    pair.wo[o] = upper ? m_hi : m_lo;
  }
}

/// Group sums over the W^(D-A) nodes of axes A..D-1 from record `at` (axes < A fixed by the caller):
/// for record lanes r < U, s0[r] = sum w r_r; for r < G (record lanes F .. F + G - 1),
/// moment[b][r] = sum w o_b r_(F+r) and gradient[b][r] = sum (dw_b prod_{a != b} w_a) r_(F+r)
/// (b >= A), each a vector over the group's particles. WL nodes along the last axis (a pair of
/// groups when WL = W + 1: GroupWeights).
template <int D, int W, int L, int U, int G, int F, bool Moments, bool Gradients, int A = 0, int WL = W>
[[gnu::always_inline]] inline void group_sums(const GroupWeights<D, W, WL>& gw, const Lanes<L>* at, GroupLanes (&s0)[U],
                                              GroupLanes (&moment)[D][G], GroupLanes (&gradient)[D][G]) {
  constexpr int stride = LocalGrid<D>::stride(A);
  for (int r = 0; r < U; ++r) s0[r] = GroupLanes{};
  for (int b = A; b < D; ++b)
    for (int r = 0; r < G; ++r) {
      if constexpr (Moments) moment[b][r] = GroupLanes{};
      if constexpr (Gradients) gradient[b][r] = GroupLanes{};
    }
  if constexpr (A == D - 1) {
    // The last axis: the node records themselves, broadcast to the lanes.
#pragma GCC unroll 8
    for (int o = 0; o < WL; ++o) {
      const Lanes<L>& rec = at[o * stride];
      const GroupLanes w = gw.w[A][o];
      for (int r = 0; r < U; ++r) s0[r] += w * rec[r];
      if constexpr (Moments)
        if (o != 0) {
          GroupLanes wo;
          if constexpr (WL > W)
            wo = gw.wo[o];
          else
            wo = w * static_cast<Real>(o);
          for (int r = 0; r < G; ++r) moment[A][r] += wo * rec[F + r];
        }
      if constexpr (Gradients)
        for (int r = 0; r < G; ++r) gradient[A][r] += gw.dw[A][o] * rec[F + r];
    }
  } else {
#pragma GCC unroll 8
    for (int o = 0; o < W; ++o) {
      GroupLanes c0[U], cm[D][G], cg[D][G];
      group_sums<D, W, L, U, G, F, Moments, Gradients, A + 1>(gw, at + o * stride, c0, cm, cg);
      const GroupLanes w = gw.w[A][o];
      for (int r = 0; r < U; ++r) s0[r] += w * c0[r];
      if constexpr (Moments) {
        for (int b = A + 1; b < D; ++b)
          for (int r = 0; r < G; ++r) moment[b][r] += w * cm[b][r];
        if (o != 0) {
          const GroupLanes wo = w * static_cast<Real>(o);
          for (int r = 0; r < G; ++r) moment[A][r] += wo * c0[F + r];
        }
      }
      if constexpr (Gradients) {
        for (int b = A + 1; b < D; ++b)
          for (int r = 0; r < G; ++r) gradient[b][r] += w * cg[b][r];
        for (int r = 0; r < G; ++r) gradient[A][r] += gw.dw[A][o] * c0[F + r];
      }
    }
  }
}

/// The positions of a group's particles, lane by lane (m).
template <int D>
struct GroupPositions {
  alignas(64) Real x[D][group_lanes];
};

/// The group sums of one lane, stored per quantity: s0[r][lane], moment[b][r][lane], ...
template <int D, int U, int G>
struct GroupSumsOut {
  alignas(64) Real s0[U][group_lanes];
  alignas(64) Real moment[D][G][group_lanes];
  alignas(64) Real gradient[D][G][group_lanes];
};

}  // namespace materia::transfer
