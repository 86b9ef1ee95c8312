// P2G for MLS-MPM with quadratic B-splines in 3D (no body forces) with the per-particle set-up
// eight particles per vector lane. p2g_kernel forms each particle's node record u_i = u_0 +
// h sum_a o_a A_a from scalars (the weights, d0 = x_base - x_p, m v, the affine columns
// A_a = m C(:, a) for the momentum lanes and -V sigma(:, a) / (D_p h^2) for the force lanes,
// u_0 = [m, m v, 0] + sum_a d0_a A_a), inserted lane by lane into the record vectors; that set-up
// costs about as much as the 27 record updates and overlaps them. Here, per chunk of a bin's
// particles:
// 1. set-up, eight particles per lane: the same quantities from the particle records (read through
//    the 8 x 8 transposes of core/simd.hpp), then u_0 and A_a transposed into each particle's
//    four record vectors and stored with its 1D weights and its stencil base;
// 2. scatter, particle by particle, as in p2g_kernel (separable_scatter); in single precision two
//    consecutive particles of one stencil base at a time, one per half of a 16-float vector
//    (pair_scatter), into a local grid of two half-records per node that are added when the bin's
//    local grid goes to the grid: the same instructions as for one particle serve two, where an
//    8-float record fills half a 512-bit register.
// The node sums are p2g_kernel's (Hu et al. 2018, eq. 17 for the force; Jiang et al. 2015, eq. 11
// for the momentum), each particle's record formed lane by lane with the same operations.
#pragma once
#include <cstdint>
#include <type_traits>
#include <vector>

#include "materia/core/prefetch.hpp"
#include "materia/core/simd.hpp"
#include "materia/grid/grid.hpp"
#include "materia/grid/particle_blocks.hpp"
#include "materia/particles/particle_set.hpp"
#include "materia/shape/kernels_1d.hpp"
#include "materia/shape/weights.hpp"
#include "materia/transfer/cpu/eight_records.hpp"
#include "materia/transfer/deposit.hpp"
#include "materia/transfer/separable.hpp"

namespace materia::transfer::mls_lanes {

using S = shape::BSpline2;

/// Particles per chunk: the set-up of a whole chunk is stored before its scatter reads it.
inline constexpr int chunk = 64;
/// How many particles ahead (in bin order) the set-up prefetches F, sigma and C: the fastest
/// distance on the mls deck in double (docs/performance.md#prefetch-distances).
inline constexpr int prefetch_ahead = 16;

/// What the set-up stores per particle of a chunk.
struct ChunkSetup {
  alignas(64) Lanes8 record[chunk][4];  // u_0, A_0, A_1, A_2 (record lanes: m, m v, f, 0)
  alignas(64) Real w[3][S::width][chunk];
  alignas(64) std::int32_t cell[chunk];  // local-grid index of the stencil base
};

/// Set-up of eight particles (lanes) into out[k .. k + 7].
template <bool Momentum, bool Force>
inline void setup_eight(const EightRecords& r, const grid::GridGeometry<3>& geo, Real inv_h, Real force_factor,
                        const std::array<int, 3>& corner, ChunkSetup& out, int k) {
  using Ln = DepositLanes<3, false>;
  const Real h = geo.cell_size;
  Lanes8 x[3], base[3], f[3], d0[3];
  load_vec3_lanes8(r.x, x);
  stencil_bases<S>(x, geo.origin, inv_h, base, f);
  local_cells(base, corner, out.cell + k);
  for (int a = 0; a < 3; ++a) {
    Lanes8 w[S::width], dw[S::width];
    S::weights_of_fraction(f[a], w, dw);
    for (int o = 0; o < S::width; ++o) store_lanes(w[o], out.w[a][o] + k);
    d0[a] = (geo.origin[a] + h * base[a]) - x[a];  // GridGeometry::node_position - x_p
  }
  // The record lanes as vectors over the eight particles: rec[e][lane] for e = 0 (u_0), 1 .. 3 (A_a).
  Lanes8 rec[4][8]{};
  if constexpr (Momentum) {
    Lanes8 m, v[3], C[9];
    std::memcpy(&m, r.m, sizeof m);
    load_vec3_lanes8(r.v, v);
    load_lanes8(r.C, C);
    rec[0][Ln::mass] = m;
    for (int c = 0; c < 3; ++c) rec[0][Ln::momentum + c] = m * v[c];
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) rec[1 + a][Ln::momentum + c] = m * C[3 * c + a];
  }
  if constexpr (Force) {
    Lanes8 F[9], sigma[9], v0;
    load_lanes8(r.F, F);
    load_lanes8(r.sigma, sigma);
    std::memcpy(&v0, r.volume0, sizeof v0);
    const Lanes8 scale = (v0 * det_lanes8(F)) * force_factor;  // -V_p / (D_p h^2), V_p = J V0
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) rec[1 + a][Ln::force + c] = sigma[3 * c + a] * scale;
  }
  for (int a = 0; a < 3; ++a)  // u_0 += d0_a A_a
    for (int e = 0; e < 8; ++e) rec[0][e] += d0[a] * rec[1 + a][e];
  for (int q = 0; q < 4; ++q) {
    transpose8(rec[q]);  // rec[q][l]: record q of particle l
    for (int l = 0; l < 8; ++l) out.record[k + l][q] = rec[q][l];
  }
}

