// Loud failure: a NaN, a particle leaving the grid or an inverted element stops the run.
#pragma once
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "materia/core/error.hpp"
#include "materia/solver/simulation.hpp"

namespace materia::solver {

template <int D>
std::string format_position(const Vec<D>& x) {
  std::ostringstream s;
  s.precision(6);
  s << "(";
  for (int a = 0; a < D; ++a) s << (a ? ", " : "") << x[a];
  s << ")";
  return s.str();
}

/// What can be wrong with a particle, in the order it is tested.
enum class ParticleProblem { none, non_finite_motion, left_grid, inverted, non_finite_stress };

/// The tests of particle i, all taken (no branches; `upper` = geo.upper(), formed once by the
/// caller in the kernels).
struct ParticleTests {
  bool finite_motion, inside, positive_j, finite_stress;
  bool valid() const { return finite_motion && inside && positive_j && finite_stress; }
};

template <int D>
[[gnu::always_inline]] inline ParticleTests particle_tests(const particles::ParticleSet<D>& p, std::size_t i,
                                                           const grid::GridGeometry<D>& geo, const Vec<D>& upper) {
  Real motion = 0, stress = 0;
  int outside = 0;
  for (int a = 0; a < D; ++a) {
    const Real x = p.position[i][a];
    motion += std::abs(x) + std::abs(p.velocity[i][a]);
    outside += static_cast<int>(!(x >= geo.origin[a])) + static_cast<int>(!(x <= upper[a]));
  }
  for (Real s : p.stress[i].c) stress += std::abs(s);
  return {std::isfinite(motion), outside == 0, det(p.deformation[i]) > 0, std::isfinite(stress)};
}

/// True when particle i has none of the problems below (the checks fused into the kernels).
template <int D>
[[gnu::always_inline]] inline bool particle_is_valid(const particles::ParticleSet<D>& p, std::size_t i,
                                                     const grid::GridGeometry<D>& geo, const Vec<D>& upper) {
  return particle_tests(p, i, geo, upper).valid();
}

/// The first problem of particle i. J is tested before the stress, because an inverted
/// hyperelastic particle gets a non-finite stress (ln J) from its model.
template <int D>
ParticleProblem particle_problem(const particles::ParticleSet<D>& p, std::size_t i, const grid::GridGeometry<D>& geo) {
  const ParticleTests t = particle_tests(p, i, geo, geo.upper());
  if (!t.finite_motion) return ParticleProblem::non_finite_motion;
  if (!t.inside) return ParticleProblem::left_grid;
  if (!t.positive_j) return ParticleProblem::inverted;
  if (!t.finite_stress) return ParticleProblem::non_finite_stress;
  return ParticleProblem::none;
}

/// The message for a problem of particle i.
template <int D>
std::string describe(ParticleProblem problem, const particles::ParticleSet<D>& p, std::size_t i,
                     const grid::GridGeometry<D>& geo) {
  switch (problem) {
    case ParticleProblem::non_finite_motion: return "has a non-finite (or overflowing) position or velocity";
    case ParticleProblem::left_grid:
      return "left the grid (domain " + format_position(geo.origin) + " to " + format_position(geo.upper()) +
             "); enlarge [grid] size or close that face with a wall condition";
    case ParticleProblem::inverted: return "is inverted (J = " + std::to_string(det(p.deformation[i])) + " <= 0)";
    case ParticleProblem::non_finite_stress: return "has a non-finite (or overflowing) stress";
    case ParticleProblem::none: break;
  }
  return "is valid";
}

/// No particle has a problem.
inline constexpr std::size_t no_problem = static_cast<std::size_t>(-1);

/// Throw a RunError naming the step, particle id, body and position of particle `first` (the
/// smallest index with a problem), unless it is no_problem.
template <int D>
void report_particle_problem(const Simulation<D>& sim, std::size_t first) {
  if (first == no_problem) return;
  const auto& p = sim.particles;
  std::ostringstream msg;
  msg.precision(6);
  msg << "step " << sim.step << " (t = " << sim.time << " s): particle " << p.id[first] << " of body '"
      << sim.body_names[static_cast<std::size_t>(p.body[first])] << "' at " << format_position(p.position[first]) << " "
      << describe(particle_problem(p, first, sim.geometry()), p, first, sim.geometry());
  throw RunError(msg.str());
}

/// Throw a RunError naming the step, particle id, body and position of the first bad particle.
template <int D>
void check_particles(const Simulation<D>& sim) {
  const auto& p = sim.particles;
  const auto n = static_cast<std::ptrdiff_t>(p.size());
  std::size_t first = no_problem;
#pragma omp parallel for schedule(static) reduction(min : first)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (i < first && particle_problem(p, i, sim.geometry()) != ParticleProblem::none) first = i;
  }
  report_particle_problem(sim, first);
}

}  // namespace materia::solver
