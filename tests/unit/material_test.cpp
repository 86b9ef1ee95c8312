// Conformance of every material model in every dimension it supports (STYLE.md item 17): zero
// stress at rest, objectivity under rigid rotations, and stress equal to the energy derivative.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <tuple>

#include "materia/materials/material.hpp"

namespace {

using materia::Mat;
using materia::Real;
namespace mm = materia::materials;

// ---- helpers -------------------------------------------------------------------------------

/// The output of one stress update.
template <int D>
struct Result {
  Mat<D> stress;
  Real strain_energy = 0;
  Real dissipated = 0;
};

/// Run Model::update once from (F, L, stress), reference volume V0; a model with history starts
/// from its zero State.
template <class Model, int D>
Result<D> update(const typename Model::Params& p, const Mat<D>& F, const Mat<D>& L, Real dt,
                 const Mat<D>& stress_in = {}, Real v0 = 1.0, Real energy_in = 0.0) {
  Result<D> r;
  r.stress = stress_in;
  r.strain_energy = energy_in;
  mm::PointState<D> s{F, L, v0, r.stress, r.strain_energy, r.dissipated};
  if constexpr (mm::has_state<Model>) {
    mm::State<Model> st{};
    Model::update(p, dt, s, st);
  } else {
    Model::update(p, dt, s);
  }
  return r;
}

using J2Solid = mm::Solid<mm::eos::Linear, mm::strength::J2>;
using MGSolid = mm::Solid<mm::eos::MieGruneisen, mm::strength::J2>;
using JCSolid = mm::Solid<mm::eos::Linear, mm::strength::JohnsonCook>;
using MGJCSolid = mm::Solid<mm::eos::MieGruneisen, mm::strength::JohnsonCook>;

mm::LinearElastic::Params linear_elastic() {
  return {7800.0, 1.15e11, 7.7e10};
}
mm::NeoHookean::Params neo_hookean() {
  return {1100.0, 2.0e7, 4.0e6};
}
mm::TaitFluid::Params tait(Real viscosity = 1e-3) {
  return {1000.0, 2.0e6, 7.0, viscosity};
}
mm::LinearInF::Params linear_in_f() {
  return {2700.0, 7.0e10};
}
mm::Hencky1D::Params hencky() {
  return {2700.0, 7.0e10};
}
J2Solid::Params j2_solid(mm::strength::J2::Rate rate = mm::strength::J2::Rate::jaumann) {
  J2Solid::Params p;
  p.density = 7800.0;
  p.eos.bulk_modulus = 1.6e11;
  p.strength = {8.0e10, 4.0e8, 2.0e9, rate};
  return p;
}

MGSolid::Params mg_solid() {
  MGSolid::Params p;
  p.density = 8930.0;
  p.eos = {3940.0, 1.489, 2.02, 8930.0};
  p.strength = {4.6e10, 1.2e8, 1.0e8, mm::strength::J2::Rate::jaumann};
  return p;
}

// OFHC copper (Johnson & Cook 1985): A 90 MPa, B 292 MPa, n 0.31, C 0.025, m 1.09, T_m 1356 K.
mm::strength::JohnsonCook::Params jc_copper() {
  mm::strength::JohnsonCook::Params p;
  p.shear_modulus = 4.6e10, p.a = 9.0e7, p.b = 2.92e8, p.n = 0.31, p.c = 0.025, p.m = 1.09;
  p.melt_temperature = 1356, p.initial_temperature = 298, p.specific_heat = 383, p.density = 8960;
  return p;
}
JCSolid::Params jc_solid() {
  JCSolid::Params p;
  p.density = 8960.0;
  p.eos.bulk_modulus = 1.3e11;
  p.strength = jc_copper();
  return p;
}
MGJCSolid::Params mg_jc_solid() {
  MGJCSolid::Params p;
  p.density = 8960.0;
  p.eos = {3940.0, 1.489, 2.02, 8960.0};
  p.strength = jc_copper();
  return p;
}

template <class Model>
typename Model::Params params_of();
template <>
mm::LinearElastic::Params params_of<mm::LinearElastic>() {
  return linear_elastic();
}
template <>
mm::NeoHookean::Params params_of<mm::NeoHookean>() {
  return neo_hookean();
}
template <>
mm::TaitFluid::Params params_of<mm::TaitFluid>() {
  return tait();
}
template <>
mm::LinearInF::Params params_of<mm::LinearInF>() {
  return linear_in_f();
}
template <>
mm::Hencky1D::Params params_of<mm::Hencky1D>() {
  return hencky();
}
template <>
J2Solid::Params params_of<J2Solid>() {
  return j2_solid();
}
template <>
MGSolid::Params params_of<MGSolid>() {
  return mg_solid();
}
template <>
JCSolid::Params params_of<JCSolid>() {
  return jc_solid();
}
template <>
MGJCSolid::Params params_of<MGJCSolid>() {
  return mg_jc_solid();
}

/// A stress scale of the model, for relative tolerances (Pa).
template <class Model>
Real modulus(const typename Model::Params& p) {
  if constexpr (std::is_same_v<Model, mm::LinearElastic> || std::is_same_v<Model, mm::NeoHookean>)
    return p.lambda + 2 * p.mu;
  else if constexpr (std::is_same_v<Model, mm::TaitFluid>)
    return p.bulk_modulus;
  else if constexpr (std::is_same_v<Model, J2Solid>)
    return p.eos.bulk_modulus + Real(4) / 3 * p.strength.shear_modulus;
  else if constexpr (std::is_same_v<Model, MGSolid> || std::is_same_v<Model, MGJCSolid>)
    return p.density * p.eos.sound_speed * p.eos.sound_speed + Real(4) / 3 * p.strength.shear_modulus;
  else if constexpr (std::is_same_v<Model, JCSolid>)
    return p.eos.bulk_modulus + Real(4) / 3 * p.strength.shear_modulus;
  else
    return p.youngs_modulus;
}

/// Rotation matrix: angle theta about the axis (1, 2, 3)/|.| in 3D, theta in the plane in 2D.
template <int D>
Mat<D> rotation(Real theta) {
  Mat<D> q = Mat<D>::identity();
  const Real c = std::cos(theta), s = std::sin(theta);
  if constexpr (D == 2) {
    q(0, 0) = c, q(0, 1) = -s, q(1, 0) = s, q(1, 1) = c;
  } else if constexpr (D == 3) {
    const Real n = std::sqrt(14.0), k[3] = {1 / n, 2 / n, 3 / n};
    // Rodrigues: Q = c I + s [k]x + (1 - c) k k^T
    const Real kx[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) q(i, j) = (i == j ? c : 0) + s * kx[i][j] + (1 - c) * k[i] * k[j];
  }
  return q;
}

/// A random deformation gradient near the identity with det > 0.
template <int D>
Mat<D> random_F(std::mt19937& rng, Real amplitude) {
  std::uniform_real_distribution<Real> u(-amplitude, amplitude);
  for (;;) {
    Mat<D> F = Mat<D>::identity();
    for (auto& c : F.c) c += u(rng);
    if (materia::det(F) > 0.5) return F;
  }
}

template <int D>
Real max_abs(const Mat<D>& m) {
  Real r = 0;
  for (Real c : m.c) r = std::max(r, std::abs(c));
  return r;
}

// ---- zero stress at rest, for every model and every dimension it supports ----------------------

template <class M, int Dim>
struct Case {
  using Model = M;
  static constexpr int D = Dim;
};

template <class C>
class MaterialAtRest : public ::testing::Test {};

/// Every registered model (materials/registry.hpp) in every dimension it supports: a model added
/// to the registry joins these tests, and needs a params_of<> here to compile.
template <class List>
struct CasesOf;
template <class... M>
struct CasesOf<mm::TypeList<M...>> {
  using type =
      decltype(std::tuple_cat(std::declval<std::conditional_t<mm::is_one_dimensional<M>, std::tuple<Case<M, 1>>,
                                                              std::tuple<Case<M, 1>, Case<M, 2>, Case<M, 3>>>>()...));
};
template <class Tuple>
struct TypesOf;
template <class... C>
struct TypesOf<std::tuple<C...>> {
  using type = ::testing::Types<C...>;
};
using AllModels = typename TypesOf<typename CasesOf<mm::Models>::type>::type;

class CaseName {
 public:
  template <class C>
  static std::string GetName(int) {
    if constexpr (requires { typename C::Model::Strength; })
      return std::string(C::Model::name) + "_" + C::Model::Eos::name + "_" + C::Model::Strength::name + "_" +
             std::to_string(C::D) + "D";
    else
      return std::string(C::Model::name) + "_" + std::to_string(C::D) + "D";
  }
};
TYPED_TEST_SUITE(MaterialAtRest, AllModels, CaseName);

TYPED_TEST(MaterialAtRest, ZeroStressAndEnergyAtRest) {
  using Model = typename TypeParam::Model;
  constexpr int D = TypeParam::D;
  const auto p = params_of<Model>();
  const auto r = update<Model, D>(p, Mat<D>::identity(), Mat<D>{}, 1e-6);
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) EXPECT_EQ(r.stress(i, j), 0.0) << "stress(" << i << "," << j << ") at F = I, L = 0";
  EXPECT_EQ(r.strain_energy, 0.0);
  EXPECT_EQ(r.dissipated, 0.0);
  // Many steps at rest stay at rest (no drift).
  Result<D> s = r;
  for (int k = 0; k < 100; ++k)
    s = update<Model, D>(p, Mat<D>::identity(), Mat<D>{}, 1e-6, s.stress, 1.0, s.strain_energy);
  EXPECT_EQ(max_abs(s.stress), 0.0);
}