/// Two particles' vectors (of 8 Reals) side by side in one of 16.
using Pair = Lanes<16>;

[[gnu::always_inline]] inline Pair pair_of(const Lanes8& lo, const Lanes8& hi) {
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}

/// separable_scatter (affine terms, no gradient terms) for two particles of one stencil base, one
/// per half of each vector: w[a][o] holds each one's 1D weights in its half, and each half takes
/// the per-particle scatter's operations, in the same order, into its half of the node records.
template <int A = 0>
[[gnu::always_inline]] inline void pair_scatter(const Pair (&w)[3][S::width], Pair* at, const Pair& wprod,
                                                const Pair& u, const Pair (&column)[3], Real h) {
  if constexpr (A == 3) {
    *at += u;
  } else {
    constexpr int stride = LocalGrid<3>::stride(A);
    const Pair step = (wprod * h) * column[A];  // wprod h A_A: u grows by one step per node along axis A
#pragma GCC unroll 8
    for (int o = 0; o < S::width; ++o) {
      Pair un = w[A][o] * u;
      if (o != 0) un = w[A][o] * (u + static_cast<Real>(o) * step);
      pair_scatter<A + 1>(w, at + o * stride, wprod * w[A][o], un, column, h);
    }
  }
}

/// The scatter of particle k of the chunk, with particle k + 1 when `two` (same stencil base).
[[gnu::always_inline]] inline void scatter_pair(const ChunkSetup& setup, int k, bool two, Pair* at, Real h) {
  const Lanes8 none{};
  Pair w[3][S::width];
  for (int a = 0; a < 3; ++a)
    for (int o = 0; o < S::width; ++o)
      w[a][o] = pair_of(Lanes8{} + setup.w[a][o][k], Lanes8{} + (two ? setup.w[a][o][k + 1] : Real(0)));
  const Lanes8* lo = setup.record[k];
  const Lanes8* hi = two ? setup.record[k + 1] : nullptr;
  Pair rec[4];
  for (int e = 0; e < 4; ++e) rec[e] = pair_of(lo[e], two ? hi[e] : none);
  const Pair column[3] = {rec[1], rec[2], rec[3]};
  pair_scatter(w, at, Pair{} + Real(1), rec[0], column, h);
}

/// The P2G pass (see the file comment); same contract as p2g_kernel for MLS with bspline2. Pairs:
/// two particles per scatter (the default in single precision, where it is faster).
template <Deposit What, bool Pairs = (sizeof(Real) == 4)>
void p2g(const particles::ParticleSet<3>& p, grid::ParticleBlocks<3>& blocks, grid::Grid<3>& g) {
  constexpr bool momentum = deposits_momentum(What), force = deposits_force(What);
  using V = std::conditional_t<Pairs, Pair, Lanes<DepositLanes<3, false>::count>>;
  static_assert(sizeof(V) == (Pairs ? 2 : 1) * sizeof(Lanes8));
  const Real h = g.geometry.cell_size;
  const Real inv_h = Real(1) / h;
  const Real force_factor = Real(-1) / (S::inertia * h * h);
  blocks.reached.resize(blocks.bins.size());
  grid::for_each_bin_by_colour(blocks, [&](std::size_t q) {
    struct Setup;
    V* const local = blocks.scratch.template get<LocalGridTag, V>(LocalGrid<3>::size);  // zero between bins
    ChunkSetup& setup = *blocks.scratch.template get<Setup, ChunkSetup>(1);
    const auto& bin = blocks.bins[q];
    const auto corner = LocalGrid<3>::corner(bin.coord);
    NodeBox<3> box;
    int current = -1;
    const std::uint32_t* order = blocks.order.data();
    for (std::size_t j0 = bin.begin; j0 < bin.end; j0 += chunk) {
      const int n = static_cast<int>(std::min<std::size_t>(bin.end - j0, chunk));
      for_each_eight<momentum, force, false, momentum, prefetch_ahead>(
          p, order + j0, n, bin.end - j0, [&](const EightRecords& r, int k) {
            setup_eight<momentum, force>(r, g.geometry, inv_h, force_factor, corner, setup, k);
          });
      for (int k = 0; k < n; ++k) {
        const int cell = setup.cell[k];
        if (cell != current) {
          box.add(local_coordinates(cell), {0, 0, 0}, S::width);
          current = cell;
        }
        if constexpr (Pairs) {
          const bool two = k + 1 < n && setup.cell[k + 1] == cell;
          scatter_pair(setup, k, two, local + cell, h);
          k += two ? 1 : 0;
        } else {
          shape::Weights<3, S> wt;
          for (int a = 0; a < 3; ++a)
            for (int o = 0; o < S::width; ++o) wt.w[a][o] = setup.w[a][o][k];
          const Lanes8* rec = setup.record[k];
          const V column[3] = {rec[1], rec[2], rec[3]};
          const V none[3]{};
          separable_scatter<3, S, 8, true, false>(wt, local + cell, Real(1), rec[0], V{}, column, none, h);
        }
      }
    }
    add_local_grid<3, What, false>(bin, box, local, g);
    blocks.reached[q] = box;
    return no_failure;
  });
}

}  // namespace materia::transfer::mls_lanes
