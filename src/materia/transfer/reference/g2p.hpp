// The plain reference G2P: particle by particle, node by node, straight from the grid (the
// textbook loop), against which the fast passes (transfer/g2p.hpp) are checked.
#pragma once
#include "materia/transfer/g2p.hpp"

namespace materia::transfer::reference {

/// The stencil sums of particle i over the nodes: fn(w, grad_w, x_i - x_p, k) with k the node's
/// storage index.
template <int D, class S, class Fn>
void for_each_node(const particles::ParticleSet<D>& p, std::size_t i, const grid::Grid<D>& g, Fn&& fn) {
  shape::Weights<D, S> wt;
  if (!particle_weights<D, S>(p, i, g.geometry, wt)) throw_domain_too_large(p, i);
  shape::for_each_weight<D, S, true>(wt, [&](int, Real w, const Vec<D>& grad_w, const std::array<int, D>& o) {
    std::array<int, D> node{};
    for (int a = 0; a < D; ++a)
      node[static_cast<std::size_t>(a)] = wt.base[static_cast<std::size_t>(a)] + o[static_cast<std::size_t>(a)];
    fn(w, grad_w, g.geometry.node_position(node) - p.position[i], static_cast<std::size_t>(g.node_index(node)));
  });
}

/// PIC: v_p = sum w v_new; FLIP: v_p = r (v_p + sum w (v_new - v)) + (1 - r) sum w v_new;
/// APIC/MLS: v_p = sum w v_new and C_p = sum w v_new (x_i - x_p)^T D_p^-1 (Jiang et al. 2015,
/// eq. 8; shapes without a constant D_p: C_p = sum v_new grad w^T). With Advect::position
/// x_p += dt sum w v_new. Also L_p = sum v_new grad w^T (C_p for MLS) into velocity_gradient where
/// it is stored (USL's stress update reads it from there on this path).
template <int D, class S>
void g2p_velocity(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks, particles::ParticleSet<D>& p,
                  const VelocityUpdate& u, Real dt, Advect advect) {
  const bool affine = is_affine(u.transfer);
  bool moment = false;  // C_p from the first moment (B-splines)
  Real inv_inertia = 0;
  if constexpr (supports_mls<S>) {
    moment = affine;
    inv_inertia = Real(1) / (S::inertia * g.geometry.cell_size * g.geometry.cell_size);
  }
  const bool mls = moment && u.transfer == Transfer::mls;
  for (std::size_t i : blocks.order) {
    Vec<D> v_pic, dv;
    Mat<D> moment_sum, gradient;
    for_each_node<D, S>(p, i, g, [&](Real w, const Vec<D>& gw, const Vec<D>& dx, std::size_t k) {
      v_pic += w * g.velocity_new[k];
      dv += w * (g.velocity_new[k] - g.velocity[k]);
      moment_sum += outer(w * g.velocity_new[k], dx);
      gradient += outer(g.velocity_new[k], gw);
    });
    if (u.transfer == Transfer::flip)
      p.velocity[i] = u.flip_ratio * (p.velocity[i] + dv) + (1 - u.flip_ratio) * v_pic;
    else
      p.velocity[i] = v_pic;
    if (affine) p.affine[i] = moment ? inv_inertia * moment_sum : gradient;
    if (!p.velocity_gradient.empty()) p.velocity_gradient[i] = mls ? p.affine[i] : gradient;
    if (advect == Advect::position) p.position[i] += dt * v_pic;
  }
}

/// L_p = sum_i v_i grad w_ip^T from the grid velocity v (for MLS sum_i w_ip v_i (x_i - x_p)^T
/// D_p^-1), and with Advect::position x_p += dt sum_i w_ip v_new_i.
template <int D, class S>
void g2p_velocity_gradient(const grid::Grid<D>& g, const grid::ParticleBlocks<D>& blocks, particles::ParticleSet<D>& p,
                           Transfer t, Real dt, Advect advect) {
  bool mls = false;
  Real inv_inertia = 0;
  if constexpr (supports_mls<S>) {
    mls = t == Transfer::mls;
    inv_inertia = Real(1) / (S::inertia * g.geometry.cell_size * g.geometry.cell_size);
  }
  for (std::size_t i : blocks.order) {
    Vec<D> v_new;
    Mat<D> moment_sum, gradient;
    for_each_node<D, S>(p, i, g, [&](Real w, const Vec<D>& gw, const Vec<D>& dx, std::size_t k) {
      v_new += w * g.velocity_new[k];
      moment_sum += outer(w * g.velocity[k], dx);
      gradient += outer(g.velocity[k], gw);
    });
    p.velocity_gradient[i] = mls ? inv_inertia * moment_sum : gradient;
    if (advect == Advect::position) p.position[i] += dt * v_new;
  }
}

}  // namespace materia::transfer::reference
