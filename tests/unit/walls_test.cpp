// Grid-face conditions (boundary/walls.hpp) on small grids: slip zeroes the normal component on the
// face nodes and reflects the ghost nodes (normal odd, tangential even), fixed zeroes everything
// on the face (ghosts odd), a prescribed velocity is imposed, open changes nothing.
#include <gtest/gtest.h>

#include "materia/boundary/walls.hpp"
#include "materia/shape/stencil.hpp"
#include "materia/solver/grid_update.hpp"

namespace {

using materia::Index;
using materia::Real;
using materia::Vec;
namespace bc = materia::boundary;
namespace grid = materia::grid;

/// A grid with every block stored (fields indexed by Grid::node_index).
template <int D>
grid::Grid<D> small_grid() {
  grid::GridGeometry<D> geo;
  geo.cell_size = 0.5;
  for (int a = 0; a < D; ++a) {
    geo.origin[a] = -1.0 + a;
    geo.cells[static_cast<std::size_t>(a)] = 4 + a;
  }
  grid::Grid<D> g(geo);
  g.activate_all();
  return g;
}

/// A velocity field with distinct non-zero values on every node and component.
template <int D>
std::vector<Vec<D>> field(const grid::Grid<D>& g) {
  std::vector<Vec<D>> v(static_cast<std::size_t>(g.size()));
  for (Index k = 0; k < g.size(); ++k)
    for (int a = 0; a < D; ++a) v[static_cast<std::size_t>(k)][a] = 1.0 + 0.37 * static_cast<Real>(k) + 10.0 * a;
  return v;
}

template <int D>
bc::Walls<D> all_open() {
  bc::Walls<D> w;
  for (auto& f : w) f.kind = bc::WallKind::open;
  return w;
}

template <int D>
void check_open() {
  const auto g = small_grid<D>();
  const auto v0 = field(g);
  auto v = v0;
  bc::apply_walls(all_open<D>(), g, v);
  for (std::size_t k = 0; k < v.size(); ++k)
    for (int a = 0; a < D; ++a) ASSERT_EQ(v[k][a], v0[k][a]);
}

TEST(Walls, OpenChangesNothing) {
  check_open<1>();
  check_open<2>();
  check_open<3>();
}

/// Apply one condition on face f (others open) and check the face and ghost layers against the
/// rule; the interior must be untouched.
template <int D>
void check_face(int f, bc::WallKind kind, const Vec<D>& wall_velocity = {}) {
  const auto g = small_grid<D>();
  const auto v0 = field(g);
  auto v = v0;
  auto walls = all_open<D>();
  walls[static_cast<std::size_t>(f)].kind = kind;
  walls[static_cast<std::size_t>(f)].velocity = wall_velocity;
  bc::apply_walls(walls, g, v);
  const int a = f / 2;
  const bool low = f % 2 == 0;
  const int face = low ? 0 : g.geometry.cells[static_cast<std::size_t>(a)];
  const int out = low ? -1 : 1;
  int face_nodes = 0, ghost_nodes = 0;
  for (Index k = 0; k < g.size(); ++k) {
    auto ijk = g.node_ijk(k);
    if (!g.in_grid(ijk)) continue;  // block padding
    const int depth = (ijk[static_cast<std::size_t>(a)] - face) * out;
    const Vec<D>& vk = v[static_cast<std::size_t>(k)];
    if (depth < 0) {  // interior side: untouched
      for (int b = 0; b < D; ++b) ASSERT_EQ(vk[b], v0[static_cast<std::size_t>(k)][b]);
      continue;
    }
    if (depth == 0) {
      ++face_nodes;
      for (int b = 0; b < D; ++b) {
        if (b == a || kind != bc::WallKind::slip)
          ASSERT_EQ(vk[b], wall_velocity[b]) << "face node, component " << b;
        else
          ASSERT_EQ(vk[b], v0[static_cast<std::size_t>(k)][b]) << "slip keeps the tangential velocity";
      }
      continue;
    }
    ++ghost_nodes;
    ijk[static_cast<std::size_t>(a)] = face - depth * out;  // the mirror node inside
    const Vec<D>& vm = v[static_cast<std::size_t>(g.node_index(ijk))];
    for (int b = 0; b < D; ++b) {
      if (b == a || kind != bc::WallKind::slip)
        ASSERT_NEAR(vk[b], 2 * wall_velocity[b] - vm[b], 1e-12) << "ghost depth " << depth << ": odd component " << b;
      else
        ASSERT_EQ(vk[b], vm[b]) << "ghost depth " << depth << ": even tangential component " << b;
    }
  }
  Index layer = 1;
  for (int b = 0; b < D; ++b)
    if (b != a) layer *= g.geometry.nodes(b);
  EXPECT_EQ(face_nodes, layer);
  EXPECT_EQ(ghost_nodes, grid::ghost_layers * layer);
}

TEST(Walls, SlipZeroesNormalAndReflectsGhosts) {
  for (int f = 0; f < 2; ++f) check_face<1>(f, bc::WallKind::slip);
  for (int f = 0; f < 4; ++f) check_face<2>(f, bc::WallKind::slip);
  for (int f = 0; f < 6; ++f) check_face<3>(f, bc::WallKind::slip);
}

TEST(Walls, FixedZeroesAllComponents) {
  for (int f = 0; f < 2; ++f) check_face<1>(f, bc::WallKind::fixed);
  for (int f = 0; f < 4; ++f) check_face<2>(f, bc::WallKind::fixed);
  for (int f = 0; f < 6; ++f) check_face<3>(f, bc::WallKind::fixed);
}

TEST(Walls, PrescribedVelocityIsImposed) {
  Vec<2> u;
  u[0] = 0.25;
  u[1] = -1.5;
  for (int f = 0; f < 4; ++f) check_face<2>(f, bc::WallKind::velocity, u);
  Vec<3> w;
  w[0] = 1.0;
  w[1] = 2.0;
  w[2] = -3.0;
  for (int f = 0; f < 6; ++f) check_face<3>(f, bc::WallKind::velocity, w);
}

TEST(Walls, ExplicitSmallCase2D) {
  // By hand on a 2 x 2 cell grid with slip at x_min: node (0, j) loses v_x, node (-1, j) mirrors (1, j).
  grid::GridGeometry<2> geo;
  geo.cell_size = 1;
  geo.cells = {2, 2};
  grid::Grid<2> g(geo);
  g.activate_all();
  std::vector<Vec<2>> v(static_cast<std::size_t>(g.size()));
  auto at = [&](int i, int j) -> Vec<2>& { return v[static_cast<std::size_t>(g.node_index({i, j}))]; };
  for (int i = -2; i <= 4; ++i)
    for (int j = -2; j <= 4; ++j) {
      at(i, j)[0] = 3.0 + i;
      at(i, j)[1] = 5.0 + j;
    }
  auto walls = all_open<2>();
  walls[0].kind = bc::WallKind::slip;
  bc::apply_walls(walls, g, v);
  EXPECT_EQ(at(0, 1)[0], 0.0);
  EXPECT_EQ(at(0, 1)[1], 6.0);
  EXPECT_EQ(at(-1, 1)[0], -4.0);  // -(3 + 1)
  EXPECT_EQ(at(-1, 1)[1], 6.0);
  EXPECT_EQ(at(-2, 3)[0], -5.0);  // -(3 + 2)
  EXPECT_EQ(at(-2, 3)[1], 8.0);
  EXPECT_EQ(at(1, 1)[0], 4.0);  // interior untouched
}

TEST(Walls, AllFacesSlipLeavesNoNormalVelocityOnAnyFace) {
  const auto g = small_grid<3>();
  auto v = field(g);
  bc::Walls<3> walls;  // default: slip everywhere
  bc::apply_walls(walls, g, v);
  for (Index k = 0; k < g.size(); ++k) {
    const auto ijk = g.node_ijk(k);
    if (!g.in_grid(ijk)) continue;  // block padding
    for (int a = 0; a < 3; ++a) {
      const int i = ijk[static_cast<std::size_t>(a)];
      if (i == 0 || i == g.geometry.cells[static_cast<std::size_t>(a)]) {
        EXPECT_EQ(v[static_cast<std::size_t>(k)][a], 0.0);
      }
    }
  }
}

// ---- folding the ghost layers onto their mirror nodes (image particles) -------------------------

namespace fold {

using materia::Mat;

/// Check fold_ghost_mass_momentum with one non-open face f against its rule, node by node.
template <int D>
void check_fold(int f, bc::WallKind kind, const Vec<D>& wall_velocity, const Vec<D>& gravity) {
  const auto g = small_grid<D>();
  const auto p0 = field(g);
  std::vector<Real> m0(p0.size());
  for (std::size_t k = 0; k < m0.size(); ++k) m0[k] = 0.5 + 0.01 * static_cast<Real>(k % 17);
  std::vector<Vec<D>> ext0(p0.size());
  for (std::size_t k = 0; k < ext0.size(); ++k) ext0[k] = m0[k] * gravity;
  auto mass = m0;
  auto momentum = p0;
  auto ext = ext0;
  auto walls = all_open<D>();
  walls[static_cast<std::size_t>(f)].kind = kind;
  walls[static_cast<std::size_t>(f)].velocity = wall_velocity;
  bc::fold_ghost_mass_momentum(walls, g, mass, momentum, &ext, gravity);
  const int a = f / 2;
  const int face = f % 2 == 0 ? 0 : g.geometry.cells[static_cast<std::size_t>(a)];
  const int out = f % 2 == 0 ? -1 : 1;
  Real total0 = 0, total = 0;
  for (Index k = 0; k < g.size(); ++k) {
    const auto uk = static_cast<std::size_t>(k);
    total0 += m0[uk];
    total += mass[uk];
    auto ijk = g.node_ijk(k);
    if (!g.in_grid(ijk)) continue;  // block padding
    const int depth = (ijk[static_cast<std::size_t>(a)] - face) * out;
    if (depth > 0) {  // a ghost: emptied
      ASSERT_EQ(mass[uk], 0.0);
      for (int b = 0; b < D; ++b) ASSERT_EQ(momentum[uk][b], 0.0);
      continue;
    }
    if (depth == 0 || -depth > grid::ghost_layers) {  // the face and nodes beyond the mirror range: untouched
      ASSERT_EQ(mass[uk], m0[uk]);
      for (int b = 0; b < D; ++b) ASSERT_EQ(momentum[uk][b], p0[uk][b]);
      continue;
    }
    ijk[static_cast<std::size_t>(a)] = face - depth * out;  // depth < 0: this node mirrors the ghost at -depth
    const auto ghost = static_cast<std::size_t>(g.node_index(ijk));
    ASSERT_NEAR(mass[uk], m0[uk] + m0[ghost], 1e-12);
    for (int b = 0; b < D; ++b) {
      const bool odd = b == a || kind != bc::WallKind::slip;
      // The image of the ghost's deposit: momentum reflected about the wall velocity on constrained components.
      const Real image = odd ? 2 * wall_velocity[b] * m0[ghost] - p0[ghost][b] : p0[ghost][b];
      ASSERT_NEAR(momentum[uk][b], p0[uk][b] + image, 1e-12) << "face " << f << ", component " << b;
      const Real ext_expected = ext0[uk][b] - (odd ? 2 * m0[ghost] * gravity[b] : 0.0);
      ASSERT_NEAR(ext[uk][b], ext_expected, 1e-12) << "external force, face " << f << ", component " << b;
    }
  }
  EXPECT_NEAR(total, total0, 1e-12 * total0) << "folding must conserve mass";
}

TEST(WallsFold, MassAndMomentumFoldOntoMirrorNodes) {
  Vec<2> g2, u2;
  g2[1] = -9.81;
  u2[0] = 0.3;
  u2[1] = -0.7;
  for (int f = 0; f < 4; ++f) {
    check_fold<2>(f, bc::WallKind::slip, Vec<2>{}, g2);
    check_fold<2>(f, bc::WallKind::fixed, Vec<2>{}, g2);
    check_fold<2>(f, bc::WallKind::velocity, u2, g2);
  }
  Vec<3> g3;
  g3[2] = -9.81;
  for (int f = 0; f < 6; ++f) check_fold<3>(f, bc::WallKind::slip, Vec<3>{}, g3);
  for (int f = 0; f < 2; ++f) check_fold<1>(f, bc::WallKind::slip, Vec<1>{}, Vec<1>{});
}

TEST(WallsFold, OpenFacesFoldNothing) {
  const auto g = small_grid<2>();
  std::vector<Real> mass(static_cast<std::size_t>(g.size()), 1.0);
  auto momentum = field(g);
  const auto m0 = mass;
  const auto p0 = momentum;
  bc::fold_ghost_mass_momentum(all_open<2>(), g, mass, momentum);
  EXPECT_EQ(mass, m0);
  for (std::size_t k = 0; k < p0.size(); ++k)
    for (int b = 0; b < 2; ++b) ASSERT_EQ(momentum[k][b], p0[k][b]);
}

// A particle next to a slip wall, deposited with the quadratic B-spline and folded, gives on every
// interior node the deposit of the particle plus its mirror image (velocity reflected in the normal).
TEST(WallsFold, EqualsDepositOfParticlePlusMirrorImage) {
  grid::GridGeometry<2> geo;
  geo.cell_size = 0.1;
  geo.cells = {6, 6};
  grid::Grid<2> g(geo);
  g.activate_all();
  const Real m = 2.0;
  Vec<2> x, v;
  x[0] = 0.03;  // in the first cell from x_min
  x[1] = 0.31;
  v[0] = -1.5;
  v[1] = 0.8;
  Vec<2> xi = x, vi = v;  // the image about x = 0
  xi[0] = -x[0];
  vi[0] = -v[0];
  const auto nn = static_cast<std::size_t>(g.size());
  auto deposit = [&](const Vec<2>& xp, const Vec<2>& vp, std::vector<Real>& mass, std::vector<Vec<2>>& mom) {
    materia::shape::StencilOf<2, materia::shape::BSpline2> st;
    ASSERT_TRUE((materia::shape::compute_stencil<2, materia::shape::BSpline2>(g.geometry, xp, Mat<2>{}, st)));
    for (int n = 0; n < st.size; ++n) {
      const auto k = static_cast<std::size_t>(g.node_index(st.node(n)));
      mass[k] += m * st.w[static_cast<std::size_t>(n)];
      mom[k] += (m * st.w[static_cast<std::size_t>(n)]) * vp;
    }
  };
  std::vector<Real> mass(nn, 0.0), mass_ref(nn, 0.0);
  std::vector<Vec<2>> mom(nn), mom_ref(nn);
  deposit(x, v, mass, mom);
  auto walls = all_open<2>();
  walls[0].kind = bc::WallKind::slip;
  bc::fold_ghost_mass_momentum(walls, g, mass, mom);
  deposit(x, v, mass_ref, mom_ref);
  deposit(xi, vi, mass_ref, mom_ref);
  for (std::size_t k = 0; k < nn; ++k) {
    const int i = g.node_ijk(static_cast<Index>(k))[0];
    if (i <= 0) continue;  // ghosts are emptied; the face node keeps the particle's own share
    ASSERT_NEAR(mass[k], mass_ref[k], 1e-13) << "node i = " << i;
    ASSERT_NEAR(mom[k][0], mom_ref[k][0], 1e-13);
    ASSERT_NEAR(mom[k][1], mom_ref[k][1], 1e-13);
  }
  Real total = 0;
  for (Real mk : mass) total += mk;
  EXPECT_NEAR(total, m, 1e-13);
}

TEST(WallsFold, ForcesFoldOddOnConstrainedComponents) {
  const auto g = small_grid<2>();
  const auto f0 = field(g);
  std::vector<Vec<2>> e0(f0.size());
  for (std::size_t k = 0; k < e0.size(); ++k) e0[k][1] = -0.1 * static_cast<Real>(k);
  for (bc::WallKind kind : {bc::WallKind::slip, bc::WallKind::fixed}) {
    auto force = f0;
    auto ext = e0;
    auto walls = all_open<2>();
    walls[2].kind = kind;  // y_min
    bc::fold_ghost_forces(walls, g, force, ext);
    for (Index k = 0; k < g.size(); ++k) {
      auto ijk = g.node_ijk(k);
      if (!g.in_grid(ijk)) continue;  // block padding
      const int j = ijk[1];
      const auto uk = static_cast<std::size_t>(k);
      if (j < 0) {
        ASSERT_EQ(force[uk][0], 0.0);
        ASSERT_EQ(force[uk][1], 0.0);
        ASSERT_EQ(ext[uk][1], 0.0);
      } else if (j >= 1 && j <= grid::ghost_layers) {
        ijk[1] = -j;
        const auto gk = static_cast<std::size_t>(g.node_index(ijk));
        const Real sx = kind == bc::WallKind::slip ? 1.0 : -1.0;  // tangential: even on slip
        ASSERT_NEAR(force[uk][0], f0[uk][0] + sx * f0[gk][0], 1e-12);
        ASSERT_NEAR(force[uk][1], f0[uk][1] - f0[gk][1], 1e-12);  // normal: odd
        ASSERT_NEAR(ext[uk][1], e0[uk][1] - e0[gk][1], 1e-12);
      } else {
        ASSERT_EQ(force[uk][0], f0[uk][0]);
        ASSERT_EQ(force[uk][1], f0[uk][1]);
      }
    }
  }
}

}  // namespace fold

}  // namespace