TYPED_TEST(MaterialAtRest, WaveSpeedAtRestIsThePWaveSpeed) {
  using Model = typename TypeParam::Model;
  constexpr int D = TypeParam::D;
  const auto p = params_of<Model>();
  const Real c = Model::template wave_speed<D>(p, Mat<D>::identity());
  EXPECT_NEAR(c, std::sqrt(modulus<Model>(p) / p.density), 1e-9 * c);
}

// ---- stress equals the derivative of the stored energy -------------------------------------------

/// W(F) per unit reference volume, through the model's own update (strain_energy / V0).
template <class Model, int D>
Real energy(const typename Model::Params& p, const Mat<D>& F) {
  const Real v0 = 0.37;
  return update<Model, D>(p, F, Mat<D>{}, 0.0, Mat<D>{}, v0).strain_energy / v0;
}

/// First Piola stress P = J sigma F^-T from the model's Cauchy stress.
template <class Model, int D>
Mat<D> piola(const typename Model::Params& p, const Mat<D>& F) {
  const Mat<D> sigma = update<Model, D>(p, F, Mat<D>{}, 0.0).stress;
  return materia::det(F) * sigma * materia::transpose(materia::inverse(F));
}

template <class C>
class HyperelasticEnergy : public ::testing::Test {};

using Hyperelastic =
    ::testing::Types<Case<mm::NeoHookean, 1>, Case<mm::NeoHookean, 2>, Case<mm::NeoHookean, 3>, Case<mm::LinearInF, 1>,
                     Case<mm::Hencky1D, 1>, Case<mm::TaitFluid, 1>, Case<mm::TaitFluid, 2>, Case<mm::TaitFluid, 3>>;
