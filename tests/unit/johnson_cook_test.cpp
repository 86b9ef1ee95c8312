// Johnson-Cook plasticity (materials/strength/johnson_cook.hpp): the Newton return lands on the
// rate- and temperature-dependent yield surface, adiabatic heating, melting, the rate floor, the
// initial temperature and the scene's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <toml++/toml.h>

#include "materia/core/error.hpp"
#include "materia/materials/initial_state.hpp"
#include "materia/materials/material.hpp"
#include "materia/scene/material_catalog.hpp"

namespace {

using materia::Mat;
using materia::Real;
namespace mm = materia::materials;
using JC = mm::strength::JohnsonCook;

// OFHC copper (Johnson & Cook 1985).
JC::Params copper() {
  JC::Params p;
  p.shear_modulus = 4.6e10, p.a = 9.0e7, p.b = 2.92e8, p.n = 0.31, p.c = 0.025, p.m = 1.09;
  p.melt_temperature = 1356, p.initial_temperature = 298, p.specific_heat = 383, p.density = 8960;
  return p;
}

Real q_of(const Mat<3>& s) {
  return std::sqrt(1.5 * materia::ddot(s, s));
}

// After a plastic step q_{n+1} = sigma_Y(eps_p,n+1, d eps_p / dt, T_n), and q_{n+1} = q_tr - 3 G d eps_p,
// for random states, rates and both rates (jaumann, green_naghdi).
TEST(JohnsonCook, TheReturnLandsOnTheYieldSurface) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<Real> u(-1, 1), pos(0, 1);
  int plastic = 0;
  for (int k = 0; k < 400; ++k) {
    JC::Params p = copper();
    p.rate = k % 2 ? JC::Rate::jaumann : JC::Rate::green_naghdi;
    JC::State st = JC::initial_state(p);
    st.plastic_strain = k % 5 == 0 ? 0.0 : 0.5 * pos(rng);
    st.temperature = 298 + 900 * pos(rng);
    Mat<3> L, F = Mat<3>::identity();
    const Real rate = std::pow(10.0, 6 * pos(rng) - 1);  // 0.1 to 1e5 1/s
    for (auto& c : L.c) c = rate * u(rng);
    const Real dt = 1e-7 * (0.5 + pos(rng));
    F = F + dt * L;
    const Real eps0 = st.plastic_strain, T0 = st.temperature;
    Mat<3> R;
    const Mat<3> trial = mm::strength::J2::trial_deviator(p.rate, p.shear_modulus, F, L, dt, {}, R);
    Real work = 0;
    const Mat<3> s = JC::deviatoric_stress(p, F, L, dt, st, work);
    const Real d = st.plastic_strain - eps0;
    Real slope = 0;
    const Real theta = JC::thermal_factor(p, T0);
    if (d > 0) {
      ++plastic;
      const Real y = JC::flow_stress(p, eps0, d, dt, theta, slope);
      EXPECT_NEAR(q_of(s), y, 1e-9 * y) << "k " << k;
      EXPECT_NEAR(q_of(s), q_of(trial) - 3 * p.shear_modulus * d, 1e-9 * y) << "k " << k;
      EXPECT_NEAR(work, y * d, 1e-9 * y * d);
      // Adiabatic heating by chi of the plastic work: rho = rho0 / J.
      EXPECT_NEAR(st.temperature - T0, 0.9 * work / (8960 / materia::det(F) * 383),
                  1e-9 * (st.temperature - T0) + 1e-12);
    } else {
      EXPECT_LE(q_of(trial), JC::flow_stress(p, eps0, 0, dt, theta, slope) * (1 + 1e-12));
      EXPECT_EQ(st.temperature, T0);
    }
  }
  EXPECT_GT(plastic, 50);
}

TEST(JohnsonCook, FlowStressTermsAndTheirSlope) {
  JC::Params p = copper();
  Real slope = 0;
  const Real dt = 1e-6;
  // Strain hardening at the reference rate, room temperature: A + B eps^n.
  EXPECT_NEAR(JC::flow_stress(p, 0.2, 0, dt, 1, slope), 9e7 + 2.92e8 * std::pow(0.2, 0.31), 1e-6);
  // Below the reference rate no rate effect; above it 1 + C ln(rate / rate0). The hardening is at
  // eps_p + d.
  auto hard = [](Real e) { return 9e7 + 2.92e8 * std::pow(e, 0.31); };
  EXPECT_NEAR(JC::flow_stress(p, 0.2, 0.5e-6, dt, 1, slope), hard(0.2 + 0.5e-6), 1e-6);  // 0.5 /s
  EXPECT_NEAR(JC::flow_stress(p, 0.2, 1e-3, dt, 1, slope), hard(0.201) * (1 + 0.025 * std::log(1000.0)), 1e-6);
  // The slope is the derivative in d (hardening and rate terms).
  for (Real d : {1e-7, 1e-5, 1e-3}) {
    const Real h = 1e-3 * d;
    Real s0 = 0, dummy = 0;
    const Real y0 = JC::flow_stress(p, 0.1, d, dt, 0.8, s0);
    const Real numeric =
        (JC::flow_stress(p, 0.1, d + h, dt, 0.8, dummy) - JC::flow_stress(p, 0.1, d - h, dt, 0.8, dummy)) / (2 * h);
    EXPECT_NEAR(s0, numeric, 1e-5 * std::abs(numeric)) << "d " << d;
    EXPECT_GT(y0, 0);
  }
  // Thermal factor 1 - T*^m: 1 at and below T_r, 0 from T_m on.
  EXPECT_EQ(JC::thermal_factor(p, 200), 1.0);
  EXPECT_EQ(JC::thermal_factor(p, 298), 1.0);
  EXPECT_NEAR(JC::thermal_factor(p, 298 + 0.5 * (1356 - 298)), 1 - std::pow(0.5, 1.09), 1e-12);
  EXPECT_EQ(JC::thermal_factor(p, 1356), 0.0);
}

