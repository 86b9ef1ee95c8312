// The plain reference P2G: particle by particle, node by node, straight into the grid (the
// textbook loop of mpm88). No local grids, lanes, sum factorisation or threads: the fast passes
// (transfer/p2g.hpp) are checked against it, and a port to another processor starts from it.
#pragma once
#include "materia/transfer/p2g.hpp"

namespace materia::transfer::reference {

/// m_i = sum_p w_ip m_p;  (m v)_i = sum_p w_ip m_p (v_p + C_p (x_i - x_p))  (Jiang et al. 2015, eq. 11);
/// f_i = -sum_p V_p sigma_p grad w_ip + sum_p w_ip m_p b_p, with grad w_ip = w_ip D_p^-1 (x_i - x_p)
/// for MLS (Hu et al. 2018, eq. 17). The particles run in bin order (each bin's reached nodes are
/// kept in blocks.reached for the passes that read them), serially.
template <int D, class S>
void p2g(const particles::ParticleSet<D>& p, grid::ParticleBlocks<D>& blocks, grid::Grid<D>& g, Transfer t,
         Deposit what, bool body) {
  const bool momentum = deposits_momentum(what), force = deposits_force(what);
  const bool affine = is_affine(t);
  const Real h = g.geometry.cell_size;
  bool mls = false;
  Real inv_inertia = 0;  // 1 / (D_p h^2) of the MLS gradient
  if constexpr (supports_mls<S>) {
    mls = t == Transfer::mls;
    inv_inertia = Real(1) / (S::inertia * h * h);
  }
  blocks.reached.resize(blocks.bins.size());
  for (std::size_t q = 0; q < blocks.bins.size(); ++q) {
    const auto& bin = blocks.bins[q];
    const auto corner = LocalGrid<D>::corner(bin.coord);
    grid::NodeBox<D> box;
    for (std::size_t j = bin.begin; j < bin.end; ++j) {
      const std::size_t i = blocks.order[j];
      shape::Weights<D, S> wt;
      if (!particle_weights<D, S>(p, i, g.geometry, wt)) throw_domain_too_large(p, i);
      box.add(wt.base, corner, S::width);
      const Real m = p.mass[i], volume = p.volume(i);
      shape::for_each_weight<D, S, true>(wt, [&](int, Real w, const Vec<D>& grad_w, const std::array<int, D>& o) {
        std::array<int, D> node{};
        for (int a = 0; a < D; ++a)
          node[static_cast<std::size_t>(a)] = wt.base[static_cast<std::size_t>(a)] + o[static_cast<std::size_t>(a)];
        const auto k = static_cast<std::size_t>(g.node_index(node));
        const Vec<D> dx = g.geometry.node_position(node) - p.position[i];  // x_i - x_p
        if (momentum) {
          g.mass[k] += w * m;
          Vec<D> v = p.velocity[i];
          if (affine) v += p.affine[i] * dx;
          g.momentum[k] += (w * m) * v;
        }
        if (force) {
          const Vec<D> gw = mls ? (w * inv_inertia) * dx : grad_w;
          g.force[k] -= volume * (p.stress[i] * gw);
          if (body) g.external_force[k] += (w * m) * p.body_force[i];
        }
      });
    }
    blocks.reached[q] = box;
  }
}

}  // namespace materia::transfer::reference
