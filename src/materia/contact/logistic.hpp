// Logistic-regression contact normals and separations (Nairn, Hammerquist & Smith, CMAME 2020):
// at every node where two or more fields meet, the particles whose stencils reach the node are
// labelled by field (-1 for the field being corrected, +1 for the others, or for the rigid body it
// touches), and the plane that best separates the two labelled clouds is fitted by logistic
// regression. Its normal is the contact normal; the separation of the two clouds along it, with
// each particle's deformed extent, is the gap that decides contact.
//
// The fit minimises S = 1/2 sum_p (c_p - f(z_p))^2 + 1/2 sum_a lambda beta_a^2 with
// z_p = beta_n . y_p + beta_0, f(z) = 2 / (1 + exp(-z)) - 1 = tanh(z / 2), y_p = (x_p - x_i) / h,
// lambda = 1e-7 on the normal components (1e-7 h^2 in metres) and none on the offset, by
// Gauss-Newton from a ridge linear regression (times 2, since f'(0) = 1/2), at most 15 iterations,
// until 1 - n_k . n_(k-1) <= 1e-5 (the values of Nairn's own implementation in NairnMPM).
// Separation along n: d_a = max_a (y . n + R), d_b = min_b (y . n - R), gap = h (d_b - d_a), with
// R = l |F^T n| / h the support of the particle's deformed domain (the circle or sphere of radius
// l = V0^(1/D) / 2, carried by F) along n.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "materia/contact/contact_law.hpp"
#include "materia/contact/shared_blocks.hpp"
#include "materia/grid/velocity_field.hpp"
#include "materia/parallel/exec.hpp"
#include "materia/particles/particle_set.hpp"
#include "materia/transfer/p2g.hpp"

namespace materia::contact {

/// The fit of one field at one contact node.
template <int D>
struct LogisticFit {
  Vec<D> normal{};  ///< unit, out of the field (towards the other cloud); zero if the fit failed
  Real gap = 0;     ///< m, separation of the field's particles from the other cloud along normal
  bool valid = false;
};

/// The fits of one step: per contact node (a node of a shared block where two or more fields have
/// mass), per field.
template <int D>
struct LogisticFits {
  std::vector<std::int32_t> node_id;  ///< shared block q, local node l -> contact node id, or -1
  std::vector<LogisticFit<D>> fit;    ///< [id * fields + k]
  std::size_t fields = 0;