// A molten particle (T >= T_m) carries no deviator; the elastic energy the trial held is dissipated.
TEST(JohnsonCook, MeltedMaterialHasNoDeviator) {
  JC::Params p = copper();
  JC::State st = JC::initial_state(p);
  st.temperature = 1400;
  Mat<3> L;
  L(0, 1) = 1e4;
  const Real dt = 1e-7;
  const Mat<3> F = Mat<3>::identity() + dt * L;
  Real work = 0;
  const Mat<3> s = JC::deviatoric_stress(p, F, L, dt, st, work);
  EXPECT_EQ(q_of(s), 0.0);
  const Real q_tr = std::sqrt(1.5 * 2) * p.shear_modulus * dt * 1e4;  // dev(D) = D: D_xy = D_yx = L_xy / 2
  EXPECT_NEAR(work, q_tr * q_tr / (6 * p.shear_modulus), 1e-9 * work);
  EXPECT_EQ(st.temperature, 1400);
}

std::string material_error(const std::string& strength) {
  toml::table t = toml::parse(
      "name = \"cu\"\nmodel = \"solid\"\ndensity = 8960.0\n"
      "eos = { model = \"linear\", bulk_modulus = 1.3e11 }\nstrength = " +
      strength + "\n");
  try {
    materia::scene::parse_material(t, "scene.toml", 3, 1e-3);
  } catch (const materia::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JohnsonCook, SceneErrorsNameTheKey) {
  const std::string base = "model = \"johnson_cook\", shear_modulus = 46e9, a = 90e6, b = 292e6, n = 0.31, c = 0.025";
  EXPECT_EQ(material_error("{ " + base + ", melt_temperature = 1356.0, specific_heat = 383.0 }"), "");
  auto has = [](const std::string& msg, const std::string& key) {
    return msg.find(key) != std::string::npos ? ::testing::AssertionSuccess() : ::testing::AssertionFailure() << msg;
  };
  EXPECT_TRUE(has(material_error("{ " + base + ", specific_heat = 383.0 }"), "melt_temperature"));
  EXPECT_TRUE(has(material_error("{ " + base + ", melt_temperature = 250.0, specific_heat = 383.0 }"),
                  "above room_temperature"));
  EXPECT_TRUE(has(material_error("{ " + base + ", melt_temperature = 1356.0 }"), "specific_heat"));
  EXPECT_TRUE(has(material_error("{ model = \"johnson_cook\", shear_modulus = 46e9, a = 90e6, b = -1e6, "
                                 "melt_temperature = 1356.0, specific_heat = 383.0 }"),
                  "'b'"));
  EXPECT_TRUE(has(material_error("{ " + base +
                                 ", melt_temperature = 1356.0, specific_heat = 383.0, "
                                 "taylor_quinney = 1.5 }"),
                  "taylor_quinney"));
  EXPECT_TRUE(has(material_error("{ " + base +
                                 ", melt_temperature = 1356.0, specific_heat = 383.0, "
                                 "initial_temperature = 1500.0 }"),
                  "initial_temperature"));
}

// The initial temperature reaches the particles' state column (the solver and the reference
// driver call set_initial_state).
TEST(JohnsonCook, ParticlesStartAtTheInitialTemperature) {
  toml::table t = toml::parse(
      "name = \"cu\"\nmodel = \"solid\"\ndensity = 8960.0\neos = { model = \"linear\", bulk_modulus = 1.3e11 }\n"
      "strength = { model = \"johnson_cook\", shear_modulus = 46e9, a = 90e6, melt_temperature = 1356.0, "
      "specific_heat = 383.0, initial_temperature = 500.0 }\n");
  const mm::Material m = materia::scene::parse_material(t, "scene.toml", 2, 1e-3);
  materia::particles::ParticleSet<2> p;
  p.keep_domain = false;
  for (int i = 0; i < 3; ++i) p.add(0, 0, 0, 1.0, 1.0, materia::Vec<2>{}, materia::Vec<2>{}, Mat<2>::identity());
  for (const auto& f : materia::scene::state_fields_of({m})) p.add_column(f.name, f.components);
  const std::size_t index[2] = {0, 2};
  mm::set_initial_state(m, p, index, 2);
  const auto* T = p.column("temperature");
  ASSERT_NE(T, nullptr);
  EXPECT_EQ(T->values[0], 500.0);
  EXPECT_EQ(T->values[1], 0.0);  // not in the index
  EXPECT_EQ(T->values[2], 500.0);
}

}  // namespace

