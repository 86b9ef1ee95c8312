// J2 (von Mises) plasticity with linear isotropic hardening: hypoelastic deviatoric stress with an
// objective rate (Jaumann or Green-Naghdi) and the radial return.
#pragma once
#include <array>
#include <cmath>
#include <string>

#include "materia/materials/kinematics.hpp"
#include "materia/materials/model.hpp"

namespace materia::materials::strength {

/// Deviatoric stress s of a J2 solid (Simo & Hughes 1998, Box 3.2, radial return):
///   trial  s_tr = s_n* + 2 G dt dev(D),   q_tr = sqrt(3/2) |s_tr|,
///   yield  sigma_Y = sigma_y + H eps_p  (eps_p: equivalent plastic strain),
///   if q_tr > sigma_Y:  d eps_p = (q_tr - sigma_Y) / (3 G + H),  s = s_tr (1 - 3 G d eps_p / q_tr);
///   plastic work per current volume  dw_p = (sigma_Y + H d eps_p) d eps_p = q_{n+1} d eps_p.
/// s_n* carries s_n to the end of the step objectively:
///   jaumann:      s_n* = Q s_n Q^T, Q = (I - dt W/2)^-1 (I + dt W/2) (Hughes & Winget 1980), W = skew(L);
///   green_naghdi: the state holds the unrotated s^ = R^T s R, R from F = R U at the end of the
///                 step; the trial is s^_n + 2 G dt R^T dev(D) R and s = R s^ R^T (Dienes 1979;
///                 Flanagan & Taylor 1987).
/// Under large simple shear the elastic Jaumann stress oscillates (sigma_xy = G sin gamma) and the
/// Green-Naghdi one grows monotonically (tests/reference/materials/).
struct J2 {
  static constexpr const char* name = "j2";
  static constexpr const char* summary =
      "von Mises plasticity, linear isotropic hardening, radial return; Jaumann or Green-Naghdi rate";
  enum class Rate { jaumann, green_naghdi };
  struct Params {
    Real shear_modulus = 0;      ///< Pa, G
    Real yield_stress = 0;       ///< Pa, initial tensile yield stress sigma_y
    Real hardening_modulus = 0;  ///< Pa, H = d sigma_Y / d eps_p
    Rate rate = Rate::jaumann;
  };
  static constexpr Param<Params> params[] = {
      {"shear_modulus", "Pa", "shear modulus G", required, positive, &Params::shear_modulus},
      {"yield_stress", "Pa", "initial yield stress sigma_y (uniaxial)", required, positive, &Params::yield_stress},
      {"hardening_modulus", "Pa", "linear isotropic hardening H", 0, non_negative, &Params::hardening_modulus},
      {"rate", "-", "objective stress rate: jaumann or green_naghdi", optional_key, any_value, nullptr, "jaumann"},
  };
  static Params read(const ParamSource& src) {
    Params p = read_declared<Params>(src, params);
    p.rate = read_rate(src);
    return p;
  }

  /// s in the model's frame (symmetric: xx, yy, zz, xy, yz, xz) and eps_p.
  struct State {
    std::array<Real, 6> s{};
    Real plastic_strain = 0;
  };
  static constexpr StateField state_fields[] = {
      {"j2_deviator", "Pa", "deviatoric stress (current frame for jaumann, unrotated for green_naghdi)", 6, false},
      {"plastic_strain", "-", "equivalent plastic strain eps_p = int sqrt(2/3 dp:dp) dt", 1, true},
  };

  static Mat<3> unpack(const std::array<Real, 6>& v) {
    Mat<3> m;
    m(0, 0) = v[0], m(1, 1) = v[1], m(2, 2) = v[2];
    m(0, 1) = m(1, 0) = v[3];
    m(1, 2) = m(2, 1) = v[4];
    m(0, 2) = m(2, 0) = v[5];
    return m;
  }
  static std::array<Real, 6> pack(const Mat<3>& m) { return {m(0, 0), m(1, 1), m(2, 2), m(0, 1), m(1, 2), m(0, 2)}; }

  /// The elastic trial deviator s_n* + 2 G dt dev(D) in the frame the state keeps (the current one
  /// for jaumann, the unrotated one for green_naghdi, with R the rotation of F = R U).
  static Mat<3> trial_deviator(Rate rate, Real G, const Mat<3>& F, const Mat<3>& L, Real dt, const Mat<3>& s_n,
                               Mat<3>& R) {
    const Mat<3> d = deviator(sym(L));
    if (rate == Rate::jaumann) {
      const Mat<3> hw = (Real(0.5) * dt) * skew(L);
      const Mat<3> Q = inverse(Mat<3>::identity() - hw) * (Mat<3>::identity() + hw);
      return Q * s_n * transpose(Q) + (2 * G * dt) * d;
    }
    R = polar_rotation(F);
    return s_n + (2 * G * dt) * (transpose(R) * d * R);
  }
  /// The options shared with the other hypoelastic strength models (rate).
  static Rate read_rate(const ParamSource& src) {
    return src.choice("rate", {"jaumann", "green_naghdi"}, "jaumann") == "jaumann" ? Rate::jaumann : Rate::green_naghdi;
  }

  /// The deviatoric stress at the end of the step (Pa, current frame) from F (end of step) and L,
  /// the state advanced; plastic_work gets the plastic work per current volume (J/m^3).
  static Mat<3> deviatoric_stress(const Params& p, const Mat<3>& F, const Mat<3>& L, Real dt, State& st,
                                  Real& plastic_work) {
    Mat<3> R;
    const Mat<3> trial = trial_deviator(p.rate, p.shear_modulus, F, L, dt, unpack(st.s), R);
    const Real q_tr = std::sqrt(Real(1.5) * ddot(trial, trial));
    const Real yield = p.yield_stress + p.hardening_modulus * st.plastic_strain;
    Mat<3> s = trial;
    plastic_work = 0;
    if (q_tr > yield) {
      const Real dep = (q_tr - yield) / (3 * p.shear_modulus + p.hardening_modulus);
      s = (1 - 3 * p.shear_modulus * dep / q_tr) * trial;
      st.plastic_strain += dep;
      plastic_work = (yield + p.hardening_modulus * dep) * dep;
    }
    st.s = pack(s);
    return p.rate == Rate::jaumann ? s : R * s * transpose(R);
  }

  /// Elastic energy of the deviator per current volume, s : s / (4 G) (J/m^3).
  static Real stored_energy_density(const Params& p, const Mat<3>& s) { return ddot(s, s) / (4 * p.shear_modulus); }
  static Real shear_modulus(const Params& p) { return p.shear_modulus; }
};

}  // namespace materia::materials::strength
