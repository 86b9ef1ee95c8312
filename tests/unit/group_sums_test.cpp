// G2P sums of a group of particles sharing a stencil base, a particle per vector lane
// (transfer/cpu/group_sums.hpp), against the per-particle sum factorisation (transfer/separable.hpp);
// and the within-bin sort by stencil base that forms the groups (grid/particle_blocks.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "materia/grid/particle_blocks.hpp"
#include "materia/shape/kernels_1d.hpp"
#include "materia/transfer/cpu/group_sums.hpp"
#include "materia/transfer/separable.hpp"

using namespace materia;
using materia::Lanes;
using transfer::group_lanes;
using transfer::GroupLanes;

namespace {

grid::GridGeometry<3> geometry() {
  grid::GridGeometry<3> g;
  g.cell_size = 0.1;
  for (int a = 0; a < 3; ++a) {
    g.origin[a] = -0.4;
    g.cells[static_cast<std::size_t>(a)] = 16;
  }
  return g;
}

// n particles sharing the stencil base of shape S (cell 5, 6, 7 from the origin), random records
// in a local grid; every lane of the group sums equals the particle's own separable sums.
template <class S, int L, int U, int F, bool Moments, bool Gradients>
void check_group(int n) {
  const auto geo = geometry();
  std::mt19937 rng(11 + n);
  std::uniform_real_distribution<Real> u(-1, 1);
  std::vector<Lanes<L>> records(static_cast<std::size_t>(transfer::LocalGrid<3>::size));
  for (auto& r : records)
    for (int k = 0; k < L; ++k) r[k] = u(rng);
  const std::array<int, 3> base{5, 6, 7};
  const std::array<int, 3> corner{-2, -2, -2};  // bin (0, 0, 0)
  const Lanes<L>* at = records.data() + transfer::LocalGrid<3>::index(base, corner);
  std::uniform_real_distribution<Real> frac(0, Real(0.999));
  const Real shift = S::base_shift;
  std::vector<Vec<3>> x(static_cast<std::size_t>(n));
  transfer::GroupPositions<3> pos;
  for (int l = 0; l < n; ++l)
    for (int a = 0; a < 3; ++a) {
      const Real xi = base[static_cast<std::size_t>(a)] + shift + frac(rng);
      x[static_cast<std::size_t>(l)][a] = geo.origin[a] + xi * geo.cell_size;
      pos.x[a][l] = x[static_cast<std::size_t>(l)][a];
    }
  const Real inv_h = 1 / geo.cell_size;
  transfer::GroupWeights<3, S::width> gw;
  for (int a = 0; a < 3; ++a) {
    for (int l = n; l < group_lanes; ++l) pos.x[a][l] = pos.x[a][0];
    GroupLanes f;
    std::memcpy(&f, pos.x[a], sizeof f);
    f = (f - geo.origin[a]) * inv_h - static_cast<Real>(base[static_cast<std::size_t>(a)]);
    S::weights_of_fraction(f, gw.w[a], gw.dw[a]);
    for (int o = 0; o < S::width; ++o) gw.dw[a][o] *= inv_h;
  }
  GroupLanes s0[U], moment[3][3], gradient[3][3];
  transfer::group_sums<3, S::width, L, U, 3, F, Moments, Gradients>(gw, at, s0, moment, gradient);
  for (int l = 0; l < n; ++l) {
    shape::Weights<3, S> wt;
    const bool inside = shape::compute_weights<3, S>(geo, x[static_cast<std::size_t>(l)], Mat<3>{}, wt);
    ASSERT_TRUE(inside);
    ASSERT_EQ(wt.base, base);
    Lanes<L> e0, em[3], eg[3];
    transfer::separable_sums<3, S, L, Moments, Gradients>(wt, at, e0, em, eg);
    const Real tol = 1e-13;
    for (int r = 0; r < U; ++r) EXPECT_NEAR(s0[r][l], e0[r], tol) << "lane " << l << " s0 " << r;
    for (int b = 0; b < 3; ++b)
      for (int r = 0; r < 3; ++r) {
        if constexpr (Moments) {
          EXPECT_NEAR(moment[b][r][l], em[b][F + r], tol) << "lane " << l;
        }
        if constexpr (Gradients) {
          EXPECT_NEAR(gradient[b][r][l], eg[b][F + r], tol * inv_h) << "lane " << l;
        }
      }
  }
}

}  // namespace

