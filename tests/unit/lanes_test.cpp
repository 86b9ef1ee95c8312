// The stress update in lanes (materials/update_stress.hpp, update_lanes) of each model that takes
// it (neo-Hookean, linear elastic, Tait fluid): its two ways in (eight consecutive particles in
// place, any others gathered) bit for bit, and against the scalar update_point;
// the 8 x 8 transposes it rests on (core/simd.hpp); and the particle checks eight at a time
// (solver/checks.hpp) against the particle-by-particle verdict.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "materia/core/simd.hpp"
#include "materia/materials/update_stress.hpp"
#include "materia/solver/checks.hpp"

namespace {

using materia::Lanes8;
using materia::Mat;
using materia::Real;
namespace mm = materia::materials;

/// A random particle set of n 3D particles: F near I (stretch and shear up to 0.3), L up to 50 1/s.
materia::particles::ParticleSet<3> random_particles(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> u(-1, 1);
  materia::particles::ParticleSet<3> p;
  p.keep_domain = false;
  p.keep_velocity_gradient = false;
  for (std::size_t i = 0; i < n; ++i) {
    p.add(static_cast<materia::Index>(i), 0, 0, 1.0, 1e-6 * (1 + 0.1 * u(rng)), {}, {}, Mat<3>{});
    for (auto& f : p.deformation[i].c) f += Real(0.3) * u(rng);
    for (auto& c : p.affine[i].c) c = 50 * u(rng);
  }
  return p;
}

TEST(Lanes8, LoadAndStoreAreTransposes) {
  Mat<3> m[8], back[8];
  for (int l = 0; l < 8; ++l)
    for (int e = 0; e < 9; ++e) m[l].c[static_cast<std::size_t>(e)] = Real(10 * l + e);
  Lanes8 v[9];
  materia::load_lanes8(m, v);
  for (int e = 0; e < 9; ++e)
    for (int l = 0; l < 8; ++l) EXPECT_EQ(v[e][l], Real(10 * l + e)) << "entry " << e << " lane " << l;
  materia::store_lanes8(v, back);
  for (int l = 0; l < 8; ++l) EXPECT_EQ(back[l].c, m[l].c) << "particle " << l;
}

/// The models that take the lane update in 3D (and not in 2D, where they take the scalar one).
static_assert(mm::takes_lane_update<mm::NeoHookean, 3> && mm::takes_lane_update<mm::LinearElastic, 3> &&
              mm::takes_lane_update<mm::TaitFluid, 3>);
static_assert(!mm::takes_lane_update<mm::LinearElastic, 2> && !mm::takes_lane_update<mm::TaitFluid, 2>);

/// One material of each model that takes the lane update: a rubber (neo-Hookean), a soft solid
/// (linear elastic, Jaumann rate) and a viscous Tait fluid.
std::vector<mm::Material> lane_materials() {
  return {mm::Material{"rubber", mm::NeoHookean::Params{1100, 2.0e6, 0.7e6}},
          mm::Material{"solid", mm::LinearElastic::Params{1100, 2.0e6, 0.7e6}},
          mm::Material{"fluid", mm::TaitFluid::Params{1000, 2.0e6, 7, 0.5}}};
}

/// random_particles with F closer to I (entries within 0.15 of it, so that J > 0) and a state to
/// start from: a symmetric stress up to 1e5 Pa, stored and dissipated energies (read by the rate
/// model and the fluid).
materia::particles::ParticleSet<3> random_states(std::size_t n, unsigned seed) {
  auto p = random_particles(n, seed);
  std::mt19937 rng(seed + 1000);
  std::uniform_real_distribution<Real> u(-1, 1);
  for (std::size_t i = 0; i < n; ++i) {
    p.deformation[i] = Mat<3>::identity();
    for (auto& f : p.deformation[i].c) f += Real(0.15) * u(rng);
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c) p.stress[i](r, c) = p.stress[i](c, r) = Real(1e5) * u(rng);
    p.strain_energy[i] = Real(0.1) * (1 + u(rng));
    p.dissipated_energy[i] = Real(0.01) * (1 + u(rng));
  }
  return p;
}

