// Grid-to-particle transfers: velocity (PIC, FLIP blend, APIC, MLS), position, affine matrix and
// velocity gradient. Each bin copies the grid velocities it reaches into a local grid, and each
// particle reads only those, so bins run in parallel.
#pragma once
#include <algorithm>
#include <array>
#include <cstring>
#include <type_traits>

#include "materia/core/prefetch.hpp"
#include "materia/transfer/cpu/group_sums.hpp"
#include "materia/transfer/p2g.hpp"

namespace materia::transfer {

/// Sums over a particle's stencil of the node records r_i (L lanes: the grid velocities a pass
/// reads): s0 = sum w r, moment[a] = sum w o_a r (o the node's offset from the stencil base, so
/// sum w r (x_i - x_p)^T = s0 d0^T + h moment^T), gradient[b] = sum dw_b r.
template <int D, int L>
struct StencilSums {
  Lanes<L> s0{};
  Lanes<L> moment[D]{};
  Lanes<L> gradient[D]{};
};

/// Particles per chunk of a bin in a G2P pass: the work fused after the pass runs on a chunk while
/// its particles are still in L1/L2.
inline constexpr std::size_t g2p_chunk = 64;

/// Nothing more to do for a bin after its G2P.
struct NoBinWork {
  template <class... A>
  void operator()(const A&...) const {}
};

/// Nothing to do with a chunk after g2p_velocity.
struct NoChunkWork {
  template <class Bin, class M>
  void operator()(const Bin&, std::size_t, std::size_t, const M*) const {}
};

/// No records to prefetch for the work after the pass.
struct NoPrefetch {
  void operator()(std::size_t) const {}
};

/// For every bin in parallel: copy the grid velocities the bin reaches (the nodes its P2G reached, when
/// blocks.reached holds them) into the thread's local grid
/// (lanes 0..D-1 velocity_new, with `old_velocity` lanes D..2D-1 velocity), then for each of its
/// particles form the StencilSums and call body(i, k, sums, d0, chunk) (k = j - j0, the particle's
/// place in its chunk; d0 = x_base - x_p; chunk the thread's g2p_chunk matrices for the chunk's
/// velocity gradients): each call may write particle i and chunk[k] only; after each chunk of the
/// bin's particles order[j0 .. j1) (at most g2p_chunk of them), after(bin, j0, j1, chunk),
/// which may write those particles (work fused into the pass while they are in cache). After
/// body(i), prefetch(i) may ask for the records of particle i that after() will touch: they then
/// arrive while the rest of the chunk is summed (core/prefetch.hpp). A CPDI domain too large for its
/// stencil is reported after the loop.
///
/// The records' lanes 0 .. U - 1 are summed (s0), and the moments and gradients of lanes F .. F + D - 1
/// (other lanes of the sums are left zero). With the shapes that allow it (groups_particles: linear,
/// bspline2), consecutive particles of a chunk that share their stencil base are summed as one
/// group, a particle per vector lane (group_sums.hpp); the reordering keeps the particles of a
/// block sorted by stencil base (solver::sort_particles), so that most groups are full.
template <int D, class S, int L, bool Moments, bool Gradients, int U, int F, class Body, class After = NoBinWork,
          class Prefetch = NoPrefetch>
void for_each_particle_sums(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks,
                            const particles::ParticleSet<D>& p, bool old_velocity, Body&& body, After&& after = After{},
                            Prefetch&& prefetch = Prefetch{}) {
  using V = Lanes<L>;
  constexpr auto& offsets = StencilOffsets<D, S::width>::local;
  const std::size_t failed = grid::for_each_bin(blocks, [&](std::size_t q) {
    struct Velocities;
    struct ChunkGradients;
    V* const lg = blocks.scratch.template get<Velocities, V>(LocalGrid<D>::size);
    Mat<D>* const chunk = blocks.scratch.template get<ChunkGradients, Mat<D>>(g2p_chunk);
    const auto& bin = blocks.bins[q];
    auto copy = [&](int kk, std::ptrdiff_t s) {
      if (s < 0) return;  // a block outside the grid: no stencil reaches it
      V& r = lg[static_cast<std::size_t>(kk)];
      const auto gs = static_cast<std::size_t>(s);
      for (int b = 0; b < D; ++b) r[b] = g.velocity_new[gs][b];
      if (old_velocity)
        for (int b = 0; b < D; ++b) r[D + b] = g.velocity[gs][b];
    };
    if (blocks.reached.size() == blocks.bins.size())
      for_each_node_in_box<D>(bin, blocks.reached[q], copy);  // the nodes this step's P2G reached
    else
      for_each_reached_node<D>(bin, copy);
    const auto corner = LocalGrid<D>::corner(bin.coord);
    std::size_t bad = no_failure;
    if constexpr (groups_particles<S>) {
      // Per chunk, three passes: the groups (runs of up to group_lanes consecutive particles with
      // the same stencil base), their positions stored lane by lane; per group the weights and
      // sums, a particle per lane, stored lane by lane; then body() for each particle in order.
      // Each pass reads what the one before stored a whole chunk earlier, so no load waits on a
      // store still in flight. Unused lanes of a group hold stale positions: the lanes are
      // independent, and those sums are never read.
      // Two consecutive groups whose bases differ by one node along the last axis and that fit in
      // the lanes together are summed as a pair over W + 1 nodes along that axis (GroupWeights),
      // with the same sums per lane: W^(D-1) (W + 1) node visits instead of 2 W^D. The bin order by
      // base makes such neighbours common where a group fills half the lanes or less (single
      // precision, 2D, and the edges of a body).
      constexpr std::size_t max_groups = g2p_chunk;
      constexpr int W = S::width;
      using Out = GroupSumsOut<D, U, D>;
      struct Positions;
      struct Sums;
      GroupPositions<D>* const positions = blocks.scratch.template get<Positions, GroupPositions<D>>(max_groups);
      Out* const out = blocks.scratch.template get<Sums, Out>(max_groups);
      const Real inv_h = Real(1) / g.geometry.cell_size;
      for (std::size_t j0 = bin.begin; j0 < bin.end; j0 += g2p_chunk) {
        const std::size_t j1 = std::min(bin.end, j0 + g2p_chunk);
        std::array<int, D> base[max_groups];
        std::uint8_t size[max_groups];
        std::uint8_t split[max_groups];  // lanes from split on: the pair's second group (base + 1 along D - 1)
        std::size_t groups = 0;
        std::array<int, D> current{};
        int filled = group_lanes;
        bool paired = false;
        for (std::size_t j = j0; j < j1; ++j) {
          const std::size_t i = blocks.order[j];
          std::array<int, D> bi;
          for (int a = 0; a < D; ++a)
            bi[static_cast<std::size_t>(a)] = S::base_of((p.position[i][a] - g.geometry.origin[a]) * inv_h);
          if (filled < group_lanes && bi != current) {
            std::array<int, D> next = current;
            ++next[D - 1];
            if (!paired && bi == next) {  // the second group of a pair
              paired = true;
              split[groups - 1] = static_cast<std::uint8_t>(filled);
              current = bi;
            }
          }
          if (filled == group_lanes || bi != current) {
            if (groups > 0) size[groups - 1] = static_cast<std::uint8_t>(filled);
            current = bi;
            base[groups] = bi;
            split[groups++] = group_lanes;
            filled = 0;
            paired = false;
          }
          for (int a = 0; a < D; ++a) positions[groups - 1].x[a][filled] = p.position[i][a];
          ++filled;
        }
        if (groups > 0) size[groups - 1] = static_cast<std::uint8_t>(filled);
        for (std::size_t q = 0; q < groups; ++q) {
          GroupWeights<D, W> gw;
          for (int a = 0; a < D; ++a) {
            GroupLanes f;
            std::memcpy(&f, positions[q].x[a], sizeof f);
            // Each lane's own base (the pair's second group one node up), subtracted as in an
            // unpaired group, so the fractions are the same bits.
            GroupLanes own = GroupLanes{} + static_cast<Real>(base[q][static_cast<std::size_t>(a)]);
            if (a == D - 1 && split[q] < size[q]) own = lanes_from(split[q]) ? own + Real(1) : own;
            f = (f - g.geometry.origin[a]) * inv_h - own;
            S::weights_of_fraction(f, gw.w[a], gw.dw[a]);
            for (int o = 0; o < W; ++o) gw.dw[a][o] *= inv_h;
          }
          GroupLanes s0[U], moment[D][D], gradient[D][D];
          const Lanes<L>* at = lg + LocalGrid<D>::index(base[q], corner);
          if (split[q] < size[q]) {
            GroupWeights<D, W, W + 1> pw;
            pair_weights<D, W>(gw, split[q], pw);
            group_sums<D, W, L, U, D, F, Moments, Gradients>(pw, at, s0, moment, gradient);
          } else {
            group_sums<D, W, L, U, D, F, Moments, Gradients>(gw, at, s0, moment, gradient);
          }
          std::memcpy(out[q].s0, s0, sizeof(out[q].s0));
          if constexpr (Moments) std::memcpy(out[q].moment, moment, sizeof(out[q].moment));
          if constexpr (Gradients) std::memcpy(out[q].gradient, gradient, sizeof(out[q].gradient));
        }
        std::size_t j = j0;
        for (std::size_t q = 0; q < groups; ++q) {
          const Out& o = out[q];
          std::array<int, D> own = base[q];
          Vec<D> xb = g.geometry.node_position(own);
          for (int l = 0; l < size[q]; ++l, ++j) {
            if (l == split[q]) {  // the pair's second group: its own base, one node up
              ++own[D - 1];
              xb = g.geometry.node_position(own);
            }
            const std::size_t i = blocks.order[j];
            StencilSums<D, L> sums;
            for (int r = 0; r < U; ++r) sums.s0[r] = o.s0[r][l];
            for (int b = 0; b < D; ++b)
              for (int r = 0; r < D; ++r) {
                if constexpr (Moments) sums.moment[b][F + r] = o.moment[b][r][l];
                if constexpr (Gradients) sums.gradient[b][F + r] = o.gradient[b][r][l];
              }
            body(i, j - j0, sums, xb - p.position[i], chunk);
            prefetch(i);
          }
        }
        after(bin, j0, j1, chunk);
      }
      return bad;
    }
    for (std::size_t j0 = bin.begin; j0 < bin.end; j0 += g2p_chunk) {
      const std::size_t j1 = std::min(bin.end, j0 + g2p_chunk);
      for (std::size_t j = j0; j < j1; ++j) {
        const std::size_t i = blocks.order[j];
        shape::Weights<D, S> wt;
        if (!particle_weights<D, S>(p, i, g.geometry, wt)) {
          bad = std::min(bad, i);
          continue;
        }
        const V* const at = lg + LocalGrid<D>::index(wt.base, corner);
        StencilSums<D, L> sums;
        if constexpr (shape::is_tensor_product<S>) {
          separable_sums<D, S, L, Moments, Gradients>(wt, at, sums.s0, sums.moment, sums.gradient);
        } else {
          shape::for_each_weight<D, S, Gradients>(wt,
                                                  [&](int n, Real w, const Vec<D>& gw, const std::array<int, D>& o) {
                                                    const V r = at[offsets[static_cast<std::size_t>(n)]];
                                                    sums.s0 += w * r;
                                                    if constexpr (Moments)
                                                      for (int a = 0; a < D; ++a)
                                                        if (const int oa = o[static_cast<std::size_t>(a)]; oa != 0)
                                                          sums.moment[a] += (w * static_cast<Real>(oa)) * r;
                                                    if constexpr (Gradients)
                                                      for (int b = 0; b < D; ++b) sums.gradient[b] += gw[b] * r;
                                                  });
        }
        body(i, j - j0, sums, g.geometry.node_position(wt.base) - p.position[i], chunk);
        prefetch(i);
      }
      if (bad == no_failure) after(bin, j0, j1, chunk);
    }
    return bad;
  });
  if (failed != no_failure) throw_domain_too_large(p, failed);
}

/// sum_i w_ip r_i (x_i - x_p)^T for the lanes `first`..first+D-1 of the records.
template <int D, int L>
inline Mat<D> first_moment(const StencilSums<D, L>& s, const Vec<D>& d0, Real h, int first) {
  Mat<D> b;
  for (int r = 0; r < D; ++r)
    for (int a = 0; a < D; ++a) b(r, a) = s.s0[first + r] * d0[a] + h * s.moment[a][first + r];
  return b;
}

/// sum_i r_i grad w_ip^T for the lanes `first`..first+D-1.
template <int D, int L>
inline Mat<D> gradient_sum(const StencilSums<D, L>& s, int first) {
  Mat<D> m;
  for (int r = 0; r < D; ++r)
    for (int b = 0; b < D; ++b) m(r, b) = s.gradient[b][first + r];
  return m;
}

/// Settings of the velocity update.
struct VelocityUpdate {
  Transfer transfer = Transfer::apic;
  Real flip_ratio = 0.99;  ///< FLIP share of the blend (1 = pure FLIP, 0 = PIC)
};

/// What a G2P pass updates besides the particle velocity.
enum class Advect { position, none };

/// v_p from the updated grid velocity v_new: PIC v_p = sum w v_new; FLIP blend
///   v_p = r (v_p + sum w (v_new - v_old)) + (1 - r) sum w v_new;
/// APIC/MLS v_p = sum w v_new and C_p = sum w v_new (x_i - x_p)^T D_p^-1 (Jiang et al. 2015, eq. 8),
/// or C_p = sum v_new grad w^T for shapes without a constant D_p. With Advect::position also
/// x_p += dt sum w v_new. With chunk work (USL's stress update), L_p = sum v_new grad w^T of the
/// chunk's particles is handed to after(bin, j0, j1, L) in a per-thread buffer (L[j - j0]) and not
/// stored; with MLS, L = nullptr: L_p = C_p, read from the particles' affine matrices.
template <int D, class S, Transfer T, class After, class Prefetch>
void g2p_velocity_kernel(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks, particles::ParticleSet<D>& p,
                         Real flip_ratio, Real dt, Advect advect, After&& after, Prefetch&& prefetch) {
  constexpr bool mls = uses_mls_gradient<S, T>;
  constexpr bool hand_gradient = !mls && !std::is_same_v<std::remove_cvref_t<After>, NoChunkWork>;
  constexpr bool moment = is_affine(T) && HasConstantInertia<S>;  // C_p from sum w v (x_i - x_p)^T
  constexpr bool flip = T == Transfer::flip;
  constexpr int L = lane_count(flip ? 2 * D : D);
  const Real h = g.geometry.cell_size;
  // 1 / (D_p h^2), formed once: written in the body, the compiler formed the quotient again for
  // every particle (the body reads h through its closure).
  [[maybe_unused]] Real inv_inertia = 0;
  if constexpr (moment) inv_inertia = Real(1) / (S::inertia * h * h);
  auto body = [&](std::size_t i, [[maybe_unused]] std::size_t k, const StencilSums<D, L>& s, const Vec<D>& d0,
                  [[maybe_unused]] Mat<D>* chunk) {
    Vec<D> v_pic;
    for (int r = 0; r < D; ++r) v_pic[r] = s.s0[r];
    if constexpr (flip) {
      Vec<D> dv;
      for (int r = 0; r < D; ++r) dv[r] = s.s0[r] - s.s0[D + r];
      p.velocity[i] = flip_ratio * (p.velocity[i] + dv) + (1 - flip_ratio) * v_pic;
    } else {
      p.velocity[i] = v_pic;
    }
    if constexpr (hand_gradient) chunk[k] = gradient_sum<D, L>(s, 0);
    if constexpr (is_affine(T)) {
      if constexpr (moment)
        p.affine[i] = inv_inertia * first_moment<D, L>(s, d0, h, 0);
      else if constexpr (hand_gradient)
        p.affine[i] = chunk[k];  // C_p = L_p, formed once
      else
        p.affine[i] = gradient_sum<D, L>(s, 0);
    }
    if (advect == Advect::position) p.position[i] += dt * v_pic;
  };
  auto chunk_work = [&](const auto& bin, std::size_t j0, std::size_t j1, const Mat<D>* chunk) {
    after(bin, j0, j1, hand_gradient ? chunk : nullptr);
  };
  for_each_particle_sums<D, S, L, moment, !mls, flip ? 2 * D : D, 0>(g, blocks, p, flip, body, chunk_work, prefetch);
}

/// after(bin, j0, j1, L) runs on each chunk of a bin's particles once they are updated (L as in
/// g2p_velocity_kernel), and prefetch(i) asks for the records of particle i it will touch (see
/// for_each_particle_sums).
template <int D, class S, class After = NoChunkWork, class Prefetch = NoPrefetch>
void g2p_velocity(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks, particles::ParticleSet<D>& p,
                  const VelocityUpdate& u, Real dt, Advect advect, After&& after = After{},
                  Prefetch&& prefetch = Prefetch{}) {
  with_transfer(u.transfer, [&]<Transfer T>() {
    g2p_velocity_kernel<D, S, T>(g, blocks, p, u.flip_ratio, dt, advect, after, prefetch);
  });
}

/// L_p = sum_i v_i grad w_ip^T from the grid velocity v (USF before the stress update, MUSL after
/// the remap), and with Advect::position also x_p += dt sum_i w_ip v_new_i (MUSL). MLS uses
/// the MLS gradient w D_p^-1 (x_i - x_p).
template <int D, class S, Transfer T>
void g2p_velocity_gradient_kernel(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks,
                                  particles::ParticleSet<D>& p, Real dt, Advect advect) {
  constexpr bool mls = uses_mls_gradient<S, T>;
  constexpr int L = lane_count(2 * D);  // lanes 0..D-1 velocity_new, D..2D-1 velocity
  const Real h = g.geometry.cell_size;
  [[maybe_unused]] Real inv_inertia = 0;  // 1 / (D_p h^2), formed once (see g2p_velocity_kernel)
  if constexpr (mls) inv_inertia = Real(1) / (S::inertia * h * h);
  auto body = [&](std::size_t i, std::size_t, const StencilSums<D, L>& s, const Vec<D>& d0, Mat<D>*) {
    if constexpr (mls)
      p.velocity_gradient[i] = inv_inertia * first_moment<D, L>(s, d0, h, D);
    else
      p.velocity_gradient[i] = gradient_sum<D, L>(s, D);
    if (advect == Advect::position)
      for (int r = 0; r < D; ++r) p.position[i][r] += dt * s.s0[r];
  };
  for_each_particle_sums<D, S, L, mls, !mls, 2 * D, D>(g, blocks, p, true, body);
}

template <int D, class S>
void g2p_velocity_gradient(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks, particles::ParticleSet<D>& p,
                           Transfer t, Real dt, Advect advect) {
  if (t == Transfer::mls)
    g2p_velocity_gradient_kernel<D, S, Transfer::mls>(g, blocks, p, dt, advect);
  else
    g2p_velocity_gradient_kernel<D, S, Transfer::pic>(g, blocks, p, dt, advect);
}

}  // namespace materia::transfer
