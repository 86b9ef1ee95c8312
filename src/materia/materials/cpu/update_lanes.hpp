// The CPU backend's stress update: N particles per vector lane, and ln J of a chunk in one
// vectorised call (glibc's libmvec). In 3D three models take the lanes, each with its formula
// written once for T = Real or lanes: neo-Hookean (Model::stress_terms, from F, J and ln J), linear
// elastic (Model::rate_terms, the Jaumann rate from L, the old stress and the current volume) and
// the Tait fluid (Model::regularized and Model::fluid_terms, from J, ln J and L; exp, expm1 and the
// cube root in vector calls). The solids (an EOS plus a strength model, with state) and every model
// in 2D and 1D take the scalar update_point, neo-Hookean's with the logs of a chunk batched. The
// generic loop (update_stress.hpp) asks takes_lane_update and takes_log_of_j which path a model
// takes; every path gives the values of update_point up to the compiler's contractions and
// libmvec's rounding (within 4 ulp per call).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>

#include "materia/core/prefetch.hpp"
#include "materia/core/simd.hpp"
#include "materia/core/vector_math.hpp"
#include "materia/materials/update_point.hpp"

namespace materia::materials {

/// Models whose stress needs ln J: their update takes J and ln J, and the logs of a chunk of
/// particles are computed in one vectorised call (core/vector_math.hpp).
template <class Model, int D>
inline constexpr bool takes_log_of_j = requires(const typename Model::Params& p, PointState<D>& s) {
  Model::update_with_log(p, s, Real(1), Real(0));
};

/// Models whose stress (from F, J and ln J alone) can also be formed for eight particles at once,
/// a particle per lane (Model::stress_terms with T = Lanes8).
template <class Model, int D>
inline constexpr bool updates_in_lanes = D == 3 && requires(const typename Model::Params& p, const Lanes8* F, Lanes8* s,
                                                            Lanes8& e) {
  Model::template stress_terms<3>(p, F, Lanes8{}, Lanes8{}, Lanes8{}, s, e);
};

/// Models whose stress is advanced by a rate (from L, the old stress and the current volume) that
/// can also be formed in lanes (Model::rate_terms with T = Lanes8).
template <class Model, int D>
inline constexpr bool updates_rate_in_lanes = D == 3 && requires(const typename Model::Params& p, const Lanes8* L,
                                                                 const Lanes8* old, Lanes8* s, Lanes8& e) {
  Model::template rate_terms<3>(p, L, old, Lanes8{}, Real(0), s, e);
};

/// Fluids whose F is regularised from J and whose stress (from J, ln J and L) can also be formed in
/// lanes (Model::regularized and Model::fluid_terms with T = Lanes8).
template <class Model, int D>
inline constexpr bool updates_fluid_in_lanes = D == 3 && requires(const typename Model::Params& p, const Lanes8* L,
                                                                  Lanes8* s, Lanes8& e) {
  Model::template regularized<3>(Lanes8{}, s);
  Model::template fluid_terms<3>(p, Lanes8{}, Lanes8{}, L, Lanes8{}, Real(0), s, e, e);
};

/// Models of which every particle takes update_lanes (in D = 3).
template <class Model, int D>
inline constexpr bool takes_lane_update =
    updates_in_lanes<Model, D> || updates_rate_in_lanes<Model, D> || updates_fluid_in_lanes<Model, D>;

/// Particles per call of the lane update: 16 in single precision with AVX-512 (one register of
/// floats), else 8 (one register of doubles; AVX2 floats).
#if defined(__AVX512F__)
inline constexpr int lane_update_width = sizeof(Real) == 4 ? 16 : 8;
#else
inline constexpr int lane_update_width = 8;
#endif

/// N particles' state for update_lanes: F (in, advanced on return), L, V0, the stress and stored
/// energy (written; read first by a rate model) and the dissipated energy (added to by a fluid).
/// Either the particles' own records (N consecutive particles) or a local copy (any N, or fewer
/// padded with F = I, L = 0 and zero stress and energies).
struct LaneStates {
  Mat<3>* F;
  const Mat<3>* L;
  const Real* volume0;
  Mat<3>* stress;
  Real* strain_energy;
  Real* dissipated_energy;
};

/// F = (I + dt L) F and the stress of N particles at once, a particle per vector lane
/// (core/simd.hpp). Every particle of a model that takes the lane update goes through this code
/// (with the same N in a build), so that its values never depend on which lane or which path it
/// took (the compiler contracts multiply-adds differently in scalar and vector code).
template <class Model, int N = lane_update_width>
inline void update_lanes(const typename Model::Params& params, const LaneStates& s, Real dt) {
  using T = LanesN<N>;
  T f[9], l[9], fn[9];
  load_block<N>(s.F, f);
  load_block<N>(s.L, l);
  deformation_step<3>(f, l, dt, fn);
  if constexpr (updates_fluid_in_lanes<Model, 3>) Model::template regularized<3>(det_lanes8(fn), fn);
  store_block<N>(fn, s.F);
  const T J = det_lanes8(fn);
  T v0, energy, sigma[9];
  std::memcpy(&v0, s.volume0, sizeof v0);
  if constexpr (updates_in_lanes<Model, 3>) {
    T sym[6];
    Model::template stress_terms<3>(params, fn, J, log_of(J), v0, sym, energy);
    const T full[9] = {sym[0], sym[1], sym[2], sym[1], sym[3], sym[4], sym[2], sym[4], sym[5]};
    for (int e = 0; e < 9; ++e) sigma[e] = full[e];
  } else if constexpr (updates_rate_in_lanes<Model, 3>) {
    T old[9];
    load_block<N>(s.stress, old);
    std::memcpy(&energy, s.strain_energy, sizeof energy);
    Model::template rate_terms<3>(params, l, old, v0 * J, dt, sigma, energy);
  } else {
    T dissipated;
    std::memcpy(&dissipated, s.dissipated_energy, sizeof dissipated);
    Model::template fluid_terms<3>(params, J, log_of(J), l, v0, dt, sigma, energy, dissipated);
    std::memcpy(s.dissipated_energy, &dissipated, sizeof dissipated);
  }
  store_block<N>(sigma, s.stress);
  std::memcpy(s.strain_energy, &energy, sizeof energy);
}

/// update_lanes for the particles index[0 .. n), n <= N (not consecutive, or fewer than N): their
/// state copied into a local block, padded with F = I, L = 0 and zero stress and energies,
/// updated, copied back.
template <class Model, int N, class I, class Gradient>
inline void update_lanes_gathered(const typename Model::Params& params, particles::ParticleSet<3>& p, const I* index,
                                  std::size_t n, Real dt, Gradient&& gradient) {
  constexpr bool rate = updates_rate_in_lanes<Model, 3>, fluid = updates_fluid_in_lanes<Model, 3>;
  Mat<3> F[N], L[N], sigma[N];
  Real v0[N], energy[N], dissipated[N];
  for (std::size_t l = 0; l < N; ++l) {
    const bool used = l < n;
    const auto i = used ? static_cast<std::size_t>(index[l]) : 0;
    F[l] = used ? p.deformation[i] : Mat<3>::identity();
    L[l] = used ? gradient(l) : Mat<3>{};
    v0[l] = used ? p.volume0[i] : Real(0);
    if constexpr (rate) {
      sigma[l] = used ? p.stress[i] : Mat<3>{};
      energy[l] = used ? p.strain_energy[i] : Real(0);
    }
    if constexpr (fluid) dissipated[l] = used ? p.dissipated_energy[i] : Real(0);
  }
  update_lanes<Model, N>(params, {F, L, v0, sigma, energy, dissipated}, dt);
  for (std::size_t l = 0; l < n; ++l) {
    const auto i = static_cast<std::size_t>(index[l]);
    p.deformation[i] = F[l];
    p.stress[i] = sigma[l];
    p.strain_energy[i] = energy[l];
    if constexpr (fluid) p.dissipated_energy[i] = dissipated[l];
  }
}

/// F and the stress of the particles index[0 .. n) (all of one material, whose Model takes ln J),
/// a chunk of up to 64 at a time: F advanced and J stored, the logs in one vector call, then the
/// stress.
template <class Model, int D, class I, class Gradient>
void update_with_logs(const typename Model::Params& params, particles::ParticleSet<D>& p, const I* index, std::size_t n,
                      Real dt, Gradient&& gradient) {
  constexpr std::size_t chunk = 64;  // a multiple of log_lanes
  alignas(64) Real J[chunk], lj[chunk];
  for (std::size_t c0 = 0; c0 < n; c0 += chunk) {
    const std::size_t len = std::min(chunk, n - c0);
    for (std::size_t k = 0; k < len; ++k) {
      const auto i = static_cast<std::size_t>(index[c0 + k]);
      if (c0 + k + 4 < n) {  // the state four particles ahead (core/prefetch.hpp)
        const auto ahead = static_cast<std::size_t>(index[c0 + k + 4]);
        prefetch_write(p.deformation[ahead]);
        prefetch_write(p.stress[ahead]);
      }
      advance_deformation<Model>(p, i, gradient(c0 + k), dt);
      J[k] = det(p.deformation[i]);
    }
    for (std::size_t k = len; k < chunk; ++k) J[k] = 1;
    log_array(J, lj, len);
    for (std::size_t k = 0; k < len; ++k) {
      PointState<D> s = point_state(p, static_cast<std::size_t>(index[c0 + k]), gradient(c0 + k));
      Model::update_with_log(params, s, J[k], lj[k]);
    }
  }
}

}  // namespace materia::materials
