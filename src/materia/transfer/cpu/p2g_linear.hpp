// P2G for linear shape functions in 3D without affine terms (PIC and FLIP, and the force pass of
// USF with any transfer), the particles of a cell at a time. All particles in one cell reach the
// same 2 x 2 x 2 nodes, so their contributions are summed in registers, node n of the stencil in
// vector lane n, and each local-grid record is updated once per run of particles in the same cell
// instead of once per particle.
//
// Per chunk of a bin's particles, two passes:
// 1. set-up, eight particles per vector lane: the cell and the fractions f = xi - floor(xi), m,
//    m v, the force columns q = -V_p sigma_p (V_p = J V0, det F in lanes) and m b, read through the
//    8 x 8 transposes of core/simd.hpp and stored per quantity for the chunk;
// 2. scatter, particle by particle: the eight node weights w_n = X_n Y_n Z_n (X_n = 1 - f_x or f_x
//    by the node's offset) and gradients, one vector each, and per record lane one multiply-add
//    into that lane's node vector; when the cell changes, the node vectors are transposed into
//    eight node records and added to the local grid.
// The node sums are those of p2g_kernel (m_i = sum w m, (m v)_i = sum w m v,
// f_i = -sum V sigma grad w + sum w m b), associated per run of a cell.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "materia/core/prefetch.hpp"
#include "materia/core/simd.hpp"
#include "materia/grid/grid.hpp"
#include "materia/grid/particle_blocks.hpp"
#include "materia/particles/particle_set.hpp"
#include "materia/shape/kernels_1d.hpp"
#include "materia/transfer/cpu/eight_records.hpp"
#include "materia/transfer/deposit.hpp"