TEST(GroupSums, QuadraticBSplineMomentsMatchTheParticleSums) {
  for (int n : {1, 3, group_lanes}) check_group<shape::BSpline2, 4, 3, 0, true, false>(n);
}

TEST(GroupSums, LinearGradientsOfTwoRecordsMatchTheParticleSums) {
  // FLIP's records: new and old velocity (U = 6), gradients of the new one.
  for (int n : {2, group_lanes}) check_group<shape::Linear, 8, 6, 0, false, true>(n);
}

TEST(GroupSums, MomentsOfTheSecondRecordMatch) {
  // MUSL/USF's velocity gradient reads the moments of lanes 3..5 (F = 3).
  check_group<shape::BSpline2, 8, 6, 3, true, true>(group_lanes);
}

TEST(GroupSums, BinsAreSortedByStencilBase) {
  const auto geo = geometry();
  std::mt19937 rng(5);
  std::uniform_real_distribution<Real> u(0, 1);
  std::vector<Vec<3>> x(3000);
  for (auto& xi : x)
    for (int a = 0; a < 3; ++a) xi[a] = geo.origin[a] + u(rng) * 16 * geo.cell_size;
  grid::ParticleBlocks<3> b;
  const Real shift = 0.5;
  grid::bin_particles(geo, x, b, 0, x.size(), shift);
  const auto before = b.order;
  grid::sort_bins_by_base(geo, x, shift, b);
  auto base = [&](std::uint32_t i) {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a)
      c[static_cast<std::size_t>(a)] = shape::BSpline2::base_of((x[i][a] - geo.origin[a]) / geo.cell_size);
    return c;
  };
  for (const auto& bin : b.bins) {
    std::vector<std::uint32_t> a(before.begin() + static_cast<std::ptrdiff_t>(bin.begin),
                                 before.begin() + static_cast<std::ptrdiff_t>(bin.end));
    std::vector<std::uint32_t> s(b.order.begin() + static_cast<std::ptrdiff_t>(bin.begin),
                                 b.order.begin() + static_cast<std::ptrdiff_t>(bin.end));
    for (std::uint32_t i : s) {
      // Every particle's stencil base lies in its bin (binning by the cell of x / h - 1/2).
      for (int d = 0; d < 3; ++d)
        EXPECT_EQ(base(i)[static_cast<std::size_t>(d)] / 8, bin.coord[static_cast<std::size_t>(d)]);
    }
    for (std::size_t k = 1; k < s.size(); ++k) {
      const auto p = base(s[k - 1]), q = base(s[k]);
      EXPECT_TRUE(p < q || (p == q && s[k - 1] < s[k])) << "bin order not by base, then index";
    }
    std::sort(a.begin(), a.end());
    std::sort(s.begin(), s.end());
    EXPECT_EQ(a, s);  // the same particles
  }
}