TYPED_TEST_SUITE(HyperelasticEnergy, Hyperelastic, CaseName);

// P_ij = dW/dF_ij by central differences, at random F in tension, compression and shear.
TYPED_TEST(HyperelasticEnergy, StressIsEnergyDerivative) {
  using Model = typename TypeParam::Model;
  constexpr int D = TypeParam::D;
  const auto p = params_of<Model>();
  std::mt19937 rng(4242 + D);
  const Real scale = modulus<Model>(p);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat<D> F = random_F<D>(rng, 0.2);
    const Mat<D> P = piola<Model, D>(p, F);
    const Real eps = 1e-6;
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) {
        Mat<D> Fp = F, Fm = F;
        Fp(i, j) += eps;
        Fm(i, j) -= eps;
        const Real dW = (energy<Model, D>(p, Fp) - energy<Model, D>(p, Fm)) / (2 * eps);
        EXPECT_NEAR(P(i, j), dW, 1e-6 * scale) << "P(" << i << "," << j << ") vs dW/dF, trial " << trial;
      }
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(MaterialNeoHookean, EnergyDensityMatchesCauchyInEveryDimension) {
  // The public energy_density / cauchy pair, independently of update().
  const auto p = neo_hookean();
  std::mt19937 rng(9);
  auto check = [&]<int D>() {
    for (int trial = 0; trial < 10; ++trial) {
      const Mat<D> F = random_F<D>(rng, 0.25);
      const Mat<D> P = materia::det(F) * mm::NeoHookean::cauchy<D>(p, F) * materia::transpose(materia::inverse(F));
      for (int i = 0; i < D; ++i)
        for (int j = 0; j < D; ++j) {
          Mat<D> Fp = F, Fm = F;
          const Real eps = 1e-6;
          Fp(i, j) += eps;
          Fm(i, j) -= eps;
          const Real dW =
              (mm::NeoHookean::energy_density<D>(p, Fp) - mm::NeoHookean::energy_density<D>(p, Fm)) / (2 * eps);
          EXPECT_NEAR(P(i, j), dW, 1e-6 * (p.lambda + 2 * p.mu)) << D << "D, (" << i << "," << j << ")";
        }
    }
  };
  check.template operator()<1>();
  check.template operator()<2>();
  check.template operator()<3>();
}

