// Settings of multi-velocity-field contact and the contact law at one node, for one field against
// the centre of mass (Bardenhagen et al. 2000, 2001; Nairn 2013).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>
#include "materia/core/coulomb.hpp"
#include "materia/core/names.hpp"

#include "materia/core/vec.hpp"

namespace materia::contact {

/// What gets its own velocity field.
enum class FieldsBy { single, body, material };

/// How the contact normal of a field at a node is formed (n points out of the field's body;
/// g_k = sum_p s_p grad N_i(x_p) over the field's particles points out of the body at its surface).
enum class NormalKind {
  mass_gradient,    ///< n_k = g_k / |g_k|, s_p = m_p (Bardenhagen et al. 2000)
  volume_gradient,  ///< n_k = g_k / |g_k|, s_p = V_p (insensitive to the density ratio)
  average,          ///< n_k = (g_k - sum_j!=k g_j) / |...|, volume gradients: opposite normals for a pair
  logistic,         ///< the plane that best separates the two particle clouds (Nairn et al. 2020; logistic.hpp)
};

/// How contact is detected at a node both fields share. Every method first requires the field to
/// approach, (v_k - v_ref) . n_k > 0; the others also look at the gap between the two surfaces.
enum class Detection {
  nodes,         ///< shared node and approach only (Bardenhagen et al. 2000): contact up to a cell early
  distance,      ///< and the linear-cutoff gap < 0 (Nairn 2013, "contact by displacement check")
  extrapolated,  ///< and the Hammerquist & Nairn (2018) extrapolated-edge gap < 0
  penalty,       ///< correction scaled by the penalty function of the gap (Ma, Wang & Randolph 2014)
  smoothing,     ///< correction scaled by the smoothing function of the gap (Gao et al. 2022)
  logistic,      ///< and the separation of the particle clouds along the logistic-regression normal
                 ///< (their deformed extents included) < 0 (Nairn et al. 2020)
};

/// Names ([contact] fields, normal, detection), one table per choice (core/names.hpp).
inline constexpr std::array<Named<FieldsBy>, 3> fields_choices = {{
    {FieldsBy::single, "single", "one velocity field: bodies stick where they meet"},
    {FieldsBy::body, "body", "a velocity field per body"},
    {FieldsBy::material, "material", "a velocity field per material"},
}};
inline constexpr std::array<Named<NormalKind>, 4> normal_choices = {{
    {NormalKind::mass_gradient, "mass_gradient", "mass gradient of each field (Bardenhagen et al. 2000)"},
    {NormalKind::volume_gradient, "volume_gradient", "volume gradient of each field"},
    {NormalKind::average, "average", "opposite normals from the volume gradients of the pair"},
    {NormalKind::logistic, "logistic", "logistic-regression plane between the particle clouds (Nairn et al. 2020)"},
}};
inline constexpr std::array<Named<Detection>, 6> detection_choices = {{
    {Detection::nodes, "nodes", "shared node and approach only (Bardenhagen et al. 2000)"},
    {Detection::distance, "distance", "and the linear-cutoff gap < 0 (Nairn 2013)"},
    {Detection::extrapolated, "extrapolated", "and the extrapolated-edge gap < 0 (Hammerquist & Nairn 2018)"},
    {Detection::penalty, "penalty", "correction scaled by the penalty function of the gap (Ma et al. 2014)"},
    {Detection::smoothing, "smoothing", "correction scaled by the smoothing function of the gap (Gao et al. 2022)"},
    {Detection::logistic, "logistic",
     "and the separation along the logistic-regression normal < 0 (Nairn et al. 2020)"},
}};

/// Friction coefficient meaning stick (no relative tangential motion while in contact).
inline constexpr Real stick = std::numeric_limits<Real>::infinity();

/// The contact method as the [contact] table chooses it: the scene reads it (scene::Contact adds
/// the friction by body pair) and the run keeps it (ContactSettings adds the friction by field pair).
struct ContactMethod {
  FieldsBy fields = FieldsBy::single;
  NormalKind normal = NormalKind::average;
  Detection detection = Detection::nodes;
  /// Linear cutoff of distance-based detection, in cells: the gap is
  /// (x_o - x_k) . n - surface_offset h (Nairn recommends 0.8 for 2 particles per cell).
  Real surface_offset = 0.8;
  /// Also in contact while the normal traction n . sigma n of the field at the node is compressive
  /// (Bardenhagen et al. 2001), not only while it approaches.
  bool compression = false;
  /// Exponent gamma of the Ma et al. penalty function.
  Real penalty_exponent = 2;
  /// alpha and beta of the Gao et al. smoothing function.
  Real smoothing_alpha = 1, smoothing_beta = 2;
};

/// Contact settings of a run (fields indexed as Simulation::fields).
struct ContactSettings : ContactMethod {
  /// Coulomb coefficient mu of each pair of fields, row-major fields x fields (stick = infinity).
  std::vector<Real> friction;
  std::size_t field_count = 1;

