// Grid verbs of the step: nodal velocities, the momentum update, and the work of external forces.
#pragma once
#include <vector>

#include "materia/grid/grid.hpp"
#include "materia/parallel/exec.hpp"

namespace materia::solver {

/// v_i = (m v)_i / m_i on nodes with mass, 0 elsewhere.
template <int D>
void grid_velocities(grid::Grid<D>& g) {
  const Index n = g.size();
  parallel::for_each(n, [&](Index k) {
    const auto i = static_cast<std::size_t>(k);
    g.velocity[i] = g.mass[i] > 0 ? (Real(1) / g.mass[i]) * g.momentum[i] : Vec<D>{};
  });
}

/// v_new = v + dt [(f_int + f_ext) / m + g - damping v] at node i (with mass) of velocity v.
template <int D>
inline Vec<D> updated_velocity(const grid::Grid<D>& g, std::size_t i, const Vec<D>& v, const Vec<D>& gravity,
                               Real damping, Real dt) {
  const Vec<D> a = (Real(1) / g.mass[i]) * (g.force[i] + g.external_force[i]) + gravity - damping * v;
  return v + dt * a;
}

/// Explicit momentum update (updated_velocity) on nodes with mass.
template <int D>
void integrate_grid(grid::Grid<D>& g, const Vec<D>& gravity, Real damping, Real dt) {
  const Index n = g.size();
  parallel::for_each(n, [&](Index k) {
    const auto i = static_cast<std::size_t>(k);
    if (g.mass[i] > 0) {
      g.velocity_new[i] = updated_velocity(g, i, g.velocity[i], gravity, damping, dt);
    } else {
      g.velocity_new[i] = Vec<D>{};
    }
  });
}

/// grid_velocities and integrate_grid in one pass, for a grid whose walls are applied to both
/// velocities afterwards (boundary::apply_walls with two fields). Away from the walls this is the
/// same arithmetic; on a wall node every component the walls fix is overwritten in both fields, and
/// each other component of v_new depends only on the same component of v (the damping term is
/// component by component), which the walls leave as it is. So the result is the same as the three
/// passes velocities, walls on v, update.
template <int D>
void grid_velocities_and_update(grid::Grid<D>& g, const Vec<D>& gravity, Real damping, Real dt) {
  const Index n = g.size();
  parallel::for_each(n, [&](Index k) {
    const auto i = static_cast<std::size_t>(k);
    if (g.mass[i] > 0) {
      const Vec<D> v = (Real(1) / g.mass[i]) * g.momentum[i];
      g.velocity[i] = v;
      g.velocity_new[i] = updated_velocity(g, i, v, gravity, damping, dt);
    } else {
      g.velocity[i] = g.velocity_new[i] = Vec<D>{};
    }
  });
}

/// Energy exchanged on the grid over one step (J), midpoint rule with the constrained velocities.
struct GridWork {
  Real external = 0;  ///< work of gravity and body forces: sum_i (f_ext_i + m_i g) . (v_i + v_new_i)/2 dt
  Real damping = 0;   ///< energy removed by damping: sum_i m_i damping v_i . (v_i + v_new_i)/2 dt
};

/// Summed block by block (partials in parallel, then added in block order), so the total does not
/// depend on the thread count.
template <int D>
GridWork grid_work(const grid::Grid<D>& g, const Vec<D>& gravity, Real damping, Real dt) {
  constexpr Index npb = grid::Grid<D>::nodes_per_block;
  const auto nb = static_cast<std::ptrdiff_t>(g.active.size());
  std::vector<GridWork> part(g.active.size());
  parallel::for_each(nb, [&](std::ptrdiff_t b) {
    GridWork w;
    for (Index k = b * npb; k < (b + 1) * npb; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (g.mass[i] <= 0) continue;
      const Vec<D> v_mid = Real(0.5) * (g.velocity[i] + g.velocity_new[i]);
      w.external += dt * dot(g.external_force[i] + g.mass[i] * gravity, v_mid);
      w.damping += dt * damping * g.mass[i] * dot(g.velocity[i], v_mid);
    }
    part[static_cast<std::size_t>(b)] = w;
  });
  GridWork w;
  for (const GridWork& p : part) {
    w.external += p.external;
    w.damping += p.damping;
  }
  return w;
}

}  // namespace materia::solver