  const LogisticFit<D>* find(std::size_t q, int l, std::size_t k) const {
    const std::size_t at = q * static_cast<std::size_t>(grid::Grid<D>::nodes_per_block) + static_cast<std::size_t>(l);
    if (at >= node_id.size() || node_id[at] < 0) return nullptr;
    const LogisticFit<D>& f = fit[static_cast<std::size_t>(node_id[at]) * fields + k];
    return f.valid ? &f : nullptr;
  }
};

/// Solve the N x N system A x = b in place (Gaussian elimination, partial pivoting). False if A is
/// singular.
template <int N>
bool solve_small(Real (&A)[N][N], Real (&b)[N]) {
  for (int c = 0; c < N; ++c) {
    int pivot = c;
    for (int r = c + 1; r < N; ++r)
      if (std::abs(A[r][c]) > std::abs(A[pivot][c])) pivot = r;
    if (!(std::abs(A[pivot][c]) > 0)) return false;
    if (pivot != c) {
      for (int k = 0; k < N; ++k) std::swap(A[c][k], A[pivot][k]);
      std::swap(b[c], b[pivot]);
    }
    for (int r = c + 1; r < N; ++r) {
      const Real f = A[r][c] / A[c][c];
      for (int k = c; k < N; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int c = N - 1; c >= 0; --c) {
    for (int k = c + 1; k < N; ++k) b[c] -= A[c][k] * b[k];
    b[c] /= A[c][c];
  }
  return true;
}

/// Logistic-regression normal of labelled points y (node-relative, in cells) with labels c = -1 or
/// +1: the unit normal pointing from the -1 cloud to the +1 cloud. False if no fit exists.
template <int D>
bool logistic_normal(const std::vector<Vec<D>>& y, const std::vector<Real>& c, Vec<D>& normal) {
  constexpr int N = D + 1;
  constexpr Real lambda = Real(1e-7), lambda_linear_offset = Real(0.1);
  auto row = [&](std::size_t p, Real(&x)[N]) {
    for (int a = 0; a < D; ++a) x[a] = y[p][a];
    x[D] = 1;
  };
  auto unit = [](const Real(&beta)[N], Vec<D>& n) {
    Real len = 0;
    for (int a = 0; a < D; ++a) len += beta[a] * beta[a];
    len = std::sqrt(len);
    if (!(len > 0) || !std::isfinite(len)) return false;
    for (int a = 0; a < D; ++a) n[a] = beta[a] / len;
    return true;
  };
  // Start: ridge linear regression of c on (y, 1), times 2 (f'(0) = 1/2).
  Real A[N][N]{}, beta[N]{};
  for (int a = 0; a < D; ++a) A[a][a] = lambda;
  A[D][D] = lambda_linear_offset;
  for (std::size_t p = 0; p < y.size(); ++p) {
    Real x[N];
    row(p, x);
    for (int r = 0; r < N; ++r) {
      beta[r] += x[r] * c[p];
      for (int k = 0; k < N; ++k) A[r][k] += x[r] * x[k];
    }
  }
  if (!solve_small<N>(A, beta)) return false;
  for (Real& b : beta) b *= 2;
  Vec<D> n;
  if (!unit(beta, n)) return false;
  const Vec<D> linear = n;
  // Gauss-Newton on S.
  for (int it = 0; it < 15; ++it) {
    Real H[N][N]{}, g[N]{};
    for (int a = 0; a < D; ++a) {
      H[a][a] = lambda;
      g[a] = -lambda * beta[a];
    }
    for (std::size_t p = 0; p < y.size(); ++p) {
      Real x[N];
      row(p, x);
      Real z = 0;
      for (int k = 0; k < N; ++k) z += beta[k] * x[k];
      const Real f = std::tanh(z / 2);
      const Real phi = Real(0.5) * (1 - f * f);  // f'(z)
      for (int r = 0; r < N; ++r) {
        g[r] += phi * x[r] * (c[p] - f);
        for (int k = 0; k < N; ++k) H[r][k] += phi * phi * x[r] * x[k];
      }
    }
    if (!solve_small<N>(H, g)) break;
    for (int k = 0; k < N; ++k) beta[k] += g[k];
    Vec<D> next;
    if (!unit(beta, next)) {
      n = linear;  // diverged: keep the linear-regression normal
      break;
    }
    const Real change = 1 - dot(next, n);
    n = next;
    if (change <= Real(1e-5)) break;
  }
  normal = n;
  return true;
}

/// Fit every contact node of `fields` (positions, F and V0 of `p` at the start of the step): the
/// clouds are the particles whose stencils (shape S) reach the node.
template <int D, class S>
void fit_logistic(const particles::ParticleSet<D>& p, const std::vector<grid::VelocityField<D>>& fields,
                  LogisticFits<D>& out) {
  constexpr int npb = grid::Grid<D>::nodes_per_block;
  const std::size_t nf = fields.size();
  const auto& g0 = fields.front().grid;
  const Real h = g0.geometry.cell_size;
  // Contact nodes: nodes of blocks two or more fields store where two or more fields have mass.
  if (nf > 64) throw RunError("contact supports at most 64 velocity fields");
  const SharedBlocks<D> shared = shared_blocks(fields);
  const std::vector<grid::BlockKey>& keys = shared.keys;
  const std::vector<std::int32_t>& slots = shared.slots;
  out.fields = nf;
  out.node_id.assign(keys.size() * npb, -1);
  grid::BlockTable q_of_key;  // shared block key -> its index q
  q_of_key.assign(keys);
  std::int32_t nodes = 0;
  for (std::size_t q = 0; q < keys.size(); ++q) {
    for (int l = 0; l < npb; ++l) {
      int present = 0;
      for (std::size_t k = 0; k < nf; ++k) {
        const std::int32_t s = slots[q * nf + k];
        if (s != grid::Grid<D>::no_slot && fields[k].grid.mass[static_cast<std::size_t>(s) * npb + l] > 0) ++present;
      }
      if (present >= 2) out.node_id[q * npb + static_cast<std::size_t>(l)] = nodes++;
    }
  }
  // The cloud of each contact node, in field and particle order (deterministic).
  std::vector<std::vector<std::uint32_t>> cloud(static_cast<std::size_t>(nodes));
  constexpr int B = grid::Grid<D>::block_nodes;
  for (std::size_t k = 0; k < nf; ++k) {
    const auto& f = fields[k];
    for (std::size_t i = f.begin; i < f.end; ++i) {
      shape::StencilOf<D, S> st;
      if (!transfer::particle_stencil<D, S>(p, i, f.grid.geometry, st)) continue;  // reported by P2G
      for (int n = 0; n < shape::StencilOf<D, S>::size; ++n) {
        const auto o = shape::StencilOf<D, S>::offset(n);
        std::array<int, D> c{};
        int l = 0;
        for (int a = 0; a < D; ++a) {
          const int gi = st.base[static_cast<std::size_t>(a)] + o[static_cast<std::size_t>(a)] + grid::ghost_layers;
          c[static_cast<std::size_t>(a)] = gi / B;
          l = l * B + gi % B;
        }
        const std::int32_t q = q_of_key.find(g0.block_key(c));
        if (q < 0) continue;
        const std::int32_t id = out.node_id[static_cast<std::size_t>(q) * npb + static_cast<std::size_t>(l)];
        if (id >= 0) cloud[static_cast<std::size_t>(id)].push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  // The field of a particle (fields hold contiguous ranges).
  auto field_of = [&](std::size_t i) {
    for (std::size_t k = 0; k < nf; ++k)
      if (i >= fields[k].begin && i < fields[k].end) return static_cast<int>(k);
    return -1;
  };
  out.fit.assign(static_cast<std::size_t>(nodes) * nf, LogisticFit<D>{});
  const auto nn = static_cast<std::ptrdiff_t>(nodes);
  // Node positions: from the shared block key and the local index.
  std::vector<Vec<D>> node_x(static_cast<std::size_t>(nodes));
  for (std::size_t q = 0; q < keys.size(); ++q) {
    const auto c = g0.block_coord(keys[q]);
    for (int l = 0; l < npb; ++l) {
      const std::int32_t id = out.node_id[q * npb + static_cast<std::size_t>(l)];
      if (id < 0) continue;
      std::array<int, D> ijk{};
      int rem = l;
      for (int a = D - 1; a >= 0; --a) {
        ijk[static_cast<std::size_t>(a)] = c[static_cast<std::size_t>(a)] * B + rem % B - grid::ghost_layers;
        rem /= B;
      }
      node_x[static_cast<std::size_t>(id)] = g0.geometry.node_position(ijk);
    }
  }
  parallel::for_each_balanced(nn, 8, [&](std::ptrdiff_t id) {
    const auto& members = cloud[static_cast<std::size_t>(id)];
    std::vector<int> of(members.size());
    bool field_seen[64] = {};
    int rigid = -1;
    for (std::size_t m = 0; m < members.size(); ++m) {
      of[m] = field_of(members[m]);
      field_seen[of[m]] = true;
      if (rigid < 0 && fields[static_cast<std::size_t>(of[m])].is_rigid()) rigid = of[m];
    }
    std::vector<Vec<D>> y;
    std::vector<Real> label;
    std::vector<std::uint32_t> used;
    for (std::size_t k = 0; k < nf; ++k) {
      if (!field_seen[k] || fields[k].is_rigid()) continue;
      // Field k (-1) against the rigid body it touches, else against every other field (+1).
      y.clear();
      label.clear();
      used.clear();
      bool both = false;
      for (std::size_t m = 0; m < members.size(); ++m) {
        const int fm = of[m];
        Real c;
        if (fm == static_cast<int>(k))
          c = -1;
        else if (rigid < 0 || fm == rigid)
          c = 1, both = true;
        else
          continue;
        const std::size_t i = members[m];
        y.push_back((Real(1) / h) * (p.position[i] - node_x[static_cast<std::size_t>(id)]));
        label.push_back(c);
        used.push_back(static_cast<std::uint32_t>(i));
      }
      if (!both) continue;
      LogisticFit<D>& fit = out.fit[static_cast<std::size_t>(id) * nf + k];
      if (!logistic_normal<D>(y, label, fit.normal)) continue;
      Real d_a = -std::numeric_limits<Real>::infinity(), d_b = std::numeric_limits<Real>::infinity();
      for (std::size_t m = 0; m < used.size(); ++m) {
        const std::size_t i = used[m];
        const Vec<D> ftn = transpose(p.deformation[i]) * fit.normal;
        const Real l = Real(0.5) * std::pow(p.volume0[i], Real(1) / D);
        const Real r = l * norm(ftn) / h;
        const Real s = dot(y[m], fit.normal);
        if (label[m] < 0)
          d_a = std::max(d_a, s + r);
        else
          d_b = std::min(d_b, s - r);
      }
      fit.gap = h * (d_b - d_a);
      fit.valid = std::isfinite(fit.gap);
    }
  });
}

}  // namespace materia::contact
