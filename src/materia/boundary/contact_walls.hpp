// Contact walls ([grid] boundary FACE = "contact" or { contact = mu }): one-sided grid faces. A body
// pressed against the face is pushed back and may leave it again (a slip or fixed face holds the
// nodes of its layer whatever the body does, so a body touching it cannot rebound, and its
// reflection acts from the first node layer, before the body's surface reaches the face).
//
// The law is the penalty obstacles' (penalty.hpp), with the face plane for the surface: a particle
// of size s = V0^(1/D) touches the face when its distance d to the plane is below s / 2, and feels
// f_p = k (s / 2 - d) n, n the face's inward normal, k = m_p omega^2, omega^2 = c0^2 / s^2 (c0 the
// body's wave speed at rest: a spring as stiff as a layer of the body one particle thick), capped
// at omega dt <= 1. The forces, from the positions at the step's start, are added to the nodes'
// external force like a body force; their work is booked with gravity's (midpoint rule). Coulomb
// friction on the updated node velocities: each node's tangential velocity loses at most
// mu |J_i| / m_i, J_i the node's share of the springs' impulse over the step. Contact starts where
// the particles' own domains reach the face, whatever the shape function's support.
#pragma once
#include <algorithm>
#include <array>
#include <vector>

#include "materia/boundary/walls.hpp"
#include "materia/core/coulomb.hpp"
#include "materia/shape/weights.hpp"
#include "materia/transfer/p2g.hpp"