/// Every face non-open with a different kind and wall velocity (a velocity wall at t and later).
template <int D>
bc::Walls<D> mixed_walls(Real t) {
  bc::Walls<D> w;
  const bc::WallKind kinds[] = {bc::WallKind::slip, bc::WallKind::fixed, bc::WallKind::velocity};
  for (int f = 0; f < 2 * D; ++f) {
    auto& c = w[static_cast<std::size_t>(f)];
    c.kind = kinds[f % 3];
    if (c.kind == bc::WallKind::velocity)
      for (int a = 0; a < D; ++a) c.velocity[a] = 0.1 * (a + 1) + t;
  }
  return w;
}

/// The fused walls (one visit for v and v_new) give bitwise what two visits give.
template <int D>
void check_fused_walls() {
  const auto g = small_grid<D>();
  const auto w0 = mixed_walls<D>(0.0), w1 = mixed_walls<D>(0.5);
  auto v = field(g), v_new = field(g);
  for (auto& x : v_new) x = Real(-0.5) * x;
  auto v_ref = v, v_new_ref = v_new;
  bc::apply_walls(w0, g, v_ref);
  bc::apply_walls(w1, g, v_new_ref);
  bc::apply_walls(w0, w1, g, v, v_new);
  for (std::size_t k = 0; k < v.size(); ++k)
    for (int a = 0; a < D; ++a) {
      ASSERT_EQ(v[k][a], v_ref[k][a]) << "node " << k;
      ASSERT_EQ(v_new[k][a], v_new_ref[k][a]) << "node " << k;
    }
}

