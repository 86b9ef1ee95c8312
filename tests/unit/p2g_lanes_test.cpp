// The 3D linear P2G that sums a cell's particles with the stencil nodes in vector lanes
// (transfer/cpu/p2g_linear.hpp) against node sums formed particle by particle and node by node from
// the definitions: m_i = sum w m, (m v)_i = sum w m v, f_i = -sum J V0 sigma grad w, f_ext_i = sum w m b;
// and the MLS P2G with its set-up in lanes (transfer/cpu/p2g_mls.hpp) against the per-particle kernel.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <vector>

#include "materia/grid/particle_blocks.hpp"
#include "materia/transfer/p2g.hpp"

using namespace materia;

namespace {

struct NodeSums {
  long double m = 0;
  long double mv[3]{}, f[3]{}, fe[3]{};
};

grid::GridGeometry<3> geometry() {
  grid::GridGeometry<3> g;
  g.cell_size = 0.1;
  for (int a = 0; a < 3; ++a) {
    g.origin[a] = -0.4;
    g.cells[static_cast<std::size_t>(a)] = 24;
  }
  return g;
}

// Particles in runs that share a cell (2 x 2 x 2 per cell over a block of cells, as seeding gives),
// some moved to other cells, with random v, F near I, sigma and body forces.
particles::ParticleSet<3> particles_in_cells(const grid::GridGeometry<3>& geo, bool shuffled) {
  particles::ParticleSet<3> p;
  p.keep_domain = false;
  p.keep_velocity_gradient = false;
  std::mt19937 rng(5);
  std::uniform_real_distribution<Real> u(-1, 1), frac(0.01, 0.99);
  const Real h = geo.cell_size;
  Index id = 0;
  for (int i = 3; i < 14; ++i)
    for (int j = 5; j < 13; ++j)
      for (int k = 2; k < 11; ++k)
        for (int q = 0; q < 8; ++q) {
          Vec<3> x{{geo.origin[0] + (i + frac(rng)) * h, geo.origin[1] + (j + frac(rng)) * h,
                    geo.origin[2] + (k + frac(rng)) * h}};
          if (q == 7 && (i + j + k) % 3 == 0) x[1] += 2.5 * h;  // a particle that left its cell
          p.add(id++, 0, 0, Real(0.5) + frac(rng), Real(1e-3) * (1 + frac(rng)), x, Vec<3>{{u(rng), u(rng), u(rng)}},
                Mat<3>{});
        }
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (shuffled) std::shuffle(order.begin(), order.end(), rng);
  particles::ParticleSet<3> s;
  s.keep_domain = false;
  s.keep_velocity_gradient = false;
  for (std::size_t i : order) s.add(p.id[i], 0, 0, p.mass[i], p.volume0[i], p.position[i], p.velocity[i], Mat<3>{});
  s.body_force.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        s.deformation[i](a, b) = (a == b ? 1 : 0) + Real(0.2) * u(rng);
        s.stress[i](a, b) = 1e3 * u(rng);
      }
    for (int a = 0; a < 3; ++a) s.body_force[i][a] = 10 * u(rng);
  }
  return s;
}

std::map<Index, NodeSums> reference(const particles::ParticleSet<3>& p, const grid::Grid<3>& g) {
  std::map<Index, NodeSums> sums;
  const auto& geo = g.geometry;
  const Real h = geo.cell_size;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::array<int, 3> base;
    Real f[3];
    for (int a = 0; a < 3; ++a) {
      const Real xi = (p.position[i][a] - geo.origin[a]) / h;
      base[static_cast<std::size_t>(a)] = static_cast<int>(std::floor(xi));
      f[a] = xi - base[static_cast<std::size_t>(a)];
    }
    const long double vol = static_cast<long double>(p.volume0[i]) * det(p.deformation[i]);
    for (int n = 0; n < 8; ++n) {
      const int o[3] = {n >> 2, (n >> 1) & 1, n & 1};
      long double w1[3], dw1[3];
      for (int a = 0; a < 3; ++a) {
        w1[a] = o[a] ? f[a] : 1 - static_cast<long double>(f[a]);
        dw1[a] = (o[a] ? 1 : -1) / static_cast<long double>(h);
      }
      const long double w = w1[0] * w1[1] * w1[2];
      const long double gw[3] = {dw1[0] * w1[1] * w1[2], w1[0] * dw1[1] * w1[2], w1[0] * w1[1] * dw1[2]};
      const Index node = g.node_index({base[0] + o[0], base[1] + o[1], base[2] + o[2]});
      EXPECT_GE(node, 0) << "particle " << i << " reaches a node that is not stored";
      NodeSums& s = sums[node];
      s.m += w * p.mass[i];
      for (int r = 0; r < 3; ++r) {
        s.mv[r] += w * p.mass[i] * p.velocity[i][r];
        for (int b = 0; b < 3; ++b) s.f[r] -= vol * p.stress[i](r, b) * gw[b];
        s.fe[r] += w * p.mass[i] * p.body_force[i][r];
      }
    }
  }
  return sums;
}