TEST(MaterialTait, PressureIsMinusEnergyDerivative) {
  for (Real gamma : {1.0 + 1e-9, 1.4, 2.0, 7.0}) {
    auto p = tait();
    p.gamma = gamma;
    for (Real J : {0.8, 0.95, 1.0, 1.02, 1.3}) {
      const Real eps = 1e-6;
      const Real dW =
          (mm::TaitFluid::energy_density(p, J + eps) - mm::TaitFluid::energy_density(p, J - eps)) / (2 * eps);
      EXPECT_NEAR(mm::TaitFluid::pressure(p, J), -dW, 1e-6 * p.bulk_modulus) << "gamma " << gamma << ", J " << J;
    }
    EXPECT_EQ(mm::TaitFluid::pressure(p, 1.0), 0.0);
    EXPECT_NEAR(mm::TaitFluid::energy_density(p, 1.0), 0.0, 1e-12 * p.bulk_modulus);
  }
  // Compressed fluid is in compression: p > 0, sigma = -p I.
  const auto p = tait();
  Mat<3> F = 0.98 * Mat<3>::identity();
  const auto r = update<mm::TaitFluid, 3>(p, F, Mat<3>{}, 0.0);
  EXPECT_GT(mm::TaitFluid::pressure(p, materia::det(F)), 0.0);
  EXPECT_NEAR(r.stress(0, 0), -mm::TaitFluid::pressure(p, materia::det(F)), 1e-9 * p.bulk_modulus);
}

TEST(MaterialTait, EnergyIsAccurateForGammaNearOne) {
  // A scene's gamma = 1 is stored as 1 + 1e-9; the energy must approach W = K (J - 1 - ln J), not
  // lose its digits to cancellation in (J^(1 - gamma) - 1) / (1 - gamma).
  auto p = tait();
  p.gamma = 1 + 1e-9;
  for (Real J : {0.9, 0.99, 0.999, 1.0001, 1.01, 1.2}) {
    const Real exact = p.bulk_modulus * (J - 1 - std::log(J));
    EXPECT_NEAR(mm::TaitFluid::energy_density(p, J), exact, 1e-6 * exact) << "J = " << J;
  }
}

