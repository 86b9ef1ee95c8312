// Particle-to-grid transfers: mass, momentum (with the APIC/MLS affine term), internal and
// external force, in one pass per step where the scheme allows. Parallel scatter by block colour
// through block-local grids, so every node sum has a fixed order.
#pragma once
#include "materia/core/error.hpp"
#include "materia/core/prefetch.hpp"
#include "materia/grid/grid.hpp"
#include "materia/grid/particle_blocks.hpp"
#include "materia/particles/particle_set.hpp"
#include "materia/shape/weights.hpp"
#include "materia/transfer/cpu/fast_paths.hpp"
#include "materia/transfer/cpu/p2g_linear.hpp"
#include "materia/transfer/cpu/p2g_mls.hpp"
#include "materia/transfer/deposit.hpp"
#include "materia/transfer/local_grid.hpp"
#include "materia/transfer/separable.hpp"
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
template <int D, class S>
inline bool particle_stencil(const particles::ParticleSet<D>& p, std::size_t i, const grid::GridGeometry<D>& geo,
                             shape::StencilOf<D, S>& st) {
  return shape::compute_stencil<D, S>(geo, p.position[i], particle_domain<D, S>(p, i), st);
}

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

/// The failure of a particle whose CPDI domain outgrew the stencil.
template <int D>
[[noreturn]] inline void throw_domain_too_large(const particles::ParticleSet<D>& p, std::size_t i) {
  throw RunError("particle " + std::to_string(p.id[i]) +
                 ": its particle domain (cpdi or cpgimp) has grown past what the stencil holds (stretched too far); "
                 "use a finer particle seeding or shape = \"bspline2\"");
}