// The grid after one P2G pass of `what` (fields zeroed first), linear FLIP or bspline2 MLS.
template <class S = shape::Linear>
grid::Grid<3> deposit(const particles::ParticleSet<3>& p, grid::ParticleBlocks<3>& blocks, transfer::Deposit what,
                      bool body, int threads) {
  grid::Grid<3> g(geometry());
  grid::bin_particles(g.geometry, p.position, blocks, 0, static_cast<std::size_t>(-1), S::base_shift);
  grid::activate_blocks(blocks, g, {});
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  const auto t = std::is_same_v<S, shape::Linear> ? transfer::Transfer::flip : transfer::Transfer::mls;
  transfer::p2g<3, S>(p, blocks, g, t, what, body);
  omp_set_num_threads(saved);
  return g;
}

// The largest magnitude of each deposited field over the grid's nodes: the scales of the
// round-off tolerances.
struct Scales {
  Real m = 0, mv = 0, f = 0, fe = 0;
};
Scales scales(const grid::Grid<3>& g) {
  Scales s;
  for (std::size_t k = 0; k < static_cast<std::size_t>(g.size()); ++k) {
    s.m = std::max(s.m, std::abs(g.mass[k]));
    for (int r = 0; r < 3; ++r) {
      s.mv = std::max(s.mv, std::abs(g.momentum[k][r]));
      s.f = std::max(s.f, std::abs(g.force[k][r]));
      s.fe = std::max(s.fe, std::abs(g.external_force[k][r]));
    }
  }
  return s;
}

void check_against_reference(bool shuffled) {
  const auto p = particles_in_cells(geometry(), shuffled);
  grid::ParticleBlocks<3> blocks;
  const grid::Grid<3> g = deposit(p, blocks, transfer::Deposit::all, true, 1);
  const auto ref = reference(p, g);
  long double m_max = 0, mv_max = 0, f_max = 0, fe_max = 0;
  for (const auto& [node, s] : ref) {
    m_max = std::max(m_max, std::abs(s.m));
    for (int r = 0; r < 3; ++r) {
      mv_max = std::max(mv_max, std::abs(s.mv[r]));
      f_max = std::max(f_max, std::abs(s.f[r]));
      fe_max = std::max(fe_max, std::abs(s.fe[r]));
    }
  }
  const long double tol = 64 * std::numeric_limits<Real>::epsilon();
  std::size_t reached = 0;
  for (Index k = 0; k < g.size(); ++k) {
    const auto it = ref.find(k);
    if (it == ref.end()) {  // a node no particle reaches
      EXPECT_EQ(g.mass[static_cast<std::size_t>(k)], 0);
      continue;
    }
    ++reached;
    const NodeSums& s = it->second;
    const auto ku = static_cast<std::size_t>(k);
    EXPECT_NEAR(g.mass[ku], s.m, tol * m_max) << "node " << k;
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(g.momentum[ku][r], s.mv[r], tol * mv_max) << "node " << k;
      EXPECT_NEAR(g.force[ku][r], s.f[r], tol * f_max) << "node " << k;
      EXPECT_NEAR(g.external_force[ku][r], s.fe[r], tol * fe_max) << "node " << k;
    }
  }
  EXPECT_EQ(reached, ref.size());
  // G2P copies only the node boxes P2G reports: each particle's stencil lies in its bin's box.
  for (std::size_t q = 0; q < blocks.bins.size(); ++q) {
    const auto& bin = blocks.bins[q];
    const auto corner = transfer::LocalGrid<3>::corner(bin.coord);
    for (std::size_t j = bin.begin; j < bin.end; ++j)
      for (int a = 0; a < 3; ++a) {
        const int c = static_cast<int>(
                          std::floor((p.position[blocks.order[j]][a] - g.geometry.origin[a]) / g.geometry.cell_size)) -
                      corner[static_cast<std::size_t>(a)];
        EXPECT_GE(c, blocks.reached[q].lo[static_cast<std::size_t>(a)]);
        EXPECT_LE(c + 1, blocks.reached[q].hi[static_cast<std::size_t>(a)]);
      }
  }
}

