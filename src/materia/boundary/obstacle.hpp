// A static obstacle given by a triangle mesh (STL) and its signed distance. It acts in one of two
// ways (`method`): elastic springs on the particles that touch it, as forces on the grid with
// Coulomb friction on the node velocities (penalty.hpp; the default), or a collider applied to the
// grid velocities (no velocity into the obstacle at nodes inside it, Coulomb friction; Stomakhin et
// al. 2013). With both, after the particles move, a projection puts every particle that ended inside
// back on the surface (Stomakhin et al. 2013, sec. 8: the same law on the particle velocity), so no
// particle ends a step inside at any speed the time step allows; the projections are counted and
// reported.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>
#include "materia/core/coulomb.hpp"

#include "materia/boundary/signed_distance.hpp"
#include "materia/core/error.hpp"
#include "materia/grid/grid.hpp"
#include "materia/parallel/exec.hpp"
#include "materia/particles/particle_set.hpp"

namespace materia::boundary {

/// How an obstacle acts on the bodies (`[[obstacle]] method`).
enum class ObstacleMethod {
  grid,     ///< the collider on the nodes inside it (and the push-out)
  penalty,  ///< elastic springs on the particles that touch it, as grid forces (and the push-out); the default
};

/// A particle within the reach of a penalty obstacle's springs, found by the pass at the end of a
/// step for the force of the next (boundary/penalty.hpp): where it is (its position and the domain
/// its weights read; the step sorts the particles before the force is deposited) and its spring.
struct PenaltyContact {
  Vec<3> position{};  ///< m
  Mat<3> domain{};    ///< the particle domain its shape function reads (GIMP, CPDI)
  Real mass = 0;      ///< kg
  Real delta = 0;     ///< m, s / 2 - phi
  Real omega2 = 0;    ///< 1/s^2, c0^2 / s^2 before the cap of the step
  Vec<3> normal{};    ///< unit outward normal
};

/// A node's share of the springs' impulse over a step (N s), for the friction.
struct NodeImpulse {
  Index node = 0;
  Vec<3> impulse{};
};

struct Obstacle {
  std::string name;
  SignedDistance phi;  ///< m, < 0 inside
  Real friction = 0;   ///< Coulomb coefficient (infinity: stick)
  ObstacleMethod method = ObstacleMethod::penalty;
  long pushed = 0;                                    ///< particle projections so far
  std::vector<std::vector<PenaltyContact>> contacts;  ///< per field: the particles in the springs' reach
  bool contacts_valid = false;                        ///< contacts hold the particles' current state
  std::vector<std::vector<NodeImpulse>> impulses;     ///< per field: the springs' impulse of the step per node
};

/// The collider law on a velocity v at a point with outward normal n (unit) of a static surface:
/// if v . n < 0, the normal part is removed and the tangential part reduced by mu |v . n|
/// (stick when that exceeds it).
template <int D>
inline Vec<D> collide(const Vec<D>& v, const Vec<D>& n, Real mu) {
  const Real vn = dot(v, n);
  if (vn >= 0) return v;
  const Vec<D> vt = v - vn * n;
  const Real share = coulomb_share(norm(vt), -mu * vn);
  if (share == 1) return Vec<D>{};
  return (1 - share) * vt;
}

/// Normal from the distance gradient, or zero where it vanishes.
inline Vec<3> unit_normal(const Vec<3>& g) {
  const Real l = norm(g);
  return l > 0 ? (Real(1) / l) * g : Vec<3>{};
}

/// What the collider did to one field in one step.
struct Collision {
  Real removed = 0;               ///< J, friction work (the impulse against the remaining slip)
  Vec<3> normal{}, tangential{};  ///< N s, impulse on the field's nodes along and across the normal
  long nodes = 0;                 ///< nodes corrected
};

/// Apply the collider to `velocity` of the nodes inside the obstacle (phi < 0), summed block by
/// block in order, so the totals do not depend on the thread count.
inline Collision collide_grid(const Obstacle& ob, grid::Grid<3>& g, std::vector<Vec<3>>& velocity) {
  constexpr Index npb = grid::Grid<3>::nodes_per_block;
  const auto nb = static_cast<std::ptrdiff_t>(g.active.size());
  std::vector<Collision> part(g.active.size());
  parallel::for_each(nb, [&](std::ptrdiff_t b) {
    for (Index k = b * npb; k < (b + 1) * npb; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (!(g.mass[i] > 0)) continue;
      Vec<3> grad;
      if (!(ob.phi(g.geometry.node_position(g.node_ijk(k)), &grad) < 0)) continue;
      const Vec<3> n = unit_normal(grad);
      const Vec<3> v = collide<3>(velocity[i], n, ob.friction);
      Collision& c = part[static_cast<std::size_t>(b)];
      const Vec<3> j = g.mass[i] * (v - velocity[i]);
      c.removed -= dot(j, v);  // friction work against the remaining sliding velocity (see contact)
      c.normal += dot(j, n) * n;
      c.tangential += j - dot(j, n) * n;
      c.nodes += dot(j, j) > 0;
      velocity[i] = v;
    }
  });
  Collision total;
  for (const Collision& c : part) {
    total.removed += c.removed;
    total.normal += c.normal;
    total.tangential += c.tangential;
    total.nodes += c.nodes;
  }
  return total;
}

namespace detail {

/// Clearance a particle is put back to: trilinear interpolation overestimates the distance outside a
/// convex ridge of the mesh (by about 1.5 % of the lattice spacing for the terrains tried), so a
/// particle is put back to, and counted as inside up to, 5 % of the spacing: then it is outside the
/// true surface too.
inline Real push_out_margin(const Obstacle& ob) {
  return Real(0.05) * ob.phi.spacing();
}

/// Put particle i back on the surface if its distance d (with gradient grad, both updated) is below
/// the margin: along the normal, up to three times for curved surfaces, and its velocity through the
/// collider. Returns false if it lies deeper than the field reaches (nothing is changed then).
inline bool push_out_particle(const Obstacle& ob, particles::ParticleSet<3>& p, std::size_t i, Real margin, Real& d,
                              Vec<3>& grad, long& moved, Real& energy) {
  if (!(d < margin)) return true;
  Vec<3> normal = unit_normal(grad);
  if (-d >= ob.phi.band() || norm(normal) == 0) return false;
  for (int it = 0; it < 3 && d < margin; ++it) {
    p.position[i] += (margin - d) * normal;
    d = ob.phi(p.position[i], &grad);
    if (norm(grad) > 0) normal = unit_normal(grad);
  }
  const Vec<3> v = collide<3>(p.velocity[i], normal, ob.friction);
  energy += Real(0.5) * p.mass[i] * (dot(p.velocity[i], p.velocity[i]) - dot(v, v));
  p.velocity[i] = v;
  moved += 1;
  return true;
}

[[noreturn]] inline void throw_too_deep(const Obstacle& ob, const particles::ParticleSet<3>& p, std::size_t i) {
  throw RunError("particle " + std::to_string(p.id[i]) + " is deeper inside obstacle '" + ob.name +
                 "' than its distance field reaches (it crossed the surface within one step): reduce the time "
                 "step (time_step.cfl or max)");
}

}  // namespace detail

/// Put every particle of [i0, i1) that ended inside the obstacle back on its surface (pushed along
/// the distance gradient to a clearance of 5 % of the distance lattice's spacing, up to three times
/// for curved surfaces) and apply the collider to its velocity. Returns the number of particles moved
/// and adds the kinetic energy removed (J) to `removed`.
inline long push_out(Obstacle& ob, particles::ParticleSet<3>& p, std::size_t i0, std::size_t i1, Real& removed) {
  const Real margin = detail::push_out_margin(ob);
  constexpr std::size_t chunk = 4096;  // fixed chunks: the energy sum has a fixed order
  const std::size_t chunks = (i1 - i0 + chunk - 1) / chunk;
  std::vector<Real> energy(chunks, 0);
  std::vector<long> moved(chunks, 0);
  const auto nc = static_cast<std::ptrdiff_t>(chunks);
  const std::size_t deep = parallel::min_over_balanced(nc, 1, static_cast<std::size_t>(-1), [&](std::ptrdiff_t c) {
    std::size_t deep = static_cast<std::size_t>(-1);
    const auto q = static_cast<std::size_t>(c);
    for (std::size_t i = i0 + q * chunk; i < std::min(i1, i0 + (q + 1) * chunk); ++i) {
      Vec<3> grad;
      Real d = ob.phi(p.position[i], &grad);
      if (!detail::push_out_particle(ob, p, i, margin, d, grad, moved[q], energy[q])) deep = std::min(deep, i);
    }
    return deep;
  });
  if (deep != static_cast<std::size_t>(-1)) detail::throw_too_deep(ob, p, deep);
  long total = 0;
  for (std::size_t q = 0; q < chunks; ++q) {
    removed += energy[q];
    total += moved[q];
  }
  ob.pushed += total;
  return total;
}

}  // namespace materia::boundary
