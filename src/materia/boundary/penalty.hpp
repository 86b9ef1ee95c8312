// Penalty obstacles (method = "penalty"): an elastic spring pushes each particle that touches the
// obstacle out along its normal, as a force on the grid, and Coulomb friction acts on the grid
// velocities, bounded by the springs' impulse at each node.
//
// The spring. A particle of size s = V0^(1/3) touches the obstacle when its distance phi < s / 2 and
// then feels f_p = k (s / 2 - phi) n with k = M s, M = rho c0^2 the longitudinal modulus at rest (c0:
// the body's wave speed), so k / m_p = c0^2 / s^2 =: omega^2, capped at 1 / dt^2 (omega dt <= 1, inside
// the explicit limit 2; with a step of CFL h / c0 and s = h / 2, omega dt = 2 CFL). The forces are
// taken at the positions of the step's start and added to the nodes' external force,
//   f_ext,i += sum_p N_i(x_p) f_p,
// like a body force: the grid update applies them with gravity (symplectic Euler), and their work
// is booked by the same midpoint rule as gravity's, sum_i dt f_i . (v_i + v_i') / 2, which balances
// the kinetic energy of the update exactly. A body resting on the springs has zero velocities on the
// grid, so it books no work.
//
// The friction. Each node's share of the springs' impulse over the step, J_i = dt sum_p N_i(x_p) f_p,
// bounds the change of its tangential velocity against the obstacle at rest: with n_i = J_i / |J_i|,
// v_t = v - (v . n_i) n_i loses min(|v_t|, mu |J_i| / m_i) (all of it for "stick"). This is the
// Coulomb law of multi-field contact (Bardenhagen et al. 2001) with the springs' impulse in place of
// the normal correction; as there, the friction work booked is the impulse against the slip that
// remains, -J_t . v'. Acting where the grid update acts, it holds a body the friction can hold.
// The designs this replaced (kicks on the particles) and why: docs/design/boundaries.md#penalty-obstacles.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>
#include "materia/core/coulomb.hpp"

#include "materia/boundary/obstacle.hpp"
#include "materia/parallel/exec.hpp"
#include "materia/shape/weights.hpp"
#include "materia/transfer/p2g.hpp"