/// Affine matrices C with entries uniform in (-20, 20) 1/s, from `seed`.
void random_affine(particles::ParticleSet<3>& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> u(-1, 1);
  for (auto& C : p.affine)
    for (Real& c : C.c) c = 20 * u(rng);
}

}  // namespace

TEST(P2gLinearLanes, MatchesTheNodeSumsParticlesInRunsOfACell) {
  check_against_reference(false);
}

TEST(P2gLinearLanes, MatchesTheNodeSumsParticlesInRandomOrder) {
  check_against_reference(true);
}

// Momentum and forces deposited in two passes (USF) give the one-pass sums, and the sums do not
// depend on the thread count (bit for bit).
TEST(P2gLinearLanes, SplitPassesAndThreadCountsGiveTheSameBits) {
  const auto p = particles_in_cells(geometry(), true);
  grid::ParticleBlocks<3> blocks;
  const auto all = deposit(p, blocks, transfer::Deposit::all, true, 1);
  const auto two = deposit(p, blocks, transfer::Deposit::all, true, 2);
  const auto mom = deposit(p, blocks, transfer::Deposit::momentum, true, 2);
  const auto frc = deposit(p, blocks, transfer::Deposit::force, true, 1);
  const auto no_body = deposit(p, blocks, transfer::Deposit::all, false, 1);
  ASSERT_EQ(all.size(), two.size());
  const auto [m_max, mv_max, f_max, fe_max] = scales(all);
  // Bit for bit across thread counts; across pass splits to round-off only (each split is its own
  // instantiation, which a compiler may contract differently: clang 14 does for MLS).
  const Real tol = 64 * std::numeric_limits<Real>::epsilon();
  for (std::size_t k = 0; k < static_cast<std::size_t>(all.size()); ++k) {
    EXPECT_EQ(all.mass[k], two.mass[k]);
    EXPECT_NEAR(all.mass[k], mom.mass[k], tol * m_max);
    EXPECT_NEAR(all.mass[k], no_body.mass[k], tol * m_max);
    for (int r = 0; r < 3; ++r) {
      EXPECT_EQ(all.momentum[k][r], two.momentum[k][r]);
      EXPECT_NEAR(all.momentum[k][r], mom.momentum[k][r], tol * mv_max);
      EXPECT_EQ(all.force[k][r], two.force[k][r]);
      EXPECT_NEAR(all.force[k][r], frc.force[k][r], tol * f_max);
      EXPECT_NEAR(all.force[k][r], no_body.force[k][r], tol * f_max);
      EXPECT_NEAR(all.external_force[k][r], frc.external_force[k][r], tol * fe_max);
      EXPECT_EQ(no_body.external_force[k][r], 0);
      EXPECT_EQ(frc.momentum[k][r], 0);
      EXPECT_EQ(mom.force[k][r], 0);
    }
  }
}