namespace {

/// von Mises q and det of the deviator of a 3 x 3 stress (invariants a rigid rotation keeps).
std::pair<Real, Real> deviator_invariants(const Mat<3>& sigma) {
  const Mat<3> s = mm::deviator(sigma);
  return {std::sqrt(1.5 * materia::ddot(s, s)), materia::det(s)};
}

// Objectivity: a block sheared past yield, then spun rigidly through one turn (L = W, 20,000 steps),
// keeps the invariants of its deviator to 1e-6 with both rates, for J2 and Johnson-Cook. (J is not
// kept exactly: F = (I + dt W) F grows det F by (1 + dt^2 w^2) per step, a property of the F update.)
template <class Solid>
void spin_keeps_invariants(typename Solid::Params p, const char* what) {
  for (auto rate : {mm::strength::J2::Rate::jaumann, mm::strength::J2::Rate::green_naghdi}) {
    p.strength.rate = rate;
    typename Solid::State st = Solid::initial_state(p);
    Mat<3> F = Mat<3>::identity(), L, stress;
    Real energy = 0, dissipated = 0;
    const Real dt = 1e-6;
    auto step = [&](const Mat<3>& l) {
      F = F + dt * (l * F);
      mm::PointState<3> s{F, l, 1.0, stress, energy, dissipated};
      Solid::update(p, dt, s, st);
    };
    L(0, 1) = 2e3;  // simple shear to gamma = 0.2: past yield
    for (int n = 0; n < 100; ++n) step(L);
    EXPECT_GT(dissipated, 0) << what;
    const auto before = deviator_invariants(stress);
    const int steps = 20000;
    const Real w = 2 * M_PI / (steps * dt);
    Mat<3> W;
    W(0, 1) = -w, W(1, 0) = w;
    const Real d0 = dissipated;
    const Mat<3> s0 = mm::deviator(stress);
    SCOPED_TRACE(std::string(what) + (rate == mm::strength::J2::Rate::jaumann ? " jaumann" : " green_naghdi"));
    // A quarter turn rotates the deviator with the body: s = Q s0 Q^T, Q the rotation by pi/2 about z.
    for (int n = 0; n < steps / 4; ++n) step(W);
    Mat<3> Q;
    Q(0, 1) = -1, Q(1, 0) = 1, Q(2, 2) = 1;
    const Mat<3> rotated = Q * s0 * materia::transpose(Q), s_quarter = mm::deviator(stress);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(s_quarter.c[k], rotated.c[k], 1e-6 * before.first) << "component " << k;
    for (int n = steps / 4; n < steps; ++n) step(W);
    const auto after = deviator_invariants(stress);
    EXPECT_NEAR(after.first, before.first, 1e-6 * before.first);
    EXPECT_NEAR(after.second, before.second, 1e-6 * std::abs(before.second) + 1e-6 * std::pow(before.first, 3));
    EXPECT_EQ(dissipated, d0);  // a rigid spin does no plastic work
  }
}

TEST(Objectivity, ARigidSpinKeepsThePlasticDeviator) {
  using J2Solid = mm::Solid<mm::eos::Linear, mm::strength::J2>;
  J2Solid::Params j2;
  j2.density = 8930, j2.eos.bulk_modulus = 1.3e11, j2.strength = {4.6e10, 1.2e8, 1e8, mm::strength::J2::Rate::jaumann};
  spin_keeps_invariants<J2Solid>(j2, "j2");
  using JCSolid = mm::Solid<mm::eos::Linear, mm::strength::JohnsonCook>;
  JCSolid::Params jc;
  jc.density = 8960, jc.eos.bulk_modulus = 1.3e11, jc.strength = copper();
  // Without the rate term: with it the rate-hardened stress relaxes to the static yield stress as
  // soon as the plastic rate stops (the plastic rate is the model's), which a spin does not cause.
  // And without heating: the return takes the thermal factor at T_n, so the stress the last shear
  // step left sits 5e-5 above the surface of the temperature that step produced, and the next step
  // relaxes it (the explicit thermal coupling), which is not what this test is about.
  jc.strength.c = 0;
  jc.strength.taylor_quinney = 0;
  spin_keeps_invariants<JCSolid>(jc, "johnson_cook");
}

}  // namespace