TEST(MaterialTait, ViscousStressAndDissipation) {
  // Pure shear rate D = [[0, g/2], [g/2, 0]]: sigma_xy = eta g, dissipation rate 2 eta D:D V.
  const auto p = tait(0.5);
  Mat<2> L;
  const Real g = 3.0, dt = 1e-3;
  L(0, 1) = g;
  const auto r = update<mm::TaitFluid, 2>(p, Mat<2>::identity(), L, dt);
  EXPECT_NEAR(r.stress(0, 1), p.viscosity * g, 1e-12);
  EXPECT_NEAR(r.stress(1, 0), p.viscosity * g, 1e-12);
  EXPECT_NEAR(r.stress(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(r.dissipated, dt * 2 * p.viscosity * 2 * (g / 2) * (g / 2), 1e-12);
}

// ---- objectivity ----------------------------------------------------------------------------------

template <class C>
class MaterialObjectivity : public ::testing::Test {};
using Objective =
    ::testing::Types<Case<mm::NeoHookean, 2>, Case<mm::NeoHookean, 3>, Case<mm::TaitFluid, 2>, Case<mm::TaitFluid, 3>>;
TYPED_TEST_SUITE(MaterialObjectivity, Objective, CaseName);

// sigma(Q F) = Q sigma(F) Q^T and W(Q F) = W(F) for rotations Q.
TYPED_TEST(MaterialObjectivity, HyperelasticStressRotatesWithTheBody) {
  using Model = typename TypeParam::Model;
  constexpr int D = TypeParam::D;
  const auto p = params_of<Model>();
  std::mt19937 rng(31 + D);
  for (Real theta : {0.3, 1.2, 2.9, -0.7}) {
    const Mat<D> Q = rotation<D>(theta);
    const Mat<D> F = random_F<D>(rng, 0.3);
    const auto r = update<Model, D>(p, F, Mat<D>{}, 0.0);
    const auto rq = update<Model, D>(p, Q * F, Mat<D>{}, 0.0);
    const Mat<D> expected = Q * r.stress * materia::transpose(Q);
    const Real tol = 1e-9 * (max_abs(r.stress) + modulus<Model>(p) * 1e-6);
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) EXPECT_NEAR(rq.stress(i, j), expected(i, j), tol) << "theta " << theta;
    EXPECT_NEAR(rq.strain_energy, r.strain_energy, 1e-9 * std::abs(r.strain_energy) + 1e-6);
  }
}

/// Integrate the linear elastic (Jaumann) model under the constant velocity gradient L = W (a pure
/// spin) from stress0 over time T in n steps, with F advanced as the solver does: F <- (I + dt L) F.
template <int D>
Mat<D> spin_linear_elastic(const Mat<D>& W, const Mat<D>& stress0, Real T, int n) {
  const auto p = linear_elastic();
  const Real dt = T / n;
  Mat<D> F = Mat<D>::identity(), stress = stress0;
  Real energy = 0, dissipated = 0;
  for (int k = 0; k < n; ++k) {
    F = (Mat<D>::identity() + dt * W) * F;
    mm::PointState<D> s{F, W, 1.0, stress, energy, dissipated};
    mm::LinearElastic::update(p, dt, s);
  }
  return stress;
}

template <int D>
Mat<D> spin_tensor(Real omega) {
  Mat<D> W;
  if constexpr (D == 2) {
    W(0, 1) = -omega, W(1, 0) = omega;
  } else {
    const Real n = std::sqrt(14.0), k[3] = {1 / n, 2 / n, 3 / n};  // the axis of rotation<3>
    W(0, 1) = -omega * k[2], W(0, 2) = omega * k[1], W(1, 2) = -omega * k[0];
    W(1, 0) = -W(0, 1), W(2, 0) = -W(0, 2), W(2, 1) = -W(1, 2);
  }
  return W;
}

template <int D>
void check_jaumann_spin() {
  const Real omega = 2.0, T = 0.6;  // rotate by 1.2 rad
  const Mat<D> W = spin_tensor<D>(omega);
  // Unstressed stays exactly unstressed under a pure spin.
  const Mat<D> s0 = spin_linear_elastic<D>(W, Mat<D>{}, T, 1000);
  EXPECT_EQ(max_abs(s0), 0.0) << D << "D: a rigid rotation stressed an unstressed body";
  // A prestressed state rotates with the body: sigma(T) = Q sigma0 Q^T, Q = exp(W T).
  Mat<D> pre;
  pre(0, 0) = 3e6;
  pre(1, 1) = -1e6;
  pre(0, 1) = pre(1, 0) = 2e6;
  if constexpr (D == 3) {
    pre(2, 2) = 5e5;
    pre(0, 2) = pre(2, 0) = -1.5e6;
  }
  const Mat<D> Q = rotation<D>(omega * T);
  const Mat<D> expected = Q * pre * materia::transpose(Q);
  const int n = 20000;  // forward Euler in the rotation: first-order error ~ (omega T)^2 / n
  const Mat<D> s = spin_linear_elastic<D>(W, pre, T, n);
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j)
      EXPECT_NEAR(s(i, j), expected(i, j), 1e-3 * max_abs(pre)) << D << "D (" << i << "," << j << ")";
  // The invariants of the stress are kept: trace and the norm.
  EXPECT_NEAR(materia::trace(s), materia::trace(pre), 1e-3 * max_abs(pre));
  EXPECT_NEAR(materia::ddot(s, s), materia::ddot(pre, pre), 1e-3 * materia::ddot(pre, pre));
  // And the rotation error falls with the time step (first order): halving dt halves the error.
  auto error = [&](int steps) {
    const Mat<D> r = spin_linear_elastic<D>(W, pre, T, steps);
    return max_abs(r - expected);
  };
  const Real e1 = error(2000), e2 = error(4000);
  EXPECT_NEAR(e1 / e2, 2.0, 0.2) << D << "D: Jaumann rotation error does not converge at first order";
}