// MLS with bspline2: the set-up in lanes gives the per-particle kernel's node sums (to round-off:
// the lanes may contract multiply-adds differently), in one pass or two, and the same bits for any
// thread count.
TEST(P2gMlsLanes, MatchesThePerParticleKernel) {
  auto p = particles_in_cells(geometry(), true);
  random_affine(p, 9);
  grid::ParticleBlocks<3> blocks;
  const auto lanes = deposit<shape::BSpline2>(p, blocks, transfer::Deposit::all, false, 1);
  const auto two = deposit<shape::BSpline2>(p, blocks, transfer::Deposit::all, false, 2);
  const auto mom = deposit<shape::BSpline2>(p, blocks, transfer::Deposit::momentum, false, 1);
  const auto frc = deposit<shape::BSpline2>(p, blocks, transfer::Deposit::force, false, 2);
  const auto reached = blocks.reached;
  grid::Grid<3> ref(geometry());
  grid::activate_blocks(blocks, ref, {});
  transfer::p2g_kernel<3, shape::BSpline2, transfer::Transfer::mls, transfer::Deposit::all, false>(p, blocks, ref);
  const auto [m_max, mv_max, f_max, fe_max] = scales(ref);
  ASSERT_GT(f_max, 0);
  ASSERT_EQ(lanes.size(), ref.size());
  const Real tol = 64 * std::numeric_limits<Real>::epsilon();
  for (std::size_t k = 0; k < static_cast<std::size_t>(ref.size()); ++k) {
    EXPECT_NEAR(lanes.mass[k], ref.mass[k], tol * m_max) << "node " << k;
    EXPECT_EQ(lanes.mass[k], two.mass[k]);
    EXPECT_NEAR(lanes.mass[k], mom.mass[k], tol * m_max);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(lanes.momentum[k][r], ref.momentum[k][r], tol * mv_max) << "node " << k;
      EXPECT_NEAR(lanes.force[k][r], ref.force[k][r], tol * f_max) << "node " << k;
      EXPECT_EQ(lanes.momentum[k][r], two.momentum[k][r]);
      EXPECT_EQ(lanes.force[k][r], two.force[k][r]);
      EXPECT_NEAR(lanes.momentum[k][r], mom.momentum[k][r], tol * mv_max);
      EXPECT_NEAR(lanes.force[k][r], frc.force[k][r], tol * f_max);
      EXPECT_EQ(frc.momentum[k][r], 0);
    }
  }
  // The node boxes G2P copies are the per-particle kernel's.
  ASSERT_EQ(reached.size(), blocks.reached.size());
  for (std::size_t q = 0; q < reached.size(); ++q) {
    EXPECT_EQ(reached[q].lo, blocks.reached[q].lo) << "bin " << q;
    EXPECT_EQ(reached[q].hi, blocks.reached[q].hi) << "bin " << q;
  }
}

// The MLS scatter two particles at a time (one per half of a 16-lane vector; the default in single
// precision) gives the one-at-a-time node sums to round-off (the node sum is the two halves' sums
// added), the same bits for any thread count, and the same node boxes.
TEST(P2gMlsLanes, PairsOfParticlesGiveTheSameSums) {
  auto p = particles_in_cells(geometry(), false);
  random_affine(p, 13);
  auto run = [&]<bool Pairs>(int threads, grid::ParticleBlocks<3>& blocks) {
    grid::Grid<3> g(geometry());
    grid::bin_particles(g.geometry, p.position, blocks, 0, static_cast<std::size_t>(-1), shape::BSpline2::base_shift);
    grid::activate_blocks(blocks, g, {});
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    transfer::mls_lanes::p2g<transfer::Deposit::all, Pairs>(p, blocks, g);
    omp_set_num_threads(saved);
    return g;
  };
  grid::ParticleBlocks<3> b1, b2, b3;
  const auto one = run.template operator()<false>(1, b1);
  const auto pairs = run.template operator()<true>(1, b2);
  const auto pairs2 = run.template operator()<true>(2, b3);
  const auto [m_max, mv_max, f_max, fe_max] = scales(one);
  ASSERT_GT(f_max, 0);
  ASSERT_EQ(pairs.size(), one.size());
  const Real tol = 64 * std::numeric_limits<Real>::epsilon();
  std::size_t differ = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(one.size()); ++k) {
    EXPECT_NEAR(pairs.mass[k], one.mass[k], tol * m_max) << "node " << k;
    EXPECT_EQ(pairs.mass[k], pairs2.mass[k]);
    differ += pairs.mass[k] != one.mass[k];
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(pairs.momentum[k][r], one.momentum[k][r], tol * mv_max) << "node " << k;
      EXPECT_NEAR(pairs.force[k][r], one.force[k][r], tol * f_max) << "node " << k;
      EXPECT_EQ(pairs.momentum[k][r], pairs2.momentum[k][r]);
      EXPECT_EQ(pairs.force[k][r], pairs2.force[k][r]);
    }
  }
  EXPECT_GT(differ, 0u);  // the pairs did run: the two halves' sums are added in another order
  for (std::size_t q = 0; q < b1.reached.size(); ++q) {
    EXPECT_EQ(b1.reached[q].lo, b2.reached[q].lo) << "bin " << q;
    EXPECT_EQ(b1.reached[q].hi, b2.reached[q].hi) << "bin " << q;
  }
}