/// update_stress_of over an index list that mixes runs of N consecutive particles (in place) with
/// out-of-order ones (gathered) gives bitwise the values of one particle per call (always gathered,
/// N - 1 lanes spare): N = 8 (double precision, AVX2 floats) and N = 16 (single precision with
/// AVX-512; here in double, two registers per vector).
template <int N>
void check_lanes_equal_one_by_one(const mm::Material& m) {
  const std::size_t n = 77;
  auto lanes = random_states(n, 7), single = lanes;
  std::vector<std::uint32_t> order(n);
  for (std::size_t j = 0; j < n; ++j) order[j] = static_cast<std::uint32_t>(j);
  std::swap(order[20], order[21]);  // breaks the runs around it
  std::swap(order[40], order[52]);
  const Real dt = 1e-4;
  mm::update_stress_of<3, std::uint32_t, N>(m, lanes, order.data(), n, dt);
  for (std::size_t j = 0; j < n; ++j) mm::update_stress_of<3, std::uint32_t, N>(m, single, order.data() + j, 1, dt);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(lanes.deformation[i].c, single.deformation[i].c) << m.name << ": F of particle " << i << ", N = " << N;
    EXPECT_EQ(lanes.stress[i].c, single.stress[i].c) << m.name << ": stress of particle " << i << ", N = " << N;
    EXPECT_EQ(lanes.strain_energy[i], single.strain_energy[i]) << m.name << ": energy of particle " << i;
    EXPECT_EQ(lanes.dissipated_energy[i], single.dissipated_energy[i]) << m.name << ": dissipation of particle " << i;
  }
  // The update did something: F moved and the stress is not zero.
  EXPECT_NE(lanes.stress[0](0, 1), 0);
}

TEST(Lanes8, EveryLaneModelInLanesEqualsOneByOne) {
  for (const auto& m : lane_materials()) {
    check_lanes_equal_one_by_one<8>(m);
    check_lanes_equal_one_by_one<16>(m);
  }
}

/// Sixteen lanes (join, split, load_lanes16, store_lanes16) move data only.
TEST(Lanes8, SixteenLanesAreTwoEights) {
  Mat<3> m[16], back[16];
  for (int l = 0; l < 16; ++l)
    for (int e = 0; e < 9; ++e) m[l].c[static_cast<std::size_t>(e)] = Real(10 * l + e);
  materia::Lanes16 v[9];
  materia::load_lanes16(m, v);
  for (int e = 0; e < 9; ++e)
    for (int l = 0; l < 16; ++l) EXPECT_EQ(v[e][l], Real(10 * l + e)) << "entry " << e << " lane " << l;
  materia::store_lanes16(v, back);
  for (int l = 0; l < 16; ++l) EXPECT_EQ(back[l].c, m[l].c) << "particle " << l;
}

/// The lanes (update_stress_of: 16 consecutive particles in place, 5 gathered with 3 lanes spare)
/// give F, the stress and the energies of the scalar update_point to round-off, for each model
/// that takes them; L has a spin (W sigma - sigma W matters for the Jaumann rate), and the states
/// start from a stress and energies. The fluid's tolerance allows for libmvec's cube root, exp and
/// expm1 (each within 4 ulp), amplified by gamma = 7 in J^-gamma and by the cancellation between
/// the two terms of W(J) = -(K/gamma) [(J^(1-gamma) - 1)/(1 - gamma) - (J - 1)]. The largest
/// difference is printed.
TEST(Lanes8, EveryLaneModelInLanesMatchesItsScalarUpdate) {
  const Real dt = 1e-4, eps = std::numeric_limits<Real>::epsilon();
  for (const auto& m : lane_materials())
    for (std::size_t n : {std::size_t(16), std::size_t(5)}) {
      SCOPED_TRACE(m.name + ", " + std::to_string(n) + " particles");
      const Real tol = (std::holds_alternative<mm::TaitFluid::Params>(m.params) ? 1024 : 64) * eps;
      auto p = random_states(n, 11);
      auto plain = p;
      std::vector<std::uint32_t> order(n);
      for (std::size_t j = 0; j < n; ++j) order[j] = static_cast<std::uint32_t>(j);
      mm::update_stress_of(m, p, order.data(), n, dt);
      std::visit(
          [&](const auto& params) {
            using Model = typename mm::ModelOf<std::decay_t<decltype(params)>>::type;
            if constexpr (mm::takes_lane_update<Model, 3>)
              for (std::size_t i = 0; i < n; ++i) mm::update_point<Model>(params, plain, i, plain.gradient(i), dt);
          },
          m.params);
      Real worst = 0;  // the largest relative difference, in units of eps
      auto relative = [&](Real a, Real b, Real scale) { return scale > 0 ? std::abs(a - b) / (scale * eps) : Real(0); };
      for (std::size_t i = 0; i < n; ++i) {
        Real scale = 0;
        for (Real x : plain.stress[i].c) scale = std::max(scale, std::abs(x));
        for (std::size_t e = 0; e < 9; ++e) {
          EXPECT_NEAR(p.deformation[i].c[e], plain.deformation[i].c[e], tol) << "F entry " << e << " of particle " << i;
          EXPECT_NEAR(p.stress[i].c[e], plain.stress[i].c[e], tol * scale)
              << "stress entry " << e << " of particle " << i;
          worst = std::max({worst, relative(p.deformation[i].c[e], plain.deformation[i].c[e], 1),
                            relative(p.stress[i].c[e], plain.stress[i].c[e], scale)});
        }
        const Real w = std::abs(plain.strain_energy[i]), q = std::abs(plain.dissipated_energy[i]);
        EXPECT_NEAR(p.strain_energy[i], plain.strain_energy[i], tol * w) << "energy of particle " << i;
        EXPECT_NEAR(p.dissipated_energy[i], plain.dissipated_energy[i], tol * q) << "dissipation of particle " << i;
        worst = std::max({worst, relative(p.strain_energy[i], plain.strain_energy[i], w),
                          relative(p.dissipated_energy[i], plain.dissipated_energy[i], q)});
      }
      std::printf("  %-8s %2zu particles: largest |lanes - scalar| = %.0f eps (tolerance %.0f)\n", m.name.c_str(), n,
                  worst, tol / eps);
    }
}

