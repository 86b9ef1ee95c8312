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
template <int D, int W>
struct GroupWeights {
  GroupLanes w[D][W];
  GroupLanes dw[D][W];
};

/// Group sums over the W^(D-A) nodes of axes A..D-1 from record `at` (axes < A fixed by the caller):
/// for record lanes r < U, s0[r] = sum w r_r; for r < G (record lanes F .. F + G - 1),
/// moment[b][r] = sum w o_b r_(F+r) and gradient[b][r] = sum (dw_b prod_{a != b} w_a) r_(F+r)
/// (b >= A), each a vector over the group's particles.
template <int D, int W, int L, int U, int G, int F, bool Moments, bool Gradients, int A = 0>
[[gnu::always_inline]] inline void group_sums(const GroupWeights<D, W>& gw, const Lanes<L>* at, GroupLanes (&s0)[U],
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
    for (int o = 0; o < W; ++o) {
      const Lanes<L>& rec = at[o * stride];
      const GroupLanes w = gw.w[A][o];
      for (int r = 0; r < U; ++r) s0[r] += w * rec[r];
      if constexpr (Moments)
        if (o != 0) {
          const GroupLanes wo = w * static_cast<Real>(o);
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
