// Elementary functions over arrays and lane vectors, vectorised across the elements: glibc's
// libmvec (its x86-64 vector ABI: 8 doubles or 16 floats per call with AVX-512, 4 doubles or 8
// floats with AVX2) where the build targets those instruction sets, the std:: function elsewhere.
// libmvec's log, exp, expm1 and cbrt are within 4 ulp of the correctly rounded result (glibc
// manual, "Errors in Math Functions"); expm1 and cbrt came with glibc 2.35.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstring>

#include "materia/core/simd.hpp"
#include "materia/core/types.hpp"

#if defined(__x86_64__) && (defined(__AVX512F__) || defined(__AVX2__)) && !defined(MATERIA_NO_LIBMVEC)
#include <immintrin.h>
#define MATERIA_HAVE_LIBMVEC 1
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 35))
#define MATERIA_HAVE_LIBMVEC_2_35 1
#endif
extern "C" {
#if defined(__AVX512F__)
__m512d _ZGVeN8v_log(__m512d);
__m512 _ZGVeN16v_logf(__m512);
__m512d _ZGVeN8v_exp(__m512d);
__m512 _ZGVeN16v_expf(__m512);
#if defined(MATERIA_HAVE_LIBMVEC_2_35)
__m512d _ZGVeN8v_expm1(__m512d);
__m512 _ZGVeN16v_expm1f(__m512);
__m512d _ZGVeN8v_cbrt(__m512d);
__m512 _ZGVeN16v_cbrtf(__m512);
#endif
#else
__m256d _ZGVdN4v_log(__m256d);
__m256 _ZGVdN8v_logf(__m256);
__m256d _ZGVdN4v_exp(__m256d);
__m256 _ZGVdN8v_expf(__m256);
#if defined(MATERIA_HAVE_LIBMVEC_2_35)
__m256d _ZGVdN4v_expm1(__m256d);
__m256 _ZGVdN8v_expm1f(__m256);
__m256d _ZGVdN4v_cbrt(__m256d);
__m256 _ZGVdN8v_cbrtf(__m256);
#endif
#endif
}
#endif

