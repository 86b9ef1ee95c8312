// The nodal quantities contact needs beyond mass and momentum, per velocity field: the gradient
// that gives the contact normal, and the mass-weighted particle position that locates the field's
// surface for distance-based detection. One extra P2G pass per field, parallel by block colour
// like the main deposit, so the sums do not depend on the thread count.
#pragma once
#include <vector>

#include "materia/contact/contact_law.hpp"
#include "materia/grid/velocity_field.hpp"
#include "materia/particles/particle_set.hpp"
#include "materia/transfer/p2g.hpp"

namespace materia::contact {

/// Per stored node of one field.
template <int D>
struct Surface {
  std::vector<Vec<D>> gradient;       ///< sum_p s_p grad N_i(x_p): s_p = m_p (kg/m) or V_p (m^2 in 3D: m^D / m)
  std::vector<Vec<D>> mass_position;  ///< sum_p m_p N_i(x_p) x_p (kg m); / m_i gives the extrapolated position
  std::vector<Mat<D>> mass_stress;    ///< sum_p m_p N_i(x_p) sigma_p (kg Pa), only for contact.compression
};

/// Deposit the gradient (of mass or volume, as the normal asks), the mass-weighted position and,
/// with Stress (the compression criterion), the mass-weighted stress of the field's particles on
/// its stored nodes.
template <int D, class S, bool Stress>
void deposit_surface_kernel(const particles::ParticleSet<D>& p, const grid::VelocityField<D>& f, NormalKind normal,
                            Surface<D>& s) {
  using transfer::LocalGrid;
  using V = Lanes<lane_count(2 * D + (Stress ? D * D : 0))>;
  const auto& g = f.grid;
  const auto n = static_cast<std::size_t>(g.size());
  s.gradient.assign(n, Vec<D>{});
  s.mass_position.assign(n, Vec<D>{});
  if constexpr (Stress) s.mass_stress.assign(n, Mat<D>{});
  constexpr auto& offsets = transfer::StencilOffsets<D, S::width>::local;
  const bool by_mass = normal == NormalKind::mass_gradient;
  const std::size_t failed = grid::for_each_bin_by_colour(f.blocks, [&](std::size_t q) {
    struct SurfaceGrid;
    V* const acc = f.blocks.scratch.template get<SurfaceGrid, V>(LocalGrid<D>::size);  // zero between bins
    const auto& bin = f.blocks.bins[q];
    const auto corner = LocalGrid<D>::corner(bin.coord);
    std::size_t bad = transfer::no_failure;
    for (std::size_t j = bin.begin; j < bin.end; ++j) {
      const std::size_t i = f.blocks.order[j];
      shape::Weights<D, S> wt;
      if (!transfer::particle_weights<D, S>(p, i, g.geometry, wt)) {
        bad = std::min(bad, i);
        continue;
      }
      V* const at = acc + LocalGrid<D>::index(wt.base, corner);
      const Real weight = by_mass ? p.mass[i] : p.volume(i);
      V mx{};
      for (int a = 0; a < D; ++a) mx[D + a] = p.mass[i] * p.position[i][a];
      if constexpr (Stress)
        for (int a = 0; a < D * D; ++a) mx[2 * D + a] = p.mass[i] * p.stress[i].c[static_cast<std::size_t>(a)];
      shape::for_each_weight<D, S, true>(wt, [&](int k, Real w, const Vec<D>& gw, const std::array<int, D>&) {
        V c = w * mx;
        for (int a = 0; a < D; ++a) c[a] += weight * gw[a];
        at[offsets[static_cast<std::size_t>(k)]] += c;
      });
    }
    transfer::for_each_reached_node<D>(bin, [&](int kk, std::ptrdiff_t st) {
      V& r = acc[static_cast<std::size_t>(kk)];
      const auto gs = static_cast<std::size_t>(st);
      for (int a = 0; a < D; ++a) {
        s.gradient[gs][a] += r[a];
        s.mass_position[gs][a] += r[D + a];
      }
      if constexpr (Stress)
        for (int a = 0; a < D * D; ++a) s.mass_stress[gs].c[static_cast<std::size_t>(a)] += r[2 * D + a];
      r = V{};
    });
    return bad;
  });
  if (failed != transfer::no_failure) transfer::throw_domain_too_large(p, failed);
}

template <int D, class S>
void deposit_surface(const particles::ParticleSet<D>& p, const grid::VelocityField<D>& f, NormalKind normal,
                     bool stress, Surface<D>& s) {
  if (stress)
    deposit_surface_kernel<D, S, true>(p, f, normal, s);
  else
    deposit_surface_kernel<D, S, false>(p, f, normal, s);
}

}  // namespace materia::contact