  Real mu(std::size_t a, std::size_t b) const { return friction[a * field_count + b]; }
  bool multi_field() const { return fields != FieldsBy::single; }
  /// Whether the step fits logistic-regression planes at the contact nodes.
  bool logistic() const { return normal == NormalKind::logistic || detection == Detection::logistic; }
};

/// The velocity correction dv (m/s) of a field with velocity v against the reference velocity v_ref
/// (the centre-of-mass velocity, or a rigid body's), outward unit normal n and Coulomb coefficient
/// mu. In contact when the field approaches, (v - v_ref).n > 0 (Bardenhagen et al. 2000, eq. 26-28),
/// or when the surface is in compression (Bardenhagen et al. 2001), which keeps a resting contact
/// closed against the velocity noise of the grid:
///   dv = (v - v_ref) . n n + mu |(v - v_ref) . n| t,   t the unit tangential relative velocity,
/// and the whole relative velocity (stick) when |(v - v_ref)_t| <= mu |(v - v_ref) . n|.
template <int D>
Vec<D> coulomb_correction(const Vec<D>& v, const Vec<D>& v_ref, const Vec<D>& n, Real mu, bool compressed = false) {
  const Vec<D> dv = v - v_ref;
  const Real dn = dot(dv, n);
  if (!(dn > 0) && !compressed) return Vec<D>{};
  const Real an = std::abs(dn);
  const Vec<D> dt = dv - dn * n;
  const Real share = coulomb_share(norm(dt), mu == stick ? stick : mu * an);  // stick: also when an = 0
  if (share == 1) return dv;
  return dn * n + share * dt;
}

/// Signed node-to-edge distance of Hammerquist & Nairn (2018): from the extrapolated offset
/// d = (x_k - x_i) . n of a field's particles from node i, e/h = 1 - 2 (-d / 1.25h)^0.58 for d <= 0
/// and 2 (d / 1.25h)^0.58 - 1 for d > 0 (|d| / 1.25h clamped to 1; calibrated for 2 particles per
/// cell). e > 0: the field's edge lies ahead of the node along n.
inline Real extrapolated_edge(Real d, Real h) {
  const Real s = std::min(std::abs(d) / (Real(1.25) * h), Real(1));
  const Real p = std::pow(s, Real(0.58));
  return d <= 0 ? h * (1 - 2 * p) : h * (2 * p - 1);
}

/// Gap (m) between field k's surface and the other field's along k's outward normal n, from the
/// fields' extrapolated positions x_k, x_o (sum m_p N x_p / m at the node x_node); < 0 means overlap.
template <int D>
Real surface_gap(const ContactSettings& cs, const Vec<D>& x_k, const Vec<D>& x_o, const Vec<D>& x_node, const Vec<D>& n,
                 Real h) {
  if (cs.detection == Detection::extrapolated) {
    // Edges measured along n from the node: k's edge ahead by e_k, o's edge (along -n, its own
    // outward normal) behind by e_o; the gap is what lies between them.
    const Real e_k = extrapolated_edge(dot(x_k - x_node, n), h);
    const Real e_o = extrapolated_edge(dot(x_o - x_node, -1 * n), h);
    return -(e_k + e_o);
  }
  return dot(x_o - x_k, n) - cs.surface_offset * h;
}

/// The share of the contact correction applied at gap d (m): 1 or 0 for the gates, the penalty
/// function of Ma et al. (2014) f = 1 - (min(h, d) / h)^gamma, or the smoothing function of Gao et
/// al. (2022) f = (1 - alpha s^beta) / (1 + alpha s^beta), s = d / h in [0, 1]; both 1 at overlap.
inline Real detection_factor(const ContactSettings& cs, Real d, Real h) {
  switch (cs.detection) {
    case Detection::nodes: return 1;
    case Detection::distance:
    case Detection::extrapolated:
    case Detection::logistic: return d < 0 ? 1 : 0;
    case Detection::penalty:
      if (d <= 0) return 1;
      return 1 - std::pow(std::min(h, d) / h, cs.penalty_exponent);
    case Detection::smoothing: {
      if (d <= 0) return 1;
      if (d >= h) return 0;  // no contact a cell apart, whatever alpha
      const Real s = std::pow(std::min(d / h, Real(1)), cs.smoothing_beta);
      return std::max(Real(0), (1 - cs.smoothing_alpha * s) / (1 + cs.smoothing_alpha * s));
    }
  }
  return 1;
}

}  // namespace materia::contact