namespace materia {

/// Values per call of the vector functions (1 without libmvec).
#if defined(MATERIA_HAVE_LIBMVEC) && defined(__AVX512F__)
inline constexpr int log_lanes = 64 / sizeof(Real);
#elif defined(MATERIA_HAVE_LIBMVEC)
inline constexpr int log_lanes = 32 / sizeof(Real);
#else
inline constexpr int log_lanes = 1;
#endif

/// The elementary functions with a vector form here.
enum class Elementary { log, exp, expm1, cbrt };

namespace detail {

/// f(x) of one value with the std:: function.
template <Elementary F>
inline Real elementary(Real x) {
  if constexpr (F == Elementary::log)
    return std::log(x);
  else if constexpr (F == Elementary::exp)
    return std::exp(x);
  else if constexpr (F == Elementary::expm1)
    return std::expm1(x);
  else
    return std::cbrt(x);
}

#if defined(MATERIA_HAVE_LIBMVEC)
/// Whether f has a libmvec form in this build.
template <Elementary F>
inline constexpr bool has_vector_form =
#if defined(MATERIA_HAVE_LIBMVEC_2_35)
    true;
#else
    F == Elementary::log || F == Elementary::exp;
#endif

/// f of log_lanes values at x, written to y: one libmvec call.
template <Elementary F>
inline void elementary_call(const Real* x, Real* y) {
#if defined(__AVX512F__)
#ifdef MATERIA_SINGLE
  const __m512 v = _mm512_loadu_ps(x);
  __m512 r;
  if constexpr (F == Elementary::log)
    r = _ZGVeN16v_logf(v);
  else if constexpr (F == Elementary::exp)
    r = _ZGVeN16v_expf(v);
#if defined(MATERIA_HAVE_LIBMVEC_2_35)
  else if constexpr (F == Elementary::expm1)
    r = _ZGVeN16v_expm1f(v);
  else if constexpr (F == Elementary::cbrt)
    r = _ZGVeN16v_cbrtf(v);
#endif
  _mm512_storeu_ps(y, r);
#else
  const __m512d v = _mm512_loadu_pd(x);
  __m512d r;
  if constexpr (F == Elementary::log)
    r = _ZGVeN8v_log(v);
  else if constexpr (F == Elementary::exp)
    r = _ZGVeN8v_exp(v);
#if defined(MATERIA_HAVE_LIBMVEC_2_35)
  else if constexpr (F == Elementary::expm1)
    r = _ZGVeN8v_expm1(v);
  else if constexpr (F == Elementary::cbrt)
    r = _ZGVeN8v_cbrt(v);
#endif
  _mm512_storeu_pd(y, r);
#endif
#else
#ifdef MATERIA_SINGLE
  const __m256 v = _mm256_loadu_ps(x);
  __m256 r;
  if constexpr (F == Elementary::log)
    r = _ZGVdN8v_logf(v);
  else if constexpr (F == Elementary::exp)
    r = _ZGVdN8v_expf(v);
#if defined(MATERIA_HAVE_LIBMVEC_2_35)
  else if constexpr (F == Elementary::expm1)
    r = _ZGVdN8v_expm1f(v);
  else if constexpr (F == Elementary::cbrt)
    r = _ZGVdN8v_cbrtf(v);
#endif
  _mm256_storeu_ps(y, r);
#else
  const __m256d v = _mm256_loadu_pd(x);
  __m256d r;
  if constexpr (F == Elementary::log)
    r = _ZGVdN4v_log(v);
  else if constexpr (F == Elementary::exp)
    r = _ZGVdN4v_exp(v);
#if defined(MATERIA_HAVE_LIBMVEC_2_35)
  else if constexpr (F == Elementary::expm1)
    r = _ZGVdN4v_expm1(v);
  else if constexpr (F == Elementary::cbrt)
    r = _ZGVdN4v_cbrt(v);
#endif
  _mm256_storeu_pd(y, r);
#endif
#endif
}
#endif

}  // namespace detail

/// y[k] = f(x[k]) for k < n. Both arrays hold at least n rounded up to log_lanes values (the tail
/// of x is read, so it must be initialised; its values are written to the tail of y).
template <Elementary F>
inline void elementary_array(const Real* x, Real* y, std::size_t n) {
#if defined(MATERIA_HAVE_LIBMVEC)
  if constexpr (detail::has_vector_form<F>) {
    for (std::size_t k = 0; k < n; k += log_lanes) detail::elementary_call<F>(x + k, y + k);
    return;
  }
#endif
  for (std::size_t k = 0; k < n; ++k) y[k] = detail::elementary<F>(x[k]);
}

/// y[k] = ln x[k] for k < n (as elementary_array).
inline void log_array(const Real* x, Real* y, std::size_t n) {
  elementary_array<Elementary::log>(x, y, n);
}

/// f of every lane of v (T = Lanes8 or Lanes16): the lanes in whole vector calls, a spare tail
/// of a call filled with 1.
template <Elementary F, class T>
inline T elementary_lanes(const T& v) {
  constexpr int n = sizeof(T) / sizeof(Real);
  constexpr int m = n > log_lanes ? n : log_lanes;
  alignas(64) Real x[m], y[m];
  std::memcpy(x, &v, sizeof v);
  for (int k = n; k < m; ++k) x[k] = 1;
  elementary_array<F>(x, y, n);
  T r;
  std::memcpy(&r, y, sizeof r);
  return r;
}

/// ln x, e^x, e^x - 1 and the cube root of one Real (std::) or of every lane of a vector (the
/// vector forms above), so that a model's formula written once for T = Real or lanes takes them.
inline Real log_of(Real x) {
  return std::log(x);
}
inline Real exp_of(Real x) {
  return std::exp(x);
}
inline Real expm1_of(Real x) {
  return std::expm1(x);
}
inline Real cbrt_of(Real x) {
  return std::cbrt(x);
}
inline Lanes8 log_of(const Lanes8& x) {
  return elementary_lanes<Elementary::log>(x);
}
inline Lanes8 exp_of(const Lanes8& x) {
  return elementary_lanes<Elementary::exp>(x);
}
inline Lanes8 expm1_of(const Lanes8& x) {
  return elementary_lanes<Elementary::expm1>(x);
}
inline Lanes8 cbrt_of(const Lanes8& x) {
  return elementary_lanes<Elementary::cbrt>(x);
}
inline Lanes16 log_of(const Lanes16& x) {
  return elementary_lanes<Elementary::log>(x);
}
inline Lanes16 exp_of(const Lanes16& x) {
  return elementary_lanes<Elementary::exp>(x);
}
inline Lanes16 expm1_of(const Lanes16& x) {
  return elementary_lanes<Elementary::expm1>(x);
}
inline Lanes16 cbrt_of(const Lanes16& x) {
  return elementary_lanes<Elementary::cbrt>(x);
}

}  // namespace materia
