// Particle-to-grid transfers: mass, momentum (with the APIC/MLS affine term), internal and
// external force, in one pass per step where the scheme allows. Parallel scatter by block colour
// through block-local grids, so every node sum has a fixed order.
#pragma once
#include "materia/core/error.hpp"
#include "materia/grid/grid.hpp"
#include "materia/grid/particle_blocks.hpp"
#include "materia/particles/particle_set.hpp"
#include "materia/shape/weights.hpp"
#include "materia/transfer/local_grid.hpp"
#include "materia/transfer/transfer.hpp"

namespace materia::transfer {

/// The particle domain the stencil of S reads, in the current configuration (m): CPDI the deformed
/// vectors r_a = F r_a^0; cpGIMP the half-lengths lp_a = lp0_a |F e_a| (the stretch of the domain's
/// a-th edge, unchanged by a rigid rotation); uGIMP the initial half-lengths.
template <int D, class S>
inline Mat<D> particle_domain(const particles::ParticleSet<D>& p, std::size_t i) {
  if constexpr (std::is_same_v<S, shape::Cpdi>) {
    return p.deformation[i] * p.domain0[i];
  } else if constexpr (std::is_same_v<S, shape::CpGimp>) {
    Mat<D> lp;
    const Mat<D>& F = p.deformation[i];
    for (int a = 0; a < D; ++a) {
      Real stretch2 = 0;
      for (int b = 0; b < D; ++b) stretch2 += F(b, a) * F(b, a);
      lp(a, a) = p.domain0[i](a, a) * std::sqrt(stretch2);
    }
    return lp;
  } else if constexpr (std::is_same_v<S, shape::Gimp>) {
    return p.domain0[i];
  } else {
    return Mat<D>{};  // linear and B-splines read no particle domain
  }
}

/// Stencil of particle i. False if its CPDI or cpGIMP domain spans more nodes than the stencil.
template <int D, class S, bool Grad = true>
inline bool particle_stencil(const particles::ParticleSet<D>& p, std::size_t i, const grid::GridGeometry<D>& geo,
                             shape::StencilOf<D, S>& st) {
  return shape::compute_stencil<D, S, Grad>(geo, p.position[i], particle_domain<D, S>(p, i), st);
}

/// True when a pass with transfer T needs the weight gradients: everything but MLS, whose force
/// and velocity gradient use w_ip D_p^-1 (x_i - x_p) instead (Hu et al. 2018, eq. 17).
template <class S, Transfer T>
inline constexpr bool uses_mls_gradient = T == Transfer::mls&& supports_mls<S>;

/// Weights of particle i. False if its CPDI or cpGIMP domain spans more nodes than the stencil.
template <int D, class S>
inline bool particle_weights(const particles::ParticleSet<D>& p, std::size_t i, const grid::GridGeometry<D>& geo,
                             shape::Weights<D, S>& wt) {
  return shape::compute_weights<D, S>(geo, p.position[i], particle_domain<D, S>(p, i), wt);
}

/// Position of a stencil node relative to the particle (m): d0 + h * offset, d0 = x_base - x_p.
template <int D>
inline Vec<D> node_offset(const Vec<D>& d0, const std::array<int, D>& o, Real h) {
  Vec<D> dx = d0;
  for (int a = 0; a < D; ++a) dx[a] += h * static_cast<Real>(o[static_cast<std::size_t>(a)]);
  return dx;
}

/// Size the thread's local-grid fields that a pass uses.
template <class T>
inline void ensure_size(std::vector<T>& v, int n) {
  if (v.size() != static_cast<std::size_t>(n)) v.assign(static_cast<std::size_t>(n), T{});
}

/// The failure of a particle whose CPDI domain outgrew the stencil.
template <int D>
[[noreturn]] inline void throw_domain_too_large(const particles::ParticleSet<D>& p, std::size_t i) {
  throw RunError("particle " + std::to_string(p.id[i]) +
                 ": its particle domain (cpdi or cpgimp) has grown past what the stencil holds (stretched too far); "
                 "use a finer particle seeding or shape = \"bspline2\"");
}

/// No particle failed a parallel pass.
inline constexpr std::size_t no_failure = static_cast<std::size_t>(-1);

/// What a P2G pass deposits: mass and momentum, internal and body forces, or both.
enum class Deposit { momentum = 1, force = 2, all = 3 };

/// m_i = sum_p w_ip m_p;  (m v)_i = sum_p w_ip m_p (v_p + C_p (x_i - x_p))  (Jiang et al. 2015, eq. 11;
/// no affine term for PIC/FLIP);
/// f_i = -sum_p V_p sigma_p grad w_ip + sum_p w_ip m_p b_p (internal force from the Cauchy stress in
/// the current volume V_p = J V0; body forces b_p per unit mass; gravity is added on the grid), with
/// grad w_ip replaced by w_ip D_p^-1 (x_i - x_p) for MLS (Hu et al. 2018, eq. 17).
/// Each bin accumulates into its thread's local grid in particle order, then adds it to the grid;
/// bins run colour by colour (grid/particle_blocks.hpp), so every node sum has a fixed order.
template <int D, class S, Transfer T, Deposit What, bool Body>
void p2g_kernel(const particles::ParticleSet<D>& p, const grid::ParticleBlocks<D>& blocks, grid::Grid<D>& g) {
  constexpr bool momentum = (static_cast<int>(What) & 1) != 0, force = (static_cast<int>(What) & 2) != 0;
  constexpr bool mls = uses_mls_gradient<S, T>;
  constexpr bool grad = force && !mls;
  constexpr int W = S::width;
  constexpr auto& offsets = StencilOffsets<D, W>::local;
  const Real h = g.geometry.cell_size;
  const std::size_t failed = grid::for_each_bin_by_colour(blocks, [&](std::size_t q) {
    static thread_local LocalGrid<D> lg;
    if constexpr (momentum) ensure_size(lg.mass, LocalGrid<D>::size), ensure_size(lg.momentum, LocalGrid<D>::size);
    if constexpr (force) ensure_size(lg.force, LocalGrid<D>::size);
    if constexpr (force && Body) ensure_size(lg.external_force, LocalGrid<D>::size);
    Real* mass = lg.mass.data();
    Vec<D>* mom = lg.momentum.data();
    Vec<D>* frc = lg.force.data();
    Vec<D>* ext = lg.external_force.data();
    const auto& bin = blocks.bins[q];
    const auto corner = LocalGrid<D>::corner(bin.coord);
    std::size_t bad = no_failure;
    for (std::size_t j = bin.begin; j < bin.end; ++j) {
      const std::size_t i = blocks.order[j];
      shape::Weights<D, S> wt;
      if (!particle_weights<D, S>(p, i, g.geometry, wt)) {
        bad = std::min(bad, i);
        continue;
      }
      Real* const m_at = mass + LocalGrid<D>::index(wt.base, corner);
      Vec<D>* const mom_at = mom + LocalGrid<D>::index(wt.base, corner);
      Vec<D>* const f_at = frc + LocalGrid<D>::index(wt.base, corner);
      Vec<D>* const e_at = ext + LocalGrid<D>::index(wt.base, corner);
      const Vec<D> d0 = g.geometry.node_position(wt.base) - p.position[i];
      const Real m = p.mass[i];
      [[maybe_unused]] const Vec<D> mv = m * p.velocity[i];
      [[maybe_unused]] shape::AffineTable<D, W> affine, mls_force;
      if constexpr (momentum && is_affine(T)) affine = shape::AffineTable<D, W>(m * p.affine[i], d0, h);
      [[maybe_unused]] Mat<D> vs;
      if constexpr (force) vs = p.volume(i) * p.stress[i];
      if constexpr (force && mls) mls_force = shape::AffineTable<D, W>((Real(-1) / (S::inertia * h * h)) * vs, d0, h);
      [[maybe_unused]] Vec<D> fb;
      if constexpr (force && Body) fb = m * p.body_force[i];
      shape::for_each_weight<D, S, grad>(wt, [&](int n, Real w, const Vec<D>& gw, const std::array<int, D>& o) {
        const auto k = static_cast<std::size_t>(offsets[static_cast<std::size_t>(n)]);
        if constexpr (momentum) {
          m_at[k] += w * m;
          if constexpr (is_affine(T))
            mom_at[k] += w * (mv + affine.at(o));
          else
            mom_at[k] += w * mv;
        }
        if constexpr (force) {
          if constexpr (mls)
            f_at[k] += w * mls_force.at(o);
          else
            f_at[k] -= vs * gw;
          if constexpr (Body) e_at[k] += w * fb;
        }
      });
    }
    for_each_reached_node<D>(bin, [&](int kk, std::ptrdiff_t s) {
      const auto k = static_cast<std::size_t>(kk);
      const auto gs = static_cast<std::size_t>(s);
      if constexpr (momentum) {
        g.mass[gs] += lg.mass[k];
        g.momentum[gs] += lg.momentum[k];
        lg.mass[k] = 0;
        lg.momentum[k] = Vec<D>{};
      }
      if constexpr (force) {
        g.force[gs] += lg.force[k];
        lg.force[k] = Vec<D>{};
        if constexpr (Body) {
          g.external_force[gs] += lg.external_force[k];
          lg.external_force[k] = Vec<D>{};
        }
      }
    });
    return bad;
  });
  if (failed != no_failure) throw_domain_too_large(p, failed);
}

/// Deposit `what` of every particle on the grid; `body` says whether particles carry body forces.
template <int D, class S>
void p2g(const particles::ParticleSet<D>& p, const grid::ParticleBlocks<D>& blocks, grid::Grid<D>& g, Transfer t,
         Deposit what, bool body) {
  auto run = [&]<Transfer T>() {
    auto with_body = [&]<Deposit W>() {
      if (body)
        p2g_kernel<D, S, T, W, true>(p, blocks, g);
      else
        p2g_kernel<D, S, T, W, false>(p, blocks, g);
    };
    switch (what) {
      case Deposit::momentum: with_body.template operator()<Deposit::momentum>(); break;
      case Deposit::force: with_body.template operator()<Deposit::force>(); break;
      case Deposit::all: with_body.template operator()<Deposit::all>(); break;
    }
  };
  with_transfer(t, run);
}

}  // namespace materia::transfer