namespace materia::transfer::linear_lanes {

/// Particles per chunk: the set-up of a whole chunk is stored before its scatter reads it.
inline constexpr int chunk = 64;

/// How many particles ahead (in bin order) the set-up prefetches F and sigma.
inline constexpr int prefetch_ahead = 32;

/// Lane n of the node vectors is stencil node n = 4 o_x + 2 o_y + o_z (StencilOffsets<3, 2>).
/// The linear weight factor of direction a at node n is base[a][n] + slope[a][n] f_a:
/// 1 - f where o_a = 0, f where o_a = 1; its derivative slope[a][n] / h.
inline constexpr Lanes8 factor_base[3] = {{1, 1, 1, 1, 0, 0, 0, 0}, {1, 1, 0, 0, 1, 1, 0, 0}, {1, 0, 1, 0, 1, 0, 1, 0}};
inline constexpr Lanes8 factor_slope[3] = {
    {-1, -1, -1, -1, 1, 1, 1, 1}, {-1, -1, 1, 1, -1, -1, 1, 1}, {-1, 1, -1, 1, -1, 1, -1, 1}};

/// What the set-up stores per particle of a chunk, quantity by quantity (t[quantity][k]).
struct ChunkTerms {
  static constexpr int fraction = 0;   // f_x, f_y, f_z
  static constexpr int mass = 3;       // m
  static constexpr int momentum = 4;   // m v (3)
  static constexpr int force = 7;      // q[3 r + b] = -V sigma(r, b) (9)
  static constexpr int external = 16;  // m b (3)
  static constexpr int count = 19;
  alignas(64) Real t[count][chunk];
  alignas(64) std::int32_t cell[chunk];  // local-grid index of the particle's cell (its stencil base)
};

/// Set-up of eight particles (lanes) into t[.][k .. k + 7]: cells, fractions, m, m v, q, m b.
template <bool Momentum, bool Force, bool Body>
inline void setup_eight(const EightRecords& r, const Vec<3>& origin, Real inv_h, const std::array<int, 3>& corner,
                        ChunkTerms& out, int k) {
  using C = ChunkTerms;
  Lanes8 x[3], base[3], f[3];
  load_vec3_lanes8(r.x, x);
  stencil_bases<shape::Linear>(x, origin, inv_h, base, f);
  for (int a = 0; a < 3; ++a) store_lanes(f[a], out.t[C::fraction + a] + k);
  local_cells(base, corner, out.cell + k);
  [[maybe_unused]] Lanes8 m;
  if constexpr (Momentum || Body) std::memcpy(&m, r.m, sizeof m);
  if constexpr (Momentum) {
    Lanes8 v[3];
    load_vec3_lanes8(r.v, v);
    store_lanes(m, out.t[C::mass] + k);
    for (int c = 0; c < 3; ++c) store_lanes(m * v[c], out.t[C::momentum + c] + k);
  }
  if constexpr (Force) {
    Lanes8 F[9], s[9], v0;
    load_lanes8(r.F, F);
    std::memcpy(&v0, r.volume0, sizeof v0);
    const Lanes8 minus_volume = -(v0 * det_lanes8(F));  // -V_p = -J V0 (ParticleSet::volume)
    load_lanes8(r.sigma, s);
    for (int e = 0; e < 9; ++e) store_lanes(minus_volume * s[e], out.t[C::force + e] + k);
    if constexpr (Body) {
      Lanes8 b[3];
      load_vec3_lanes8(r.b, b);
      for (int c = 0; c < 3; ++c) store_lanes(m * b[c], out.t[C::external + c] + k);
    }
  }
}

/// Add the node vectors acc (record lane e of node n in acc[e][n]) to the eight records of the
/// stencil whose base is local node `cell`.
template <int R, class V>
inline void add_to_records(Lanes8 (&acc)[R], V* local, int cell) {
  constexpr auto& offsets = StencilOffsets<3, 2>::local;
  for (int h = 0; h < R; h += 8) {
    Lanes8 r[8];
    for (int e = 0; e < 8; ++e) r[e] = acc[h + e];
    transpose8(r);  // r[n]: record lanes h .. h + 7 of node n
    for (int n = 0; n < 8; ++n) {
      Real* rec = reinterpret_cast<Real*>(local + cell + offsets[static_cast<std::size_t>(n)]) + h;
      Lanes8 cur;
      std::memcpy(&cur, rec, sizeof cur);
      cur += r[n];
      std::memcpy(rec, &cur, sizeof cur);
    }
  }
}

/// The P2G pass (see the file comment); same contract as p2g_kernel for linear shapes.
template <Deposit What, bool Body>
void p2g(const particles::ParticleSet<3>& p, grid::ParticleBlocks<3>& blocks, grid::Grid<3>& g) {
  constexpr bool momentum = deposits_momentum(What), force = deposits_force(What);
  constexpr bool body = Body && force;
  using Ln = DepositLanes<3, Body>;
  using V = Lanes<Ln::count>;
  constexpr int R = Ln::count;
  static_assert(R % 8 == 0);
  using C = ChunkTerms;
  const Real h = g.geometry.cell_size;
  const Real inv_h = Real(1) / h;
  Lanes8 slope[3];
  for (int a = 0; a < 3; ++a) slope[a] = factor_slope[a] * inv_h;  // dw/dx of the factors (1/m)
  blocks.reached.resize(blocks.bins.size());
  grid::for_each_bin_by_colour(blocks, [&](std::size_t q) {
    struct Terms;
    V* const local = blocks.scratch.template get<LocalGridTag, V>(LocalGrid<3>::size);  // zero between bins
    ChunkTerms& terms = *blocks.scratch.template get<Terms, ChunkTerms>(1);
    const auto& bin = blocks.bins[q];
    const auto corner = LocalGrid<3>::corner(bin.coord);
    NodeBox<3> box;
    Lanes8 acc[R]{};
    int current = -1;
    auto flush = [&]() {
      if (current < 0) return;
      add_to_records<R>(acc, local, current);
      box.add(local_coordinates(current), {0, 0, 0}, 2);
      for (auto& a : acc) a = Lanes8{};
    };
    const std::uint32_t* order = blocks.order.data();
    for (std::size_t j0 = bin.begin; j0 < bin.end; j0 += chunk) {
      const int n = static_cast<int>(std::min<std::size_t>(bin.end - j0, chunk));
      // F and sigma prefetched prefetch_ahead particles ahead, the fastest distance on the linear
      // deck (docs/performance.md#prefetch-distances).
      for_each_eight<momentum, force, body, false, prefetch_ahead>(
          p, order + j0, n, bin.end - j0, [&](const EightRecords& r, int k) {
            setup_eight<momentum, force, body>(r, g.geometry.origin, inv_h, corner, terms, k);
          });
      for (int k = 0; k < n; ++k) {
        if (terms.cell[k] != current) {
          flush();
          current = terms.cell[k];
        }
        // The factors and the node weights and gradients, one node per lane.
        const Lanes8 X = factor_base[0] + factor_slope[0] * terms.t[C::fraction][k];
        const Lanes8 Y = factor_base[1] + factor_slope[1] * terms.t[C::fraction + 1][k];
        const Lanes8 Z = factor_base[2] + factor_slope[2] * terms.t[C::fraction + 2][k];
        const Lanes8 XY = X * Y;
        const Lanes8 w = XY * Z;
        if constexpr (momentum) {
          acc[Ln::mass] += w * terms.t[C::mass][k];
          for (int c = 0; c < 3; ++c) acc[Ln::momentum + c] += w * terms.t[C::momentum + c][k];
        }
        if constexpr (force) {
          const Lanes8 gw[3] = {slope[0] * (Y * Z), slope[1] * (X * Z), slope[2] * XY};
          for (int r = 0; r < 3; ++r) {  // the particle's term first: one addition per particle into acc
            Lanes8 c = gw[0] * terms.t[C::force + 3 * r][k];
            for (int b = 1; b < 3; ++b) c += gw[b] * terms.t[C::force + 3 * r + b][k];
            acc[Ln::force + r] += c;
          }
          if constexpr (body)
            for (int c = 0; c < 3; ++c) acc[Ln::external + c] += w * terms.t[C::external + c][k];
        }
      }
    }
    flush();
    add_local_grid<3, What, Body>(bin, box, local, g);
    blocks.reached[q] = box;
    return no_failure;
  });
}

}  // namespace materia::transfer::linear_lanes
