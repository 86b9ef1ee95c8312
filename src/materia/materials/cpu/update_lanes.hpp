// The CPU backend's stress update: N particles per vector lane (Model::stress_terms in lanes) and
// ln J of a chunk in one vectorised call (glibc's libmvec). The generic loop (update_stress.hpp)
// asks updates_in_lanes and takes_log_of_j which path a model takes; every path gives the values of
// update_point up to the compiler's contractions.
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

/// Particles per call of the lane update: 16 in single precision with AVX-512 (one register of
/// floats), else 8 (one register of doubles; AVX2 floats).
#if defined(__AVX512F__)
inline constexpr int lane_update_width = sizeof(Real) == 4 ? 16 : 8;
#else
inline constexpr int lane_update_width = 8;
#endif

/// N particles' state for update_lanes: F (in, advanced on return), L, V0, and the stress and
/// stored energy written. Either the particles' own records (N consecutive particles) or a local
/// copy (any N, or fewer padded with F = I, L = 0).
struct LaneStates {
  Mat<3>* F;
  const Mat<3>* L;
  const Real* volume0;
  Mat<3>* stress;
  Real* strain_energy;
};

/// F = (I + dt L) F and the stress of N particles at once, a particle per vector lane
/// (core/simd.hpp). Every particle of a model that updates in lanes goes through this code (with
/// the same N in a build), so that its values never depend on which lane or which path it took (the
/// compiler contracts multiply-adds differently in scalar and vector code).
template <class Model, int N = lane_update_width>
inline void update_lanes(const typename Model::Params& params, const LaneStates& s, Real dt) {
  using T = LanesN<N>;
  T f[9], l[9], fn[9];
  load_block<N>(s.F, f);
  load_block<N>(s.L, l);
  deformation_step<3>(f, l, dt, fn);
  store_block<N>(fn, s.F);
  // J = det F, then ln J in one vector call.
  const T J = det_lanes8(fn);
  constexpr int n = N > log_lanes ? N : log_lanes;
  alignas(64) Real j[n], lj[n];
  std::memcpy(j, &J, sizeof J);
  for (int k = N; k < n; ++k) j[k] = 1;
  log_array(j, lj, N);
  T lnj, v0, energy, sym[6];
  std::memcpy(&lnj, lj, sizeof lnj);
  std::memcpy(&v0, s.volume0, sizeof v0);
  Model::template stress_terms<3>(params, fn, J, lnj, v0, sym, energy);
  const T sigma[9] = {sym[0], sym[1], sym[2], sym[1], sym[3], sym[4], sym[2], sym[4], sym[5]};
  store_block<N>(sigma, s.stress);
  std::memcpy(s.strain_energy, &energy, sizeof energy);
}

/// update_lanes for the particles index[0 .. n), n <= N (not consecutive, or fewer than N): their
/// state copied into a local block, padded with F = I and L = 0, updated, copied back.
template <class Model, int N, class I, class Gradient>
inline void update_lanes_gathered(const typename Model::Params& params, particles::ParticleSet<3>& p, const I* index,
                                  std::size_t n, Real dt, Gradient&& gradient) {
  Mat<3> F[N], L[N], sigma[N];
  Real v0[N], energy[N];
  for (std::size_t l = 0; l < N; ++l) {
    const bool used = l < n;
    const auto i = used ? static_cast<std::size_t>(index[l]) : 0;
    F[l] = used ? p.deformation[i] : Mat<3>::identity();
    L[l] = used ? gradient(l) : Mat<3>{};
    v0[l] = used ? p.volume0[i] : Real(0);
  }
  update_lanes<Model, N>(params, {F, L, v0, sigma, energy}, dt);
  for (std::size_t l = 0; l < n; ++l) {
    const auto i = static_cast<std::size_t>(index[l]);
    p.deformation[i] = F[l];
    p.stress[i] = sigma[l];
    p.strain_energy[i] = energy[l];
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
