// Prototype, not part of the build: the cost of P2G's per-particle set-up (docs/performance.md,
// 2026-12-18 evening) with the particle arrays as they are (a 3x3 matrix per particle) and with
// F, sigma and C stored in tiles of 8 particles (component-major within a tile). The set-up forms,
// for MLS with an APIC momentum term in 3D, the 8-lane record u_0 (mass, momentum, MLS force) and
// the three affine columns A_a, as p2g_kernel does; the tiled version forms them for 8 particles
// per vector and transposes them into per-particle records (__builtin_shufflevector, 24 shuffles
// per 8 x 8 block).
//
// Build and run (one thread, pinned):
//   g++ -O3 -march=native -ffp-contract=fast -std=c++20 bench/prototypes/p2g_setup_tiles.cpp -o /tmp/p2g_setup
//   taskset -c 1 /tmp/p2g_setup 262144   # particles (the calibration deck); 2048 keeps them in L2
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

typedef double V8 __attribute__((vector_size(64)));

struct Mat3 {
  double c[9];
};
struct Vec3 {
  double c[3];
};
struct Terms {
  V8 u0, column[3];
};

// An 8 x 8 transpose: out[l][r] = in[r][l].
static inline void transpose(const V8* in, V8* out) {
  V8 t[8], u[8];
  for (int i = 0; i < 4; ++i) {
    t[2 * i] = __builtin_shufflevector(in[2 * i], in[2 * i + 1], 0, 8, 2, 10, 4, 12, 6, 14);
    t[2 * i + 1] = __builtin_shufflevector(in[2 * i], in[2 * i + 1], 1, 9, 3, 11, 5, 13, 7, 15);
  }
  for (int h = 0; h < 2; ++h)
    for (int i = 0; i < 2; ++i) {
      const V8 a = t[4 * h + i], b = t[4 * h + i + 2];
      u[4 * h + 2 * i] = __builtin_shufflevector(a, b, 0, 1, 8, 9, 4, 5, 12, 13);
      u[4 * h + 2 * i + 1] = __builtin_shufflevector(a, b, 2, 3, 10, 11, 6, 7, 14, 15);
    }
  // u[0]: rows 0-3, elements (0, 4); u[1]: (2, 6); u[2]: (1, 5); u[3]: (3, 7); u[4..7] rows 4-7.
  const int element[4][2] = {{0, 4}, {2, 6}, {1, 5}, {3, 7}};
  for (int q = 0; q < 4; ++q) {
    out[element[q][0]] = __builtin_shufflevector(u[q], u[q + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    out[element[q][1]] = __builtin_shufflevector(u[q], u[q + 4], 4, 5, 6, 7, 12, 13, 14, 15);
  }
}

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) / 8 * 8 : 262144;
  const double factor = -1.0 / (0.25 * (1.0 / 32) * (1.0 / 32));  // MLS: -1 / (D_p h^2)
  const double xb[3] = {0.29, 0.29, 0.29};                        // a stencil base (m)
  std::vector<Mat3> S(n), C(n), F(n);
  std::vector<Vec3> v(n), x(n);
  std::vector<double> m(n, 0.003), V0(n, 3e-6);
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 9; ++c) {
      S[i].c[c] = 1 + 1e-3 * static_cast<double>((i + static_cast<std::size_t>(c)) % 7);
      C[i].c[c] = 0.1 * c;
      F[i].c[c] = (c % 4 == 0) + 1e-4 * c;
    }
    for (int c = 0; c < 3; ++c) {
      v[i].c[c] = 1 + c;
      x[i].c[c] = 0.3 + 1e-9 * static_cast<double>(i);
    }
  }
  // The same data in tiles: component c of particle i at [(i / 8) * K + c][i % 8].
  auto tile = [n](auto get, int K) {
    std::vector<V8> t(n / 8 * static_cast<std::size_t>(K));
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < K; ++c)
        t[i / 8 * static_cast<std::size_t>(K) + static_cast<std::size_t>(c)][i % 8] = get(i, c);
    return t;
  };
  const auto St = tile([&](std::size_t i, int c) { return S[i].c[c]; }, 9);
  const auto Ct = tile([&](std::size_t i, int c) { return C[i].c[c]; }, 9);
  const auto Ft = tile([&](std::size_t i, int c) { return F[i].c[c]; }, 9);
  const auto vt = tile([&](std::size_t i, int c) { return v[i].c[c]; }, 3);
  const auto xt = tile([&](std::size_t i, int c) { return x[i].c[c]; }, 3);
  const auto mt = tile([&](std::size_t i, int) { return m[i]; }, 1);
  const auto Vt = tile([&](std::size_t i, int) { return V0[i]; }, 1);
  // Per particle, lane by lane (as p2g_kernel).
  auto per_particle_terms = [&](std::size_t i, Terms& result) {
    if (i + 8 < n)
      for (const Mat3* a : {&S[i + 8], &C[i + 8], &F[i + 8]}) {
        __builtin_prefetch(a);
        __builtin_prefetch(reinterpret_cast<const char*>(a) + 64);
      }
    const double* f = F[i].c;
    const double J =
        f[0] * (f[4] * f[8] - f[5] * f[7]) - f[1] * (f[3] * f[8] - f[5] * f[6]) + f[2] * (f[3] * f[7] - f[4] * f[6]);
    const double k = V0[i] * J * factor, mm = m[i];
    Terms t{};
    t.u0[0] = mm;
    for (int r = 0; r < 3; ++r) t.u0[1 + r] = mm * v[i].c[r];
    for (int a = 0; a < 3; ++a)
      for (int r = 0; r < 3; ++r) t.column[a][4 + r] = S[i].c[3 * r + a];
    for (int a = 0; a < 3; ++a) t.column[a] *= k;
    for (int a = 0; a < 3; ++a) {
      V8 cc{};
      for (int r = 0; r < 3; ++r) cc[1 + r] = C[i].c[3 * r + a];
      t.column[a] += mm * cc;
    }
    for (int a = 0; a < 3; ++a) t.u0 += (xb[a] - x[i].c[a]) * t.column[a];
    result = t;
  };
  // Tile q: 8 particles per vector, then transposed into per-particle records.
  auto tiled_terms = [&](std::size_t q, Terms* t) {
    const V8 *f = &Ft[9 * q], *s = &St[9 * q], *c9 = &Ct[9 * q], *vv = &vt[3 * q], *xx = &xt[3 * q];
    const V8 mm = mt[q];
    const V8 J =
        f[0] * (f[4] * f[8] - f[5] * f[7]) - f[1] * (f[3] * f[8] - f[5] * f[6]) + f[2] * (f[3] * f[7] - f[4] * f[6]);
    const V8 k = Vt[q] * J * factor;
    V8 U[8] = {}, A[3][8] = {};
    U[0] = mm;
    for (int r = 0; r < 3; ++r) {
      V8 um = mm * vv[r], uf{};
      for (int a = 0; a < 3; ++a) {
        const V8 d0 = xb[a] - xx[a], cm = mm * c9[3 * r + a], cf = s[3 * r + a] * k;
        A[a][1 + r] = cm;
        A[a][4 + r] = cf;
        um += d0 * cm;
        uf += d0 * cf;
      }
      U[1 + r] = um;
      U[4 + r] = uf;
    }
    V8 o[8];
    transpose(U, o);
    for (int l = 0; l < 8; ++l) t[l].u0 = o[l];
    for (int a = 0; a < 3; ++a) {
      transpose(A[a], o);
      for (int l = 0; l < 8; ++l) t[l].column[a] = o[l];
    }
  };
  // Both give the same records (to round-off: the association of the sums may differ).
  double worst = 0;
  for (std::size_t q = 0; q < std::min<std::size_t>(n / 8, 64); ++q) {
    Terms a[8], b[8];
    for (int l = 0; l < 8; ++l) per_particle_terms(8 * q + static_cast<std::size_t>(l), a[l]);
    tiled_terms(q, b);
    for (int l = 0; l < 8; ++l)
      for (int r = 0; r < 8; ++r) {
        worst = std::max(worst, std::abs(a[l].u0[r] - b[l].u0[r]) / (1 + std::abs(a[l].u0[r])));
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(a[l].column[c][r] - b[l].column[c][r]) / (1 + std::abs(a[l].column[c][r])));
      }
  }
  std::printf("largest relative difference between the two set-ups: %.1e\n", worst);
  static Terms out[64];
  double check = 0;
  const std::size_t reps = std::max<std::size_t>(1, 2621440 / n);
  for (int round = 0; round < 3; ++round) {
    auto t0 = std::chrono::steady_clock::now();
    for (std::size_t rep = 0; rep < reps; ++rep)
      for (std::size_t i = 0; i < n; ++i) per_particle_terms(i, out[i & 63]);
    const double per_particle = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const Terms& t : out) check += t.u0[1] + t.column[2][5];
    t0 = std::chrono::steady_clock::now();
    for (std::size_t rep = 0; rep < reps; ++rep)
      for (std::size_t q = 0; q < n / 8; ++q) tiled_terms(q, out + (q & 7) * 8);
    const double tiled = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const Terms& t : out) check += t.u0[1] + t.column[2][5];
    const double steps = static_cast<double>(reps * n);
    std::printf("%zu particles: per particle %.2f ns, tiles of 8 %.2f ns per particle (check %g)\n", n,
                per_particle / steps * 1e9, tiled / steps * 1e9, check);
  }
}