namespace materia::boundary {

/// A particle within reach of a contact face's spring, at the step's start.
template <int D>
struct WallSpring {
  Vec<D> position{};  ///< m
  Mat<D> domain{};    ///< the particle domain its shape function reads (GIMP, CPDI)
  Real mass = 0;      ///< kg (kg/m in 2D, kg/m^2 in 1D)
  Real delta = 0;     ///< m, s / 2 - d
  Real omega2 = 0;    ///< 1/s^2, c0^2 / s^2 before the cap of the step
  int face = 0;       ///< x_min, x_max, y_min, ...
};

/// A node's share of one face's spring impulse over a step (N s).
template <int D>
struct WallShare {
  Index node = 0;
  int face = 0;
  Vec<D> impulse{};
};

/// Whether any face is a contact wall.
template <int D>
bool has_contact_walls(const Walls<D>& walls) {
  return std::any_of(walls.begin(), walls.end(), [](const auto& c) { return c.kind == WallKind::contact; });
}

/// The inward unit normal of face f.
template <int D>
Vec<D> face_normal(int f) {
  Vec<D> n{};
  n[f / 2] = f % 2 == 0 ? Real(1) : Real(-1);
  return n;
}

/// Append to `found` the springs of the particles [i0, i1) that touch a contact face, in particle
/// order (a particle in a corner touches two faces). S gives the domain the weights read;
/// `wave_speed_of_material` the c0 of a material index.
template <int D, class S, class WaveSpeedOf>
void find_wall_springs(const Walls<D>& walls, const grid::GridGeometry<D>& geo, const particles::ParticleSet<D>& p,
                       std::size_t i0, std::size_t i1, WaveSpeedOf&& wave_speed_of_material,
                       std::vector<WallSpring<D>>& found) {
  std::array<Real, 2 * D> plane{};
  for (int f = 0; f < 2 * D; ++f)
    plane[static_cast<std::size_t>(f)] =
        geo.origin[f / 2] + (f % 2 ? geo.cells[static_cast<std::size_t>(f / 2)] * geo.cell_size : Real(0));
  for (std::size_t i = i0; i < i1; ++i)
    for (int f = 0; f < 2 * D; ++f) {
      if (walls[static_cast<std::size_t>(f)].kind != WallKind::contact) continue;
      const Real x = p.position[i][f / 2], w = plane[static_cast<std::size_t>(f)];
      const Real d = f % 2 == 0 ? x - w : w - x;
      Real reach = 2 * d;  // d < s / 2 without the root: (2 d)^D < V0
      for (int a = 1; a < D; ++a) reach *= 2 * d;
      if (d > 0 && reach >= p.volume0[i]) continue;
      const Real size = D == 1 ? p.volume0[i] : D == 2 ? std::sqrt(p.volume0[i]) : std::cbrt(p.volume0[i]);
      const Real delta = Real(0.5) * size - d;
      if (!(delta > 0)) continue;
      const Real c0 = wave_speed_of_material(p.material[i]);
      found.push_back(WallSpring<D>{p.position[i], transfer::particle_domain<D, S>(p, i), p.mass[i], delta,
                                    c0 * c0 / (size * size), f});
    }
}

/// Add the springs' forces to the external force of grid g and list each node's share of each
/// face's impulse over dt in `shares`, ascending by (node, face), summed in the order of `springs`
/// (nothing depends on the thread count). Adds each face's impulse (N s) to `impulse[face]`.
template <int D, class S>
void deposit_wall_springs(const std::vector<WallSpring<D>>& springs, grid::Grid<D>& g, Real dt,
                          std::vector<WallShare<D>>& shares, std::array<Vec<D>, 2 * D>& impulse) {
  shares.clear();
  for (const WallSpring<D>& c : springs) {
    const Real omega2 = std::min(c.omega2, Real(1) / (dt * dt));
    const Vec<D> f = (c.mass * omega2 * c.delta) * face_normal<D>(c.face);
    shape::Weights<D, S> wt;
    if (!shape::compute_weights<D, S>(g.geometry, c.position, c.domain, wt)) continue;  // the deposit reports it
    impulse[static_cast<std::size_t>(c.face)] += dt * f;
    shape::for_each_weight<D, S, false>(wt, [&](int, Real w, const Vec<D>&, const std::array<int, D>& o) {
      if (!(w > 0)) return;
      std::array<int, D> node = wt.base;
      for (std::size_t a = 0; a < static_cast<std::size_t>(D); ++a) node[a] += o[a];
      const Index k = g.node_index(node);
      if (k < 0) return;  // not reached: the particle's own blocks are active
      g.external_force[static_cast<std::size_t>(k)] += w * f;
      shares.push_back(WallShare<D>{k, c.face, (w * dt) * f});
    });
  }
  std::stable_sort(shares.begin(), shares.end(), [](const WallShare<D>& a, const WallShare<D>& b) {
    return a.node < b.node || (a.node == b.node && a.face < b.face);
  });
  std::size_t n = 0;
  for (std::size_t s = 0; s < shares.size(); ++n) {
    WallShare<D> sum = shares[s++];
    for (; s < shares.size() && shares[s].node == sum.node && shares[s].face == sum.face; ++s)
      sum.impulse += shares[s].impulse;
    shares[n] = sum;
  }
  shares.resize(n);
}

/// Coulomb friction of the contact faces on `velocity` of grid g from the nodes' shares of the
/// springs' impulse: the tangential velocity (along the face) loses at most mu |J| / m. Adds each
/// face's tangential impulse on the nodes (N s) to `tangential[face]`; returns the friction work
/// against the slip that remains (J, >= 0).
template <int D>
Real wall_friction(const Walls<D>& walls, const std::vector<WallShare<D>>& shares, grid::Grid<D>& g,
                   std::vector<Vec<D>>& velocity, std::array<Vec<D>, 2 * D>& tangential) {
  Real removed = 0;
  for (const WallShare<D>& q : shares) {
    const Real mu = walls[static_cast<std::size_t>(q.face)].friction;
    if (!(mu > 0)) continue;
    const auto i = static_cast<std::size_t>(q.node);
    const Real m = g.mass[i], jn = norm(q.impulse);
    if (!(m > 0) || !(jn > 0)) continue;
    const int a = q.face / 2;
    Vec<D> v = velocity[i], vt = v;
    vt[a] = 0;
    const Real t = norm(vt);
    if (!(t > 0)) continue;
    const Vec<D> v2 = v - coulomb_share(t, mu * jn / m) * vt;
    const Vec<D> j = m * (v2 - v);
    removed -= dot(j, v2);
    tangential[static_cast<std::size_t>(q.face)] += j;
    velocity[i] = v2;
  }
  return removed;
}

}  // namespace materia::boundary