/// The particle checks 8 or 16 at a time (solver/checks.hpp, particles_are_valid) give the verdict
/// of the particle-by-particle test: a valid set passes; a NaN velocity, a particle outside the
/// grid, an inverted F and an infinite stress each fail, wherever the particle sits in a run; a J
/// too small for the lanes' margin but positive still passes.
TEST(Lanes8, ChecksEightAtATimeGiveTheParticleVerdict) {
  materia::grid::GridGeometry<3> geo;
  geo.origin = {0, 0, 0};
  geo.cell_size = 0.1;
  geo.cells = {10, 10, 10};
  const materia::Vec<3> upper = geo.upper();
  const std::size_t n = 37;
  auto base = random_particles(n, 3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<Real> u(0.05, 0.95);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) base.position[i][a] = u(rng), base.velocity[i][a] = u(rng) - Real(0.5);
  std::vector<std::uint32_t> order(n);
  for (std::size_t j = 0; j < n; ++j) order[j] = static_cast<std::uint32_t>(j);
  auto verdict = [&](const materia::particles::ParticleSet<3>& p) {  // 8 and 16 lanes agree
    const bool eight = materia::solver::particles_are_valid<3, 8>(p, order.data(), n, geo, upper);
    const bool sixteen = materia::solver::particles_are_valid<3, 16>(p, order.data(), n, geo, upper);
    EXPECT_EQ(eight, sixteen);
    return eight && sixteen;
  };
  auto one_by_one = [&](const materia::particles::ParticleSet<3>& p) {
    bool ok = true;
    for (std::size_t i = 0; i < n; ++i) ok &= materia::solver::particle_is_valid(p, i, geo, upper);
    return ok;
  };
  ASSERT_TRUE(one_by_one(base));
  EXPECT_TRUE(verdict(base));
  for (std::size_t bad : {std::size_t(0), std::size_t(5), std::size_t(13), std::size_t(26), std::size_t(31)}) {
    auto p = base;
    p.velocity[bad][1] = std::numeric_limits<Real>::quiet_NaN();
    EXPECT_FALSE(verdict(p)) << "NaN velocity of particle " << bad;
    p = base;
    p.position[bad][2] = upper[2] + Real(0.01);
    EXPECT_FALSE(verdict(p)) << "particle " << bad << " outside the grid";
    p = base;
    p.deformation[bad] = Mat<3>::identity();
    p.deformation[bad](0, 0) = -1;
    EXPECT_FALSE(verdict(p)) << "inverted particle " << bad;
    p = base;
    p.stress[bad](1, 2) = std::numeric_limits<Real>::infinity();
    EXPECT_FALSE(verdict(p)) << "infinite stress of particle " << bad;
    p = base;
    p.deformation[bad] = Mat<3>::identity();
    p.deformation[bad](2, 2) = Real(1e-30);  // J > 0, below the lanes' rounding margin
    EXPECT_TRUE(verdict(p)) << "tiny positive J of particle " << bad;
  }
}

}  // namespace