TEST(Walls, BothVelocitiesInOneVisitAsInTwo) {
  check_fused_walls<1>();
  check_fused_walls<2>();
  check_fused_walls<3>();
}

/// fold_ghosts gives what the two folds give: mass, momentum and force bitwise, the external force
/// to round-off (edge and corner mirrors add their terms in another order).
template <int D>
void check_fused_fold() {
  auto g = small_grid<D>();
  const auto walls = mixed_walls<D>(0.0);
  Vec<D> gravity;
  for (int a = 0; a < D; ++a) gravity[a] = -1.0 - a;
  const auto n = static_cast<std::size_t>(g.size());
  const auto base = field(g);
  for (std::size_t k = 0; k < n; ++k) {
    g.mass[k] = 1.0 + 0.01 * static_cast<Real>(k % 17);
    g.momentum[k] = base[k];
    g.force[k] = Real(0.3) * base[k];
    g.external_force[k] = Real(-0.2) * base[k];
  }
  auto mass = g.mass;
  auto mom = g.momentum, force = g.force, ext = g.external_force;
  bc::fold_ghost_mass_momentum(walls, g, mass, mom, &ext, gravity);
  bc::fold_ghost_forces(walls, g, force, ext);
  bc::fold_ghosts(walls, g, gravity);
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_EQ(g.mass[k], mass[k]) << "node " << k;
    for (int a = 0; a < D; ++a) {
      ASSERT_EQ(g.momentum[k][a], mom[k][a]) << "node " << k;
      ASSERT_EQ(g.force[k][a], force[k][a]) << "node " << k;
      ASSERT_NEAR(g.external_force[k][a], ext[k][a], 1e-12 * (1 + std::abs(ext[k][a]))) << "node " << k;
    }
  }
}

