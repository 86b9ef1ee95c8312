// Multi-velocity-field contact (Bardenhagen et al. 2000, 2001): at every node two or more fields
// share, each field's velocity is compared with the centre-of-mass velocity (or a rigid body's)
// along its contact normal, and corrected by the contact law: no interpenetration, free
// separation, Coulomb friction. The correction is a nodal contact force f = m_k dv_k / dt; its sum
// per pair of fields is kept for contact.csv, and its reaction drives free rigid bodies.
#pragma once
#include <cstdint>
#include <vector>

#include "materia/contact/contact_law.hpp"
#include "materia/contact/logistic.hpp"
#include "materia/contact/rigid_body.hpp"
#include "materia/contact/surface.hpp"
#include "materia/grid/velocity_field.hpp"
#include "materia/parallel/exec.hpp"

namespace materia::contact {

/// Force on field a from field b (N), split along the normal and the tangent, summed over nodes.
template <int D>
struct PairForce {
  Vec<D> normal{}, tangential{};
  long nodes = 0;  ///< contact nodes of the pair (corrections made)
};

/// What one contact pass did.
template <int D>
struct ContactResult {
  std::vector<PairForce<D>> pair;   ///< fields x fields, row-major: [a * fields + b] is on a from b
  Real dissipated = 0;              ///< J, kinetic energy the corrections removed from the fields
  std::vector<Real> rigid_work;     ///< J, work done by each rigid body on the fields
  std::vector<Vec<D>> rigid_force;  ///< N, reaction force on each rigid body (indexed by rigid body)
  std::vector<Axial> rigid_torque;  ///< N m about each rigid body's centre
  /// Nodes where two rigid fields both have mass: rigid bodies do not act on each other, so there
  /// they pass through each other. The first pair met (fields, in block order), or -1.
  long rigid_overlap = 0;
  int rigid_a = -1, rigid_b = -1;
};

/// Apply the contact law on the velocities `velocity` (Grid::velocity or Grid::velocity_new) of
/// every shared node. Rigid fields' velocities must already hold the rigid motion. With `record`,
/// the forces, energies and rigid-body reactions of the pass are returned (dt in s).
template <int D>
ContactResult<D> apply_contact(std::vector<grid::VelocityField<D>>& fields, const std::vector<Surface<D>>& surfaces,
                               const ContactSettings& cs, std::vector<Vec<D>> grid::Grid<D>::*velocity, Real dt,
                               std::size_t rigid_bodies, const LogisticFits<D>* fits = nullptr) {
  constexpr int npb = grid::Grid<D>::nodes_per_block;
  constexpr int max_fields = 64;
  const std::size_t nf = fields.size();
  if (nf > max_fields) throw RunError("contact supports at most 64 velocity fields");
  const SharedBlocks<D> shared = shared_blocks(fields);
  const auto nb = static_cast<std::ptrdiff_t>(shared.keys.size());
  const Real h = fields.front().grid.geometry.cell_size;
  std::vector<ContactResult<D>> part(shared.keys.size());
  parallel::for_each_balanced(nb, 4, [&](std::ptrdiff_t q) {
    ContactResult<D>& res = part[static_cast<std::size_t>(q)];
    const std::int32_t* slot = shared.slots.data() + static_cast<std::size_t>(q) * nf;
    for (int l = 0; l < npb; ++l) {
      // The fields with mass at this node.
      int present[max_fields];
      std::size_t idx[max_fields];
      int n = 0, rigid = -1;
      for (std::size_t k = 0; k < nf; ++k) {
        if (slot[k] == grid::Grid<D>::no_slot) continue;
        const auto i = static_cast<std::size_t>(slot[k]) * npb + static_cast<std::size_t>(l);
        if (!(fields[k].grid.mass[i] > 0)) continue;
        present[n] = static_cast<int>(k);
        idx[n++] = i;
        if (rigid < 0 && fields[k].is_rigid()) rigid = static_cast<int>(k);
      }
      if (n < 2) continue;
      if (rigid >= 0)
        for (int c = 0; c < n; ++c)
          if (present[c] != rigid && fields[static_cast<std::size_t>(present[c])].is_rigid()) {
            if (res.rigid_overlap++ == 0) res.rigid_a = rigid, res.rigid_b = present[c];
            break;
          }
      // Reference velocity: the rigid body's, else the centre of mass of the fields.
      Vec<D> v_ref;
      std::size_t rigid_idx = 0;
      if (rigid >= 0) {
        for (int c = 0; c < n; ++c)
          if (present[c] == rigid) rigid_idx = idx[c];
        v_ref = (fields[static_cast<std::size_t>(rigid)].grid.*velocity)[rigid_idx];
      } else {
        Real m = 0;
        for (int c = 0; c < n; ++c) {
          const auto& g = fields[static_cast<std::size_t>(present[c])].grid;
          m += g.mass[idx[c]];
          v_ref += g.mass[idx[c]] * (g.*velocity)[idx[c]];
        }
        v_ref = (Real(1) / m) * v_ref;
      }
      Vec<D> gradient_sum;
      for (int c = 0; c < n; ++c) gradient_sum += surfaces[static_cast<std::size_t>(present[c])].gradient[idx[c]];
      // Every field's correction is formed from the velocities before any is applied, so that the
      // two fields of a pair see the same gap and get equal and opposite impulses.
      Vec<D> v0[max_fields];
      for (int c = 0; c < n; ++c) v0[c] = (fields[static_cast<std::size_t>(present[c])].grid.*velocity)[idx[c]];
      for (int c = 0; c < n; ++c) {
        const auto k = static_cast<std::size_t>(present[c]);
        if (fields[k].is_rigid()) continue;
        auto& g = fields[k].grid;
        const std::size_t i = idx[c];
        const Real m_k = g.mass[i];
        // The other field of the pair: the rigid body, or the heaviest other field.
        int other = rigid;
        if (other < 0) {
          Real heaviest = -1;
          for (int e = 0; e < n; ++e)
            if (e != c) {
              const Real me = fields[static_cast<std::size_t>(present[e])].grid.mass[idx[e]];
              if (me > heaviest) heaviest = me, other = present[e];
            }
        }
        const auto o = static_cast<std::size_t>(other);
        std::size_t io = 0;
        int oc = 0;
        for (int e = 0; e < n; ++e)
          if (present[e] == other) io = idx[e], oc = e;
        // Outward normal of field k: sum_p s_p grad N_i(x_p) points out of the body at its surface.
        // Against a rigid body its own gradient is used, -g_rigid (Nairn's rigid contact): a rigid
        // surface is exact where it is flat, and a deformable body's corner normals would otherwise
        // hold it back when it slides along the surface.
        // The logistic-regression plane of the node's particle clouds, where it was fitted.
        const LogisticFit<D>* fit = fits ? fits->find(static_cast<std::size_t>(q), l, k) : nullptr;
        const Vec<D>& gk = surfaces[k].gradient[i];
        Vec<D> outward = rigid >= 0 ? Vec<D>(-1 * surfaces[static_cast<std::size_t>(rigid)].gradient[rigid_idx])
                         : cs.normal == NormalKind::logistic && fit ? fit->normal
                         : cs.normal == NormalKind::average || cs.normal == NormalKind::logistic
                             ? Vec<D>(gk + gk - gradient_sum)
                             : gk;
        const Real len = norm(outward);
        if (!(len > 0)) continue;
        outward = (Real(1) / len) * outward;
        const Vec<D>& v_k = v0[c];
        bool compressed = false;
        if (cs.compression) {
          const Mat<D>& ms = surfaces[k].mass_stress[i];  // m_k sigma_k
          compressed = dot(outward, ms * outward) < 0;
        }
        Vec<D> dv = coulomb_correction<D>(v_k, v_ref, outward, cs.mu(k, o), compressed);
        if (!(dot(dv, dv) > 0)) continue;
        if (cs.detection != Detection::nodes) {
          const auto& go = fields[o].grid;
          const Vec<D> xk = (Real(1) / m_k) * surfaces[k].mass_position[i];
          const Vec<D> xo = (Real(1) / go.mass[io]) * surfaces[o].mass_position[io];
          // The clouds' separation where a logistic plane was fitted, else the extrapolated positions'.
          const Real now =
              cs.detection == Detection::logistic && fit
                  ? fit->gap
                  : surface_gap<D>(cs, xk, xo, g.geometry.node_position(g.node_ijk(static_cast<Index>(i))), outward, h);
          const Real gap = now + dt * dot(v0[oc] - v_k, outward);  // predicted to the end of the step
          const Real factor = detection_factor(cs, gap, h);
          if (factor <= 0) continue;
          dv = factor * dv;
        }
        (g.*velocity)[i] = v_k - dv;
        const Vec<D> impulse = -m_k * dv;  // N s on field k
        // Friction work: the impulse against the slip velocity that remains, -J . (v_k' - v_ref) >= 0.
        // The normal part does no work after the correction ((v_k' - v_ref) . n = 0); the kinetic
        // energy the correction removes at nodes (the grid's inelastic impact, large at nodes of
        // tiny mass) is not booked: it shows in the energy balance as the scheme's own loss.
        res.dissipated -= dot(impulse, (g.*velocity)[i] - v_ref);
        if (res.pair.empty()) res.pair.resize(nf * nf);
        PairForce<D>& pf = res.pair[k * nf + o];
        const Vec<D> f = (Real(1) / dt) * impulse;
        const Vec<D> fn = dot(f, outward) * outward;
        pf.normal += fn;
        pf.tangential += f - fn;
        pf.nodes += 1;
        if (rigid >= 0 && fields[o].is_rigid()) {
          if (res.rigid_force.empty()) {
            res.rigid_force.resize(rigid_bodies);
            res.rigid_torque.resize(rigid_bodies);
            res.rigid_work.resize(rigid_bodies);
          }
          const auto r = static_cast<std::size_t>(fields[o].rigid);
          res.rigid_force[r] -= f;
          res.rigid_work[r] += dot(impulse, v_ref);
          const auto x_node = g.geometry.node_position(g.node_ijk(static_cast<Index>(i)));
          res.rigid_torque[r] -= cross(as_axial(x_node), as_axial(f));  // about the origin; shifted later
        }
      }
    }
  });
  // Sum the block partials in block order: the totals do not depend on the thread count.
  ContactResult<D> total;
  total.pair.resize(nf * nf);
  total.rigid_force.resize(rigid_bodies);
  total.rigid_torque.resize(rigid_bodies);
  total.rigid_work.resize(rigid_bodies);
  for (const auto& r : part) {
    if (r.rigid_overlap > 0 && total.rigid_overlap == 0) total.rigid_a = r.rigid_a, total.rigid_b = r.rigid_b;
    total.rigid_overlap += r.rigid_overlap;
    total.dissipated += r.dissipated;
    for (std::size_t k = 0; k < r.pair.size(); ++k) {
      total.pair[k].normal += r.pair[k].normal;
      total.pair[k].tangential += r.pair[k].tangential;
      total.pair[k].nodes += r.pair[k].nodes;
    }
    for (std::size_t k = 0; k < r.rigid_force.size(); ++k) {
      total.rigid_force[k] += r.rigid_force[k];
      total.rigid_torque[k] += r.rigid_torque[k];
      total.rigid_work[k] += r.rigid_work[k];
    }
  }
  return total;
}

}  // namespace materia::contact