namespace materia::boundary {

/// Record in `found` the particles of [i0, i1) within reach of the springs, in order. With
/// `push_out`, a particle inside the obstacle is first put back on its surface (push_out's law, one
/// distance query for both; the kinetic energy its collider removes is not booked, as push_out's is
/// not by its callers). Returns the number of particles put back. S gives the domain the weights
/// read; `wave_speed_of_material` the c0 of a material index.
template <class S, class WaveSpeedOf>
inline long find_penalty_contacts(const Obstacle& ob, particles::ParticleSet<3>& p, std::size_t i0, std::size_t i1,
                                  WaveSpeedOf&& wave_speed_of_material, bool push_out,
                                  std::vector<PenaltyContact>& found) {
  constexpr std::size_t chunk = 4096;  // fixed chunks: the record has a fixed order
  const std::size_t chunks = (i1 - i0 + chunk - 1) / chunk;
  std::vector<std::vector<PenaltyContact>> part(chunks);
  std::vector<long> pushed(chunks, 0);
  const Real margin = detail::push_out_margin(ob);
  const auto nc = static_cast<std::ptrdiff_t>(chunks);
  const std::size_t deep = parallel::min_over_balanced(nc, 1, static_cast<std::size_t>(-1), [&](std::ptrdiff_t c) {
    std::size_t deep = static_cast<std::size_t>(-1);
    const auto q = static_cast<std::size_t>(c);
    Real unbooked = 0;  // the push-out's kinetic-energy loss (see above)
    for (std::size_t i = i0 + q * chunk; i < std::min(i1, i0 + (q + 1) * chunk); ++i) {
      Vec<3> grad;
      Real d = ob.phi(p.position[i], &grad);
      if (push_out && !detail::push_out_particle(ob, p, i, margin, d, grad, pushed[q], unbooked)) {
        deep = std::min(deep, i);
        continue;
      }
      if (d > 0 && 8 * d * d * d >= p.volume0[i]) continue;  // d >= s / 2: out of reach, without the cube root
      const Real size = std::cbrt(p.volume0[i]);
      const Real delta = Real(0.5) * size - d;
      if (!(delta > 0)) continue;
      const Vec<3> n = unit_normal(grad);
      if (norm(n) == 0) continue;
      const Real c0 = wave_speed_of_material(p.material[i]);
      part[q].push_back(PenaltyContact{p.position[i], transfer::particle_domain<3, S>(p, i), p.mass[i], delta,
                                       c0 * c0 / (size * size), n});
    }
    return deep;
  });
  if (deep != static_cast<std::size_t>(-1)) detail::throw_too_deep(ob, p, deep);
  found.clear();
  long total = 0;
  for (std::size_t q = 0; q < chunks; ++q) {
    found.insert(found.end(), part[q].begin(), part[q].end());
    total += pushed[q];
  }
  return total;
}

/// The spring force of contact c over a step of dt (N; zero without a spring, c0 = 0).
inline Vec<3> spring_force(const PenaltyContact& c, Real dt) {
  const Real omega2 = std::min(c.omega2, Real(1) / (dt * dt));
  return (c.mass * omega2 * c.delta) * c.normal;
}

/// Add the springs' forces of `contacts` to the external force of grid g, and list each node's share
/// of their impulse over dt in `shares`, ascending by node (summed in the order of `contacts`, so
/// nothing depends on the thread count). Returns the springs' impulse (N s).
template <class S>
inline Vec<3> deposit_penalty_forces(const std::vector<PenaltyContact>& contacts, grid::Grid<3>& g, Real dt,
                                     std::vector<NodeImpulse>& shares) {
  shares.clear();
  Vec<3> total{};
  for (const PenaltyContact& c : contacts) {
    const Vec<3> f = spring_force(c, dt);
    if (!(dot(f, f) > 0)) continue;
    shape::Weights<3, S> wt;
    if (!shape::compute_weights<3, S>(g.geometry, c.position, c.domain, wt)) continue;  // the deposit reports it
    total += dt * f;
    shape::for_each_weight<3, S, false>(wt, [&](int, Real w, const Vec<3>&, const std::array<int, 3>& o) {
      if (!(w > 0)) return;
      std::array<int, 3> node = wt.base;
      for (std::size_t a = 0; a < 3; ++a) node[a] += o[a];
      const Index k = g.node_index(node);
      if (k < 0) return;  // not reached: the particle's own blocks are active
      g.external_force[static_cast<std::size_t>(k)] += w * f;
      shares.push_back(NodeImpulse{k, (w * dt) * f});
    });
  }
  // One entry per node: a stable sort keeps the order of `contacts` among a node's terms.
  std::stable_sort(shares.begin(), shares.end(),
                   [](const NodeImpulse& a, const NodeImpulse& b) { return a.node < b.node; });
  std::size_t n = 0;
  for (std::size_t s = 0; s < shares.size(); ++n) {
    NodeImpulse sum = shares[s++];
    for (; s < shares.size() && shares[s].node == sum.node; ++s) sum.impulse += shares[s].impulse;
    shares[n] = sum;
  }
  shares.resize(n);
  return total;
}

/// Apply the friction of obstacle `ob` to `velocity` of grid g from each node's share of the springs'
/// impulse (see the file's comment). Returns the tangential impulse on the nodes and the friction
/// work (Collision::normal stays zero: the springs' impulse is logged by deposit_penalty_forces).
inline Collision penalty_friction(const Obstacle& ob, const std::vector<NodeImpulse>& shares, grid::Grid<3>& g,
                                  std::vector<Vec<3>>& velocity) {
  Collision c;
  if (!(ob.friction > 0)) return c;
  for (const NodeImpulse& q : shares) {
    const auto i = static_cast<std::size_t>(q.node);
    const Real m = g.mass[i], jn = norm(q.impulse);
    if (!(m > 0) || !(jn > 0)) continue;
    const Vec<3> n = (Real(1) / jn) * q.impulse;
    const Vec<3> v = velocity[i];
    const Vec<3> vt = v - dot(v, n) * n;
    const Real t = norm(vt);
    if (!(t > 0)) continue;
    const Real bound = ob.friction * jn / m;  // infinity for "stick"
    const Vec<3> v2 = v - coulomb_share(t, bound) * vt;
    const Vec<3> j = m * (v2 - v);
    c.removed -= dot(j, v2);  // the friction work against the slip that remains (as collide_grid)
    c.tangential += j;
    velocity[i] = v2;
  }
  return c;
}

}  // namespace materia::boundary