namespace {

// n particles at random places in the cell of stencil base `base`, their positions stored in
// lanes first .. first + n - 1 of `pos`.
template <class S>
void place(std::mt19937& rng, const std::array<int, 3>& base, int first, int n, transfer::GroupPositions<3>& pos) {
  const auto geo = geometry();
  std::uniform_real_distribution<Real> frac(0, Real(0.999));
  for (int l = first; l < first + n; ++l)
    for (int a = 0; a < 3; ++a)
      pos.x[a][l] = geo.origin[a] + (base[static_cast<std::size_t>(a)] + S::base_shift + frac(rng)) * geo.cell_size;
}

// Lane weights about each lane's own base: base, and base + 1 along z from lane `split` on.
template <class S>
transfer::GroupWeights<3, S::width> own_weights(const transfer::GroupPositions<3>& pos, const std::array<int, 3>& base,
                                                int split) {
  const auto geo = geometry();
  const Real inv_h = 1 / geo.cell_size;
  transfer::GroupWeights<3, S::width> gw;
  for (int a = 0; a < 3; ++a) {
    GroupLanes f, own;
    std::memcpy(&f, pos.x[a], sizeof f);
    for (int l = 0; l < group_lanes; ++l) own[l] = base[static_cast<std::size_t>(a)] + (a == 2 && l >= split ? 1 : 0);
    f = (f - geo.origin[a]) * inv_h - own;
    S::weights_of_fraction(f, gw.w[a], gw.dw[a]);
    for (int o = 0; o < S::width; ++o) gw.dw[a][o] *= inv_h;
  }
  return gw;
}

// Two groups, bases b and b + e_z, summed as a pair (W + 1 nodes along z) give every lane its own
// group's sums: the same terms in the same order, plus products with a zero weight. With g++ they
// are the same bits (the 24 example and verification scenes give byte-identical outputs with and
// without the pairs); clang 14 contracts the two instantiations' multiply-adds differently, so
// there they agree to round-off.
inline void expect_same(Real a, Real b, const char* what, int lane) {
#if defined(__clang__)
  EXPECT_NEAR(a, b, 16 * std::numeric_limits<Real>::epsilon()) << what << " lane " << lane;
#else
  EXPECT_EQ(a, b) << what << " lane " << lane;
#endif
}

template <class S, int L, int U, int F, bool Moments, bool Gradients>
void check_pair(int n1, int n2) {
  std::mt19937 rng(7 + n1 * 31 + n2);
  std::uniform_real_distribution<Real> u(-1, 1);
  std::vector<Lanes<L>> records(static_cast<std::size_t>(transfer::LocalGrid<3>::size));
  for (auto& r : records)
    for (int k = 0; k < L; ++k) r[k] = u(rng);
  const std::array<int, 3> b1{5, 6, 7}, b2{5, 6, 8}, corner{-2, -2, -2};
  transfer::GroupPositions<3> pos{};
  place<S>(rng, b1, 0, n1, pos);
  place<S>(rng, b2, n1, n2, pos);
  transfer::GroupPositions<3> second{};  // the second group alone, from lane 0
  for (int a = 0; a < 3; ++a)
    for (int l = 0; l < n2; ++l) second.x[a][l] = pos.x[a][n1 + l];
  const auto pair_own = own_weights<S>(pos, b1, n1);
  transfer::GroupWeights<3, S::width, S::width + 1> pw;
  transfer::pair_weights<3, S::width>(pair_own, n1, pw);
  const auto g1 = own_weights<S>(pos, b1, group_lanes), g2 = own_weights<S>(second, b2, group_lanes);
  const Lanes<L>* at1 = records.data() + transfer::LocalGrid<3>::index(b1, corner);
  const Lanes<L>* at2 = records.data() + transfer::LocalGrid<3>::index(b2, corner);
  GroupLanes p0[U], pm[3][3], pg[3][3], a0[U], am[3][3], ag[3][3], c0[U], cm[3][3], cg[3][3];
  transfer::group_sums<3, S::width, L, U, 3, F, Moments, Gradients>(pw, at1, p0, pm, pg);
  transfer::group_sums<3, S::width, L, U, 3, F, Moments, Gradients>(g1, at1, a0, am, ag);
  transfer::group_sums<3, S::width, L, U, 3, F, Moments, Gradients>(g2, at2, c0, cm, cg);
  for (int l = 0; l < n1 + n2; ++l) {
    const bool first = l < n1;
    const int k = first ? l : l - n1;
    for (int r = 0; r < U; ++r) expect_same(p0[r][l], first ? a0[r][k] : c0[r][k], "s0", l);
    for (int b = 0; b < 3; ++b)
      for (int r = 0; r < 3; ++r) {
        if constexpr (Moments) {
          expect_same(pm[b][r][l], first ? am[b][r][k] : cm[b][r][k], "moment", l);
        }
        if constexpr (Gradients) {
          expect_same(pg[b][r][l], first ? ag[b][r][k] : cg[b][r][k], "gradient", l);
        }
      }
  }
}

}  // namespace

TEST(GroupSums, APairOfNeighbourGroupsSumsAsEachGroupBitForBit) {
  for (auto [n1, n2] : {std::pair{1, 1}, {group_lanes / 2, group_lanes / 2}, {group_lanes - 3, 3}}) {
    check_pair<shape::BSpline2, 4, 3, 0, true, false>(n1, n2);  // APIC/MLS: moments
    check_pair<shape::Linear, 8, 6, 0, false, true>(n1, n2);    // FLIP: gradients
    check_pair<shape::BSpline2, 8, 6, 3, true, true>(n1, n2);   // USF/MUSL: both, of the second record
  }
}