TEST(WallsFold, OneVisitFoldsAsTheTwoFolds) {
  check_fused_fold<1>();
  check_fused_fold<2>();
  check_fused_fold<3>();
}

/// The fused grid update (both velocities in one pass, then the walls on both) gives bitwise what
/// velocities, walls on v, update, walls on v_new give, with damping (which reads v).
template <int D>
void check_fused_update() {
  auto g = small_grid<D>();
  const auto w0 = mixed_walls<D>(0.0), w1 = mixed_walls<D>(0.5);
  Vec<D> gravity;
  for (int a = 0; a < D; ++a) gravity[a] = -1.0 - a;
  const auto n = static_cast<std::size_t>(g.size());
  const auto base = field(g);
  for (std::size_t k = 0; k < n; ++k) {
    g.mass[k] = k % 5 == 0 ? 0.0 : 1.0 + 0.01 * static_cast<Real>(k % 17);
    g.momentum[k] = base[k];
    g.force[k] = Real(0.3) * base[k];
    g.external_force[k] = Real(-0.2) * base[k];
  }
  const Real damping = 2.5, dt = 1e-3;
  auto ref = g;
  materia::solver::grid_velocities(ref);
  bc::apply_walls(w0, ref, ref.velocity);
  materia::solver::integrate_grid(ref, gravity, damping, dt);
  bc::apply_walls(w1, ref, ref.velocity_new);
  materia::solver::grid_velocities_and_update(g, gravity, damping, dt);
  bc::apply_walls(w0, w1, g, g.velocity, g.velocity_new);
  for (std::size_t k = 0; k < n; ++k)
    for (int a = 0; a < D; ++a) {
      ASSERT_EQ(g.velocity[k][a], ref.velocity[k][a]) << "node " << k;
      ASSERT_EQ(g.velocity_new[k][a], ref.velocity_new[k][a]) << "node " << k;
    }
}

TEST(Walls, FusedGridUpdateAsTheSeparateVerbs) {
  check_fused_update<1>();
  check_fused_update<2>();
  check_fused_update<3>();
}