TEST(MaterialLinearElastic, JaumannRateIsObjectiveUnderPureSpin2D) {
  check_jaumann_spin<2>();
}
TEST(MaterialLinearElastic, JaumannRateIsObjectiveUnderPureSpin3D) {
  check_jaumann_spin<3>();
}

TEST(MaterialLinearElastic, SmallStrainStiffness) {
  // One step of D = sym(L): sigma = dt (lambda tr(D) I + 2 mu D), in every dimension.
  const auto p = linear_elastic();
  const Real dt = 1e-7;
  auto check = [&]<int D>() {
    Mat<D> L;
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) L(i, j) = 0.1 * (i + 1) + (i == j ? 0.2 * j : 0.0) - 0.05 * j;
    const Mat<D> d = materia::sym(L);
    const Mat<D> F = Mat<D>::identity() + dt * L;
    const auto r = update<mm::LinearElastic, D>(p, F, L, dt);
    for (int i = 0; i < D; ++i)
      for (int j = 0; j < D; ++j) {
        const Real expected = dt * ((i == j ? p.lambda * materia::trace(d) : 0.0) + 2 * p.mu * d(i, j));
        EXPECT_NEAR(r.stress(i, j), expected, 1e-9 * std::abs(expected) + 1e-6) << D << "D (" << i << "," << j << ")";
      }
    EXPECT_GT(r.strain_energy, 0.0);
  };
  check.template operator()<1>();
  check.template operator()<2>();
  check.template operator()<3>();
}

TEST(MaterialBar1D, ClosedForms) {
  // linear_in_f: P = sigma = E (F - 1); hencky_1d: sigma = E ln(F) / F.
  const Real F = 1.07;
  Mat<1> f;
  f(0, 0) = F;
  const auto a = update<mm::LinearInF, 1>(linear_in_f(), f, Mat<1>{}, 0.0);
  EXPECT_NEAR(a.stress(0, 0), 7.0e10 * (F - 1), 1e-3);
  const auto b = update<mm::Hencky1D, 1>(hencky(), f, Mat<1>{}, 0.0);
  EXPECT_NEAR(b.stress(0, 0), 7.0e10 * std::log(F) / F, 1e-3);
}

}  // namespace

