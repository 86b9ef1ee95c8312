// Warnings on a built scene that is valid but probably not what the user meant: bodies of one
// velocity field that overlap (their mass adds up there), particles that start inside an obstacle
// (the first step pushes them out at speed). `check` and `run` print them; neither refuses.
#pragma once
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "materia/scene/scene.hpp"
#include "materia/solver/checks.hpp"
#include "materia/solver/simulation.hpp"

namespace materia::app {

/// The particles of body `tested` in [begin, end) that geometry `g` contains, and the first of them.
template <int D>
std::size_t count_inside(const scene::Geometry& g, const particles::ParticleSet<D>& p, int tested, std::size_t begin,
                         std::size_t end, std::size_t& first) {
  std::vector<Real> lo, hi;
  g.bounds(D, lo, hi);
  std::size_t n = 0;
  for (std::size_t i = begin; i < end; ++i) {
    if (p.body[i] != tested) continue;
    Real x[3] = {0, 0, 0};
    bool in_box = true;
    for (int a = 0; a < D; ++a) {
      x[a] = p.position[i][a];
      in_box = in_box && x[a] >= lo[static_cast<std::size_t>(a)] && x[a] <= hi[static_cast<std::size_t>(a)];
    }
    if (in_box && g.contains(x, D)) {
      if (n++ == 0) first = i;
    }
  }
  return n;
}

/// The warnings on the state at t = 0 of scene `s`.
template <int D>
std::vector<std::string> setup_warnings(const scene::Scene& s, const solver::Simulation<D>& sim) {
  std::vector<std::string> w;
  const auto& p = sim.particles;
  using Kind = scene::Geometry::Kind;
  // Bodies sharing a velocity field that overlap: each seeds its own particles, so the overlap
  // carries the mass of both (docs/scene.md, "Bodies may overlap"). A body's particles are tested
  // against the other's geometry (a particle file has none: the other way round; two files are
  // not compared).
  for (const auto& f : sim.fields)
    for (std::size_t ia = 0; ia < f.bodies.size(); ++ia)
      for (std::size_t ib = ia + 1; ib < f.bodies.size(); ++ib) {
        int a = f.bodies[ia], b = f.bodies[ib];
        const auto& ga = s.bodies[static_cast<std::size_t>(a)].geometry;
        const auto& gb = s.bodies[static_cast<std::size_t>(b)].geometry;
        if (ga.kind == Kind::file && gb.kind == Kind::file) continue;
        if (ga.kind == Kind::file) std::swap(a, b);  // b's particles against a's geometry
        const auto& g = s.bodies[static_cast<std::size_t>(a)].geometry;
        std::size_t first = 0;
        const std::size_t n = count_inside<D>(g, p, b, f.begin, f.end, first);
        if (n == 0) continue;
        std::ostringstream m;
        m << "bodies '" << s.bodies[static_cast<std::size_t>(a)].name << "' and '"
          << s.bodies[static_cast<std::size_t>(b)].name << "' overlap in one velocity field: " << n << " particles of '"
          << s.bodies[static_cast<std::size_t>(b)].name << "' (the first at "
          << solver::format_position(p.position[first]) << ") lie inside '"
          << s.bodies[static_cast<std::size_t>(a)].name
          << "', where the two bodies' mass adds up; cut one out of the other with geometry = { difference = [...] }, "
             "or give each its own field with [contact] fields = \"body\"";
        w.push_back(m.str());
      }
  // Particles that start inside an obstacle (an STL surface through a body): the first step puts
  // them back on its surface, and they leave it with the speed of that jump.
  if constexpr (D == 3) {
    for (const auto& ob : sim.obstacles)
      for (std::size_t b = 0; b < s.bodies.size(); ++b) {
        if (s.bodies[b].rigid != scene::RigidKind::none) continue;  // obstacles do not act on rigid bodies
        std::size_t n = 0, first = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
          if (static_cast<std::size_t>(p.body[i]) == b && ob.phi(p.position[i]) < 0 && n++ == 0) first = i;
        if (n == 0) continue;
        std::ostringstream m;
        m << n << " particles of body '" << s.bodies[b].name << "' (the first at "
          << solver::format_position(p.position[first]) << ") start inside obstacle '" << ob.name
          << "': the first step pushes them out onto its surface and they leave it at speed; move the body or the "
             "obstacle, or cut the body along the surface";
        w.push_back(m.str());
      }
  }
  return w;
}

}  // namespace materia::app
