// The SIMD lane type of the CPU kernels (Lanes<L>), and eight particles' 3x3 matrices as nine
// vectors of 8 lanes (lane l = particle l) and back, for the kernels that run a particle per lane on
// records stored one particle after another (AoS).
//
// Row l of the 8 x 9 block (particle l's matrix, row-major) is read as one vector of its first 8
// entries; an 8 x 8 transpose (three rounds of two-operand shuffles, 24 in all) turns those into
// entries 0..7 by lane, and entry 8 is gathered from the 8 rows one by one. Storing runs the same
// steps backwards. Only data moves: the values are bitwise those of the matrices.
#pragma once
#include <cstring>
#include <type_traits>

#include "materia/core/vec.hpp"

namespace materia {

/// L Real lanes: the one vector type of the CPU kernels (GCC/Clang vector extension; the compiler
/// maps it to AVX-512, AVX2 or SSE as the target allows). A node record of L lanes packs the fields
/// a pass moves between particles and one node, so that one node's update is one vector operation.
template <int L>
struct LanesOf {
  typedef Real type __attribute__((vector_size(L * sizeof(Real))));
};
template <int L>
using Lanes = typename LanesOf<L>::type;

/// Smallest power of two >= n (lane counts).
constexpr int lane_count(int n) {
  int l = 1;
  while (l < n) l *= 2;
  return l;
}

/// Eight Real lanes (one AVX-512 register in double precision, one AVX2 register in single).
using Lanes8 = Lanes<8>;

/// Whether index[0..N-1] are N consecutive particles (whose records then lie in a row).
template <int N, class I>
inline bool consecutive(const I* index) {
  bool ok = true;
  for (int l = 1; l < N; ++l) ok &= index[l] == index[0] + static_cast<I>(l);
  return ok;
}

/// In-place 8 x 8 transpose: afterwards r[e][l] is what r[l][e] was.
inline void transpose8(Lanes8 (&r)[8]) {
  Lanes8 t[8], u[8];
  // Pairs of rows interleaved: t[2k] = (r2k[0], r2k+1[0], r2k[2], r2k+1[2], ...), t[2k+1] the odd entries.
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = __builtin_shufflevector(r[2 * k], r[2 * k + 1], 0, 8, 2, 10, 4, 12, 6, 14);
    t[2 * k + 1] = __builtin_shufflevector(r[2 * k], r[2 * k + 1], 1, 9, 3, 11, 5, 13, 7, 15);
  }
  // Pairs of entries: rows 4k..4k+3 in each vector.
  for (int k = 0; k < 2; ++k)
    for (int o = 0; o < 2; ++o) {
      u[4 * k + o] = __builtin_shufflevector(t[4 * k + o], t[4 * k + o + 2], 0, 1, 8, 9, 4, 5, 12, 13);
      u[4 * k + o + 2] = __builtin_shufflevector(t[4 * k + o], t[4 * k + o + 2], 2, 3, 10, 11, 6, 7, 14, 15);
    }
  // Halves: all eight rows.
  for (int e = 0; e < 4; ++e) {
    r[e] = __builtin_shufflevector(u[e], u[e + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    r[e + 4] = __builtin_shufflevector(u[e], u[e + 4], 4, 5, 6, 7, 12, 13, 14, 15);
  }
}

/// out[e][l] = m[l].c[e]: entry e (row-major) of the matrices m[0..7].
// Entry 8 is written lane by lane. Depending on where g++ 12 inlines this, it may take out[8] as
// read before the loop has written all its lanes (a false -Wmaybe-uninitialized). An initializer
// list instead is slower (docs/performance.md#lane-transposes).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
inline void load_lanes8(const Mat<3>* m, Lanes8 (&out)[9]) {
  Lanes8 r[8];
  for (int l = 0; l < 8; ++l) std::memcpy(&r[l], m[l].c.data(), sizeof(Lanes8));
  transpose8(r);
  for (int e = 0; e < 8; ++e) out[e] = r[e];
  for (int l = 0; l < 8; ++l) out[8][l] = m[l].c[8];
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/// m[l].c[e] = in[e][l]: the inverse of load_lanes8.
inline void store_lanes8(const Lanes8 (&in)[9], Mat<3>* m) {
  Lanes8 r[8];
  for (int e = 0; e < 8; ++e) r[e] = in[e];
  transpose8(r);
  for (int l = 0; l < 8; ++l) {
    std::memcpy(m[l].c.data(), &r[l], sizeof(Lanes8));
    m[l].c[8] = in[8][l];
  }
}

/// det F of eight (T = Lanes8) or sixteen (Lanes16) matrices in lanes (f[e] = entry e, row-major):
/// the cofactor expansion of det() (core/vec.hpp), lane by lane.
template <class T>
inline T det_lanes8(const T (&f)[9]) {
  return f[0] * (f[4] * f[8] - f[5] * f[7]) - f[1] * (f[3] * f[8] - f[5] * f[6]) + f[2] * (f[3] * f[7] - f[4] * f[6]);
}

/// Sixteen Real lanes: two blocks of eight particles side by side (one AVX-512 register in single
/// precision), for the lane code that can fill it.
using Lanes16 = Lanes<16>;

/// Two eight-lane vectors as one of sixteen, and back.
inline Lanes16 join_lanes8(const Lanes8& lo, const Lanes8& hi) {
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}
inline Lanes8 low_lanes8(const Lanes16& v) {
  return __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7);
}
inline Lanes8 high_lanes8(const Lanes16& v) {
  return __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15);
}

/// out[e][l] = m[l].c[e] for sixteen matrices: two load_lanes8, joined.
inline void load_lanes16(const Mat<3>* m, Lanes16 (&out)[9]) {
  Lanes8 lo[9], hi[9];
  load_lanes8(m, lo);
  load_lanes8(m + 8, hi);
  for (int e = 0; e < 9; ++e) out[e] = join_lanes8(lo[e], hi[e]);
}

/// m[l].c[e] = in[e][l] for sixteen matrices: the inverse of load_lanes16.
inline void store_lanes16(const Lanes16 (&in)[9], Mat<3>* m) {
  Lanes8 lo[9], hi[9];
  for (int e = 0; e < 9; ++e) lo[e] = low_lanes8(in[e]), hi[e] = high_lanes8(in[e]);
  store_lanes8(lo, m);
  store_lanes8(hi, m + 8);
}

/// out[a][l] = v[l][a]: the eight vectors v[0..7] (24 consecutive values) as three lane vectors.
inline void load_vec3_lanes8(const Vec<3>* v, Lanes8 (&out)[3]) {
  Lanes8 a[3];
  std::memcpy(a, v, sizeof a);
  // Value k of the 24 is a[k / 8][k % 8]; lane l of component c is value 3 l + c.
  const Lanes8 x = __builtin_shufflevector(a[0], a[1], 0, 3, 6, 9, 12, 15, 0, 0);
  const Lanes8 y = __builtin_shufflevector(a[0], a[1], 1, 4, 7, 10, 13, 0, 0, 0);
  const Lanes8 z = __builtin_shufflevector(a[0], a[1], 2, 5, 8, 11, 14, 0, 0, 0);
  out[0] = __builtin_shufflevector(x, a[2], 0, 1, 2, 3, 4, 5, 10, 13);
  out[1] = __builtin_shufflevector(y, a[2], 0, 1, 2, 3, 4, 8, 11, 14);
  out[2] = __builtin_shufflevector(z, a[2], 0, 1, 2, 3, 4, 9, 12, 15);
}

/// N = 8 or 16 lanes.
template <int N>
using LanesN = std::conditional_t<N == 16, Lanes16, Lanes8>;

/// load_lanes8 / load_lanes16, store_lanes8 / store_lanes16 and load_vec3_lanes8 for N lanes.
template <int N>
inline void load_block(const Mat<3>* m, LanesN<N> (&out)[9]) {
  if constexpr (N == 8)
    load_lanes8(m, out);
  else
    load_lanes16(m, out);
}
template <int N>
inline void store_block(const LanesN<N> (&in)[9], Mat<3>* m) {
  if constexpr (N == 8)
    store_lanes8(in, m);
  else
    store_lanes16(in, m);
}
template <int N>
inline void load_vec3_block(const Vec<3>* v, LanesN<N> (&out)[3]) {
  if constexpr (N == 8) {
    load_vec3_lanes8(v, out);
  } else {
    Lanes8 lo[3], hi[3];
    load_vec3_lanes8(v, lo);
    load_vec3_lanes8(v + 8, hi);
    for (int a = 0; a < 3; ++a) out[a] = join_lanes8(lo[a], hi[a]);
  }
}

}  // namespace materia
