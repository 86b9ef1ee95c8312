// Eight particles' records for the P2G set-ups that run a particle per vector lane
// (p2g_linear.hpp, p2g_mls.hpp): pointers to eight consecutive records of each field, either in
// the particle arrays themselves (eight consecutive particles, the usual case in bin order) or in
// a local copy, so both paths run the same lane code and give the same bits.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "materia/core/prefetch.hpp"
#include "materia/core/simd.hpp"
#include "materia/particles/particle_set.hpp"
#include "materia/transfer/local_grid.hpp"

namespace materia::transfer {

/// Eight particles' records, each field eight consecutive entries.
struct EightRecords {
  const Vec<3>* x;
  const Vec<3>* v;
  const Real* m;
  const Real* volume0;
  const Mat<3>* F;
  const Mat<3>* sigma;
  const Vec<3>* b;  ///< body force (with loads)
  const Mat<3>* C;  ///< affine velocity (APIC, MLS)
};

/// A copy of up to eight particles' records; missing lanes repeat the first particle.
struct EightCopy {
  Vec<3> x[8], v[8], b[8];
  Real m[8], volume0[8];
  Mat<3> F[8], sigma[8], C[8];
};

/// Copy the fields a pass reads of particles index[0 .. count) (count <= 8) into c.
template <bool Momentum, bool Force, bool Body, bool Affine>
inline EightRecords gather_eight(const particles::ParticleSet<3>& p, const std::uint32_t* index, int count,
                                 EightCopy& c) {
  for (int l = 0; l < 8; ++l) {
    const std::size_t i = index[l < count ? l : 0];
    c.x[l] = p.position[i];
    if constexpr (Momentum) c.v[l] = p.velocity[i];
    if constexpr (Momentum || Body) c.m[l] = p.mass[i];
    if constexpr (Force) {
      c.volume0[l] = p.volume0[i];
      c.F[l] = p.deformation[i];
      c.sigma[l] = p.stress[i];
    }
    if constexpr (Body) c.b[l] = p.body_force[i];
    if constexpr (Affine) c.C[l] = p.affine[i];
  }
  return {c.x, c.v, c.m, c.volume0, c.F, c.sigma, c.b, c.C};
}

/// The records of particles i .. i + 7 in place.
inline EightRecords records_at(const particles::ParticleSet<3>& p, std::size_t i, bool body, bool affine) {
  return {&p.position[i],
          &p.velocity[i],
          &p.mass[i],
          &p.volume0[i],
          &p.deformation[i],
          &p.stress[i],
          body ? &p.body_force[i] : nullptr,
          affine ? &p.affine[i] : nullptr};
}

/// For each eight of a chunk's particles index[0 .. n) (the last block may be short), in order:
/// prefetch F and sigma (Force) and C (Affine) of the eight particles `Ahead` places on, where
/// those are among the `available` particles left in the bin from index[0] on, then call
/// fn(records, k) with the records of index[k ..] in place (eight consecutive particles) or copied.
template <bool Momentum, bool Force, bool Body, bool Affine, int Ahead, class Fn>
inline void for_each_eight(const particles::ParticleSet<3>& p, const std::uint32_t* index, int n, std::size_t available,
                           Fn&& fn) {
  for (int k = 0; k < n; k += 8) {
    const std::uint32_t* idx = index + k;
    if constexpr (Force || Affine)
      if (static_cast<std::size_t>(k + Ahead + 8) <= available) {
        const std::uint32_t* next = idx + Ahead;
        if (consecutive<8>(next)) {
          if constexpr (Force) {
            prefetch_read_range(&p.deformation[next[0]], 8);
            prefetch_read_range(&p.stress[next[0]], 8);
          }
          if constexpr (Affine) prefetch_read_range(&p.affine[next[0]], 8);
        } else {
          for (int l = 0; l < 8; ++l) {
            if constexpr (Force) {
              prefetch_read(p.deformation[next[l]]);
              prefetch_read(p.stress[next[l]]);
            }
            if constexpr (Affine) prefetch_read(p.affine[next[l]]);
          }
        }
      }
    EightCopy copy;
    const EightRecords r = (k + 8 <= n && consecutive<8>(idx))
                               ? records_at(p, idx[0], Body, Affine)
                               : gather_eight<Momentum, Force, Body, Affine>(p, idx, std::min(8, n - k), copy);
    fn(r, k);
  }
}

/// v into to[0 .. 8).
inline void store_lanes(const Lanes8& v, Real* to) {
  std::memcpy(to, &v, sizeof v);
}

/// The stencil bases (grid indices, as Reals) and the fractions f = xi - base of eight particles
/// at x (lanes), xi = (x - origin) / h formed as shape::compute_weights forms it and the base
/// floor(xi - S::base_shift) as S::base_of.
template <class S>
inline void stencil_bases(const Lanes8 (&x)[3], const Vec<3>& origin, Real inv_h, Lanes8 (&base)[3], Lanes8 (&f)[3]) {
  for (int a = 0; a < 3; ++a) {
    const Lanes8 xi = (x[a] - origin[a]) * inv_h;
    const Lanes8 shifted = xi - S::base_shift;
    Real s[8], fl[8];
    std::memcpy(s, &shifted, sizeof s);
    for (int l = 0; l < 8; ++l) fl[l] = std::floor(s[l]);  // vectorised (-fno-math-errno)
    std::memcpy(&base[a], fl, sizeof base[a]);
    f[a] = xi - base[a];
  }
}

/// The local-grid indices (LocalGrid<3>) of eight stencil bases; `corner` is the bin's local node 0.
inline void local_cells(const Lanes8 (&base)[3], const std::array<int, 3>& corner, std::int32_t* out) {
  Lanes8 cell{};
  for (int a = 0; a < 3; ++a)
    cell = cell * Real(LocalGrid<3>::n) + (base[a] - static_cast<Real>(corner[static_cast<std::size_t>(a)]));
  Real cells[8];  // exact in Real (below 16^3)
  std::memcpy(cells, &cell, sizeof cells);
  for (int l = 0; l < 8; ++l) out[l] = static_cast<std::int32_t>(cells[l]);
}

/// The local node coordinates of local-grid index `cell`.
inline std::array<int, 3> local_coordinates(int cell) {
  constexpr int n = LocalGrid<3>::n;
  return {cell / (n * n), (cell / n) % n, cell % n};
}

}  // namespace materia::transfer