/// m_i = sum_p w_ip m_p;  (m v)_i = sum_p w_ip m_p (v_p + C_p (x_i - x_p))  (Jiang et al. 2015, eq. 11;
/// no affine term for PIC/FLIP);
/// f_i = -sum_p V_p sigma_p grad w_ip + sum_p w_ip m_p b_p (internal force from the Cauchy stress in
/// the current volume V_p = J V0; body forces b_p per unit mass; gravity is added on the grid), with
/// grad w_ip replaced by w_ip D_p^-1 (x_i - x_p) for MLS (Hu et al. 2018, eq. 17).
///
/// Per particle the node record is u_i = u_0 + sum_a T_a[o_a] (the affine terms are linear in the
/// node offset o), and record_i += w_ip u_i (+ sum_b dw_b G_b for gradient forces): a few vector
/// operations per node. Each bin accumulates into its thread's local grid in particle order, then
/// adds it to the grid; bins run colour by colour (grid/particle_blocks.hpp), so every node sum has
/// a fixed order. Each bin's reached nodes are kept in blocks.reached for the G2P passes.
template <int D, class S, Transfer T, Deposit What, bool Body>
void p2g_kernel(const particles::ParticleSet<D>& p, grid::ParticleBlocks<D>& blocks, grid::Grid<D>& g) {
  constexpr bool momentum = (static_cast<int>(What) & 1) != 0, force = (static_cast<int>(What) & 2) != 0;
  constexpr bool mls = uses_mls_gradient<S, T>;
  constexpr bool grad = force && !mls;
  constexpr bool affine = (momentum && is_affine(T)) || (force && mls);  // records depend on the offset
  using Ln = DepositLanes<D, Body>;
  using V = Lanes<Ln::count>;
  constexpr int W = S::width;
  constexpr auto& offsets = StencilOffsets<D, W>::local;
  const Real h = g.geometry.cell_size;
  [[maybe_unused]] Real mls_force_factor = 0;
  if constexpr (mls) mls_force_factor = Real(-1) / (S::inertia * h * h);
  blocks.reached.resize(blocks.bins.size());
  const std::size_t failed = grid::for_each_bin_by_colour(blocks, [&](std::size_t q) {
    V* const acc = blocks.scratch.template get<LocalGridTag, V>(LocalGrid<D>::size);  // zero between bins
    const auto& bin = blocks.bins[q];
    const auto corner = LocalGrid<D>::corner(bin.coord);
    NodeBox<D> box;
    std::size_t bad = no_failure;
    for (std::size_t j = bin.begin; j < bin.end; ++j) {
      const std::size_t i = blocks.order[j];
      if (j + prefetch_distance < bin.end) {  // the records read a few particles ahead (core/prefetch.hpp)
        const std::size_t n = blocks.order[j + prefetch_distance];
        if constexpr (force) {
          prefetch_read(p.deformation[n]);
          prefetch_read(p.stress[n]);
        }
        if constexpr (momentum && is_affine(T)) prefetch_read(p.affine[n]);
      }
      shape::Weights<D, S> wt;
      if (!particle_weights<D, S>(p, i, g.geometry, wt)) {
        bad = std::min(bad, i);
        continue;
      }
      box.add(wt.base, corner, W);
      V* const at = acc + LocalGrid<D>::index(wt.base, corner);
      const Vec<D> d0 = g.geometry.node_position(wt.base) - p.position[i];
      const Real m = p.mass[i];
      // u_0 and the record-layout columns A_a of the affine terms (lanes of momentum: m C(:, a);
      // of force: MLS -V sigma(:, a) / (D_p h^2)), so that u_i = u_0 + h sum_a o_a A_a.
      V u0{};
      [[maybe_unused]] V column[D]{};
      [[maybe_unused]] V gradient_force[D]{};
      if constexpr (momentum) {
        u0[Ln::mass] = m;
        for (int r = 0; r < D; ++r) u0[Ln::momentum + r] = m * p.velocity[i][r];
      }
      if constexpr (force) {
        const Real vol = p.volume(i);
        const Mat<D>& sigma = p.stress[i];
        if constexpr (mls) {
          for (int a = 0; a < D; ++a)
            for (int r = 0; r < D; ++r) column[a][Ln::force + r] = sigma(r, a);
          const Real k = vol * mls_force_factor;
          for (int a = 0; a < D; ++a) column[a] *= k;
        } else {
          for (int b = 0; b < D; ++b)
            for (int r = 0; r < D; ++r) gradient_force[b][Ln::force + r] = -vol * sigma(r, b);
        }
        if constexpr (Body)
          for (int r = 0; r < D; ++r) u0[Ln::external + r] = m * p.body_force[i][r];
      }
      if constexpr (momentum && is_affine(T)) {
        const Mat<D>& C = p.affine[i];
        for (int a = 0; a < D; ++a) {
          V cc{};
          for (int r = 0; r < D; ++r) cc[Ln::momentum + r] = C(r, a);
          column[a] += m * cc;
        }
      }
      if constexpr (affine)
        for (int a = 0; a < D; ++a) u0 += d0[a] * column[a];
      if constexpr (shape::is_tensor_product<S>) {
        separable_scatter<D, S, Ln::count, affine, grad>(wt, at, Real(1), u0, V{}, column, gradient_force, h);
      } else {
        shape::for_each_weight<D, S, grad>(wt, [&](int n, Real w, const Vec<D>& gw, const std::array<int, D>& o) {
          V u = u0;
          if constexpr (affine)
            for (int a = 0; a < D; ++a)
              if (const int oa = o[static_cast<std::size_t>(a)]; oa != 0) u += (h * static_cast<Real>(oa)) * column[a];
          V c = w * u;
          if constexpr (grad)
            for (int b = 0; b < D; ++b) c += gw[b] * gradient_force[b];
          at[offsets[static_cast<std::size_t>(n)]] += c;
        });
      }
    }
    add_local_grid<D, What, Body>(bin, box, acc, g);  // and zero it for the next bin
    blocks.reached[q] = box;
    return bad;
  });
  if (failed != no_failure) throw_domain_too_large(p, failed);
}

/// Deposit `what` of every particle on the grid; `body` says whether particles carry body forces.
template <int D, class S>
void p2g(const particles::ParticleSet<D>& p, grid::ParticleBlocks<D>& blocks, grid::Grid<D>& g, Transfer t,
         Deposit what, bool body) {
  auto run = [&]<Transfer T>() {
    auto with_body = [&]<Deposit W>() {
      if constexpr (p2g_in_lanes<D, S, T, W>) {
        if (body)
          linear_lanes::p2g<W, true>(p, blocks, g);
        else
          linear_lanes::p2g<W, false>(p, blocks, g);
      } else if (body) {
        p2g_kernel<D, S, T, W, true>(p, blocks, g);
      } else if constexpr (p2g_setup_in_lanes<D, S, T>) {
        mls_lanes::p2g<W>(p, blocks, g);
      } else {
        p2g_kernel<D, S, T, W, false>(p, blocks, g);
      }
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