// ---- J2: objectivity of both rates, and the plastic work ----------------------------------------

/// A J2 solid spun rigidly (L = W) from a prestressed, unrotated state for time T in n steps.
template <int D>
Mat<D> spin_j2(mm::strength::J2::Rate rate, const Mat<D>& W, const Mat<3>& pre, Real T, int n) {
  const auto p = j2_solid(rate);
  const Real dt = T / n;
  Mat<D> F = Mat<D>::identity(), stress;
  Real energy = 0, dissipated = 0;
  J2Solid::State st{};
  st.second.s = mm::strength::J2::pack(pre);
  for (int k = 0; k < n; ++k) {
    F = (Mat<D>::identity() + dt * W) * F;
    mm::PointState<D> s{F, W, 1.0, stress, energy, dissipated};
    J2Solid::update(p, dt, s, st);
  }
  EXPECT_EQ(dissipated, 0.0);
  return stress;
}

// A rigid rotation rotates the deviator with the body under either rate (Hughes-Winget keeps the
// Jaumann one to second order; Green-Naghdi's R is the body's rotation itself).
TEST(MaterialJ2, BothRatesAreObjectiveUnderPureSpin) {
  using Rate = mm::strength::J2::Rate;
  const Real omega = 2.0, T = 0.6;
  const Mat<3> W = spin_tensor<3>(omega), Q = rotation<3>(omega * T);
  Mat<3> pre;  // a deviator inside the yield surface (q = 3.2e8 < 4e8)
  pre(0, 0) = 1e8, pre(1, 1) = -1.5e8, pre(2, 2) = 5e7;
  pre(0, 1) = pre(1, 0) = 8e7;
  pre(1, 2) = pre(2, 1) = -4e7;
  const Mat<3> expected = Q * pre * materia::transpose(Q);
  for (Rate rate : {Rate::jaumann, Rate::green_naghdi}) {
    // F = (I + dt W)^n is not exactly a rotation (det grows by (1 + (omega dt)^2)^(n/2)): the EOS
    // sees that J, so compare the deviator.
    const Mat<3> s = spin_j2<3>(rate, W, pre, T, 4000);
    Mat<3> dev = s;
    const Real t = materia::trace(s) / 3;
    for (int i = 0; i < 3; ++i) dev(i, i) -= t;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(dev(i, j), expected(i, j), 2e-3 * max_abs(pre)) << (rate == Rate::jaumann ? "jaumann" : "gn");
  }
}

// Plastic flow dissipates: the work into dissipated_energy is V sigma_Y d eps_p, positive, and the
// stored energy stays that of the elastic deviator on the yield surface.
TEST(MaterialJ2, PlasticWorkIsBookedAsDissipation) {
  const auto p = j2_solid();
  const Real dt = 1e-6, rate = 10.0;  // uniaxial strain 1e-5 per step
  Mat<3> F = Mat<3>::identity(), L, stress;
  L(0, 0) = rate;
  Real energy = 0, dissipated = 0, work = 0;
  J2Solid::State st{};
  for (int k = 0; k < 1000; ++k) {
    F = (Mat<3>::identity() + dt * L) * F;
    const Mat<3> before = stress;
    mm::PointState<3> s{F, L, 1.0, stress, energy, dissipated};
    J2Solid::update(p, dt, s, st);
    work += materia::det(F) * dt * 0.5 * materia::ddot(before + stress, materia::sym(L));  // stress power
  }
  EXPECT_GT(st.second.plastic_strain, 0.0);
  EXPECT_GT(dissipated, 0.0);
  // The stress power splits into stored and dissipated energy (to the trapezoid rule's accuracy).
  EXPECT_NEAR(energy + dissipated, work, 2e-3 * work);
}
