// Grid-to-particle transfers: velocity (PIC, FLIP blend, APIC, MLS), position, affine matrix and
// velocity gradient. Each bin copies the grid velocities it reaches into a local grid, and each
// particle reads only those, so bins run in parallel.
#pragma once
#include <algorithm>

#include "materia/transfer/p2g.hpp"

namespace materia::transfer {

/// Calls body(i, stencil, local grid, corner) for every particle i of every bin, bins in parallel,
/// after copying the grid fields `fields` (pointers to members of Grid and LocalGrid) of the blocks
/// the bin reaches into the thread's local grid: each call may write particle i only. A CPDI domain
/// too large for its stencil is reported after the loop (the first such particle).
template <int D, class S, class Body>
void for_each_particle_stencil(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks,
                               const particles::ParticleSet<D>& p, bool old_velocity, Body&& body) {
  const std::size_t failed = grid::for_each_bin(blocks, [&](std::size_t q) {
    static thread_local LocalGrid<D> lg;
    ensure_size(lg.velocity_new, LocalGrid<D>::size);
    if (old_velocity) ensure_size(lg.velocity, LocalGrid<D>::size);
    const auto& bin = blocks.bins[q];
    for_each_reached_node<D>(bin, [&](int kk, std::ptrdiff_t s) {
      const auto k = static_cast<std::size_t>(kk);
      lg.velocity_new[k] = g.velocity_new[static_cast<std::size_t>(s)];
      if (old_velocity) lg.velocity[k] = g.velocity[static_cast<std::size_t>(s)];
    });
    const auto corner = LocalGrid<D>::corner(bin.coord);
    std::size_t bad = no_failure;
    for (std::size_t j = bin.begin; j < bin.end; ++j) {
      const std::size_t i = blocks.order[j];
      shape::Weights<D, S> wt;
      if (particle_weights<D, S>(p, i, g.geometry, wt))
        body(i, wt, lg, LocalGrid<D>::index(wt.base, corner));
      else
        bad = std::min(bad, i);
    }
    return bad;
  });
  if (failed != no_failure) throw_domain_too_large(p, failed);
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
/// x_p += dt sum w v_new and L_p = sum v_new grad w^T (MLS: L_p = C_p).
template <int D, class S, Transfer T>
void g2p_velocity_kernel(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks, particles::ParticleSet<D>& p,
                         Real flip_ratio, Real dt, Advect advect) {
  constexpr bool mls = uses_mls_gradient<S, T>;
  constexpr bool moment = is_affine(T) && HasConstantInertia<S>;  // C_p from sum w v (x_i - x_p)^T
  constexpr auto& offsets = StencilOffsets<D, S::width>::local;
  const Real h = g.geometry.cell_size;
  auto body = [&](std::size_t i, const shape::Weights<D, S>& wt, const LocalGrid<D>& lg, int lb) {
    Vec<D> v_pic, dv;
    Mat<D> b, grad_v;
    [[maybe_unused]] Vec<D> d0;
    if constexpr (moment) d0 = g.geometry.node_position(wt.base) - p.position[i];
    const Vec<D>* const vn_at = lg.velocity_new.data() + lb;
    [[maybe_unused]] const Vec<D>* const v_at = lg.velocity.data() + lb;
    shape::for_each_weight<D, S, !mls>(wt, [&](int n, Real w, const Vec<D>& gw, const std::array<int, D>& o) {
      const auto k = static_cast<std::size_t>(offsets[static_cast<std::size_t>(n)]);
      const Vec<D>& vn = vn_at[k];
      v_pic += w * vn;
      if constexpr (T == Transfer::flip) dv += w * (vn - v_at[k]);
      if constexpr (!mls) grad_v += outer(vn, gw);
      if constexpr (moment) b += outer(w * vn, node_offset<D>(d0, o, h));
    });
    if constexpr (T == Transfer::flip) {
      p.velocity[i] = flip_ratio * (p.velocity[i] + dv) + (1 - flip_ratio) * v_pic;
    } else {
      p.velocity[i] = v_pic;
    }
    if constexpr (is_affine(T)) {
      if constexpr (HasConstantInertia<S>)
        p.affine[i] = (Real(1) / (S::inertia * h * h)) * b;
      else
        p.affine[i] = grad_v;
    }
    if (advect == Advect::position) {
      p.position[i] += dt * v_pic;
      if constexpr (mls)
        p.velocity_gradient[i] = p.affine[i];
      else
        p.velocity_gradient[i] = grad_v;
    }
  };
  for_each_particle_stencil<D, S>(g, blocks, p, T == Transfer::flip, body);
}

template <int D, class S>
void g2p_velocity(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks, particles::ParticleSet<D>& p,
                  const VelocityUpdate& u, Real dt, Advect advect) {
  with_transfer(u.transfer,
                [&]<Transfer T>() { g2p_velocity_kernel<D, S, T>(g, blocks, p, u.flip_ratio, dt, advect); });
}

/// L_p = sum_i v_i grad w_ip^T from the grid velocity v (USF before the stress update, MUSL after
/// the remap), and with Advect::position also x_p += dt sum_i w_ip v_new_i (MUSL). MLS uses
/// the MLS gradient w D_p^-1 (x_i - x_p).
template <int D, class S, Transfer T>
void g2p_velocity_gradient_kernel(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks,
                                  particles::ParticleSet<D>& p, Real dt, Advect advect) {
  constexpr bool mls = uses_mls_gradient<S, T>;
  constexpr auto& offsets = StencilOffsets<D, S::width>::local;
  const Real h = g.geometry.cell_size;
  auto body = [&](std::size_t i, const shape::Weights<D, S>& wt, const LocalGrid<D>& lg, int lb) {
    Mat<D> grad_v;
    Vec<D> v_new;
    [[maybe_unused]] Vec<D> d0;
    if constexpr (mls) d0 = g.geometry.node_position(wt.base) - p.position[i];
    const Vec<D>* const vn_at = lg.velocity_new.data() + lb;
    const Vec<D>* const v_at = lg.velocity.data() + lb;
    shape::for_each_weight<D, S, !mls>(wt, [&](int n, Real w, const Vec<D>& gw, const std::array<int, D>& o) {
      const auto k = static_cast<std::size_t>(offsets[static_cast<std::size_t>(n)]);
      if constexpr (mls)
        grad_v += outer(v_at[k], (w / (S::inertia * h * h)) * node_offset<D>(d0, o, h));
      else
        grad_v += outer(v_at[k], gw);
      v_new += w * vn_at[k];
    });
    p.velocity_gradient[i] = grad_v;
    if (advect == Advect::position) p.position[i] += dt * v_new;
  };
  for_each_particle_stencil<D, S>(g, blocks, p, true, body);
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
