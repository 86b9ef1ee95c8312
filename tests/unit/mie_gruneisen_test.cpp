// The Mie-Gruneisen equation of state (materials/eos/mie_gruneisen.hpp) and the artificial bulk
// viscosity of the composed solid (materials/viscosity.hpp): the Hugoniot, the tangents, the
// time-centred energy update, where q's work goes, and the scene's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <toml++/toml.h>

#include "materia/core/error.hpp"
#include "materia/materials/material.hpp"
#include "materia/scene/material_catalog.hpp"

namespace {

using materia::Mat;
using materia::Real;
namespace mm = materia::materials;
using MG = mm::eos::MieGruneisen;
using MGSolid = mm::Solid<MG, mm::strength::J2>;

// Copper (Steinberg 1991; Uintah's annealed copper): rho0 8930, c0 3940 m/s, s 1.489, Gamma0 2.02.
MG::Params copper() {
  return {3940.0, 1.489, 2.02, 8930.0};
}

MGSolid::Params copper_solid() {
  MGSolid::Params p;
  p.density = 8930.0;
  p.eos = copper();
  p.strength = {46e9, 120e6, 0.0, mm::strength::J2::Rate::jaumann};
  return p;
}

// The shocked state of a symmetric copper impact at 1 km/s: u_p = 500 m/s, U_s = c0 + s u_p =
// 4684.5 m/s, p = rho0 U_s u_p = 20.92 GPa, eta = u_p / U_s, and on the Hugoniot E = p eta / 2.
TEST(MieGruneisen, TheHugoniotStateHasTheRankineHugoniotPressure) {
  const MG::Params p = copper();
  const Real up = 500.0, us = 3940.0 + 1.489 * up, eta = up / us;
  const Real p_rh = 8930.0 * us * up;
  EXPECT_NEAR(MG::hugoniot(p, eta), p_rh, 1e-12 * p_rh);
  MG::State st{Real(0.5) * p_rh * eta};
  EXPECT_NEAR(MG::pressure(p, 1 - eta, st), p_rh, 1e-12 * p_rh);
  EXPECT_NEAR(p_rh, 20.917e9, 0.001e9);
  // Without the Hugoniot's energy the pressure is lower (the cold curve): Gamma0 E = 2.25 GPa.
  EXPECT_LT(MG::pressure(p, 1 - eta, MG::State{}), p_rh - 2e9);
}

TEST(MieGruneisen, StiffnessAndSoundSpeedAreTheDerivatives) {
  const MG::Params p = copper();
  for (Real J : {1.2, 1.05, 1.0, 0.97, 0.9, 0.8, 0.7, 0.5, 0.3}) {
    const Real d = 1e-6;
    const Real numeric = -(MG::cold_pressure(p, J + d) - MG::cold_pressure(p, J - d)) / (2 * d);
    EXPECT_NEAR(MG::cold_stiffness(p, J), numeric, 1e-6 * std::abs(numeric)) << "J = " << J;
    // rho0 c^2 = J^2 (dA/deta + Gamma0 p_H): at rest rho0 c0^2, growing with compression.
    EXPECT_GT(MG::rho0_c2(p, J), 0.0) << "J = " << J;
  }
  EXPECT_NEAR(MG::rho0_c2(p, 1.0), 8930.0 * 3940.0 * 3940.0, 1e-3);
  EXPECT_GT(MG::rho0_c2(p, 0.9), MG::rho0_c2(p, 0.95));
  // Past eta_max = 0.9 / s the Hugoniot continues along its tangent: finite and continuous.
  const Real em = 0.9 / 1.489;
  EXPECT_NEAR(MG::hugoniot(p, em + 1e-9), MG::hugoniot(p, em), 1e-6 * MG::hugoniot(p, em));
  EXPECT_TRUE(std::isfinite(MG::cold_pressure(p, 0.2)));
}

/// One uniaxial-strain update of the composed solid from (F, state); returns the stress xx.
struct Step {
  Mat<1> stress;
  Real strain_energy = 0, dissipated = 0;
};
Step update(const MGSolid::Params& p, const Mat<1>& F, const Mat<1>& L, Real dt, MGSolid::State& st, Real dissipated) {
  Step r;
  r.dissipated = dissipated;
  mm::PointState<1> s{F, L, 1.0, r.stress, r.strain_energy, r.dissipated};
  MGSolid::update(p, dt, s, st);
  return r;
}

// E_{n+1} - E_n = -(p_n + p_{n+1}) (J_{n+1} - J_n) / 2 at every step (the time-centred update), and
// the stored energy is the internal energy plus the deviator's.
TEST(MieGruneisen, EnergyFollowsTheTrapezoidalPdVWork) {
  const MGSolid::Params p = copper_solid();
  MGSolid::State st{};
  Mat<1> F = Mat<1>::identity(), L;
  const Real dt = 1e-7;
  Real p_old = 0, E_old = 0;
  for (int n = 0; n < 3000; ++n) {
    L(0, 0) = n < 2000 ? -1000.0 : 1000.0;
    const Real J_old = F(0, 0);
    F(0, 0) *= 1 + dt * L(0, 0);
    const Step r = update(p, F, L, dt, st, 0);
    const Real pressure = MG::pressure(p.eos, F(0, 0), st.first);
    const Real E = st.first.internal_energy;
    EXPECT_NEAR(E - E_old, -0.5 * (p_old + pressure) * (F(0, 0) - J_old), 1e-9 * std::abs(E) + 1e-9) << "step " << n;
    const Real dev_energy = r.strain_energy - E;  // V0 = 1: E + J s:s / 4G
    EXPECT_GE(dev_energy, 0.0);
    // sigma_xx = s_xx - p with |s_xx| = 2/3 |q| <= 2/3 sigma_y (the J2 deviator in uniaxial strain).
    EXPECT_LE(std::abs(r.stress(0, 0) + pressure), 2.0 / 3.0 * 120e6 * (1 + 1e-9));
    p_old = pressure, E_old = E;
  }
  EXPECT_GT(E_old, 0.0);  // compressed and partly released: energy stored
}

// q = rho h |tr D| (A1 c + A2 h |tr D|) in compression only, added to the pressure; its work heats
// the material (internal energy) or is dissipated, as the scene says.
TEST(ArtificialViscosity, ActsInCompressionOnlyAndBooksItsWork) {
  const Real dt = 1e-7, h = 1e-3;
  for (Real rate : {-2.0e4, 2.0e4}) {
    for (auto work : {mm::Viscosity::Work::heat, mm::Viscosity::Work::dissipated}) {
      MGSolid::Params plain = copper_solid(), visc = copper_solid();
      visc.viscosity.on = true;
      visc.viscosity.length = h;
      visc.viscosity.work = work;
      Mat<1> F = Mat<1>::identity(), L;
      L(0, 0) = rate;
      F(0, 0) *= 1 + dt * rate;
      MGSolid::State a{}, b{};
      const Step r0 = update(plain, F, L, dt, a, 0), r1 = update(visc, F, L, dt, b, 0);
      const Real J = F(0, 0), rho = 8930.0 / J;
      const Real c = std::sqrt(MG::rho0_c2(copper(), J) / 8930.0);
      const Real q = rate < 0 ? rho * h * -rate * (0.2 * c + 2.0 * h * -rate) : 0.0;
      const Real q_work = -q * (J - 1.0);
      SCOPED_TRACE("rate " + std::to_string(rate) + (work == mm::Viscosity::Work::heat ? " heat" : " dissipated"));
      // The stress: -q more (the pressure of the heated state also grows by Gamma0 of the heat).
      const Real heated = work == mm::Viscosity::Work::heat ? 2.02 * q_work / (1 + 0.5 * 2.02 * (J - 1)) : 0.0;
      EXPECT_NEAR(r1.stress(0, 0) - r0.stress(0, 0), -(q + heated), 1e-9 * (q + 1.0) + 1e-3);
      if (work == mm::Viscosity::Work::heat) {
        EXPECT_NEAR(b.first.internal_energy - a.first.internal_energy, q_work / (1 + 0.5 * 2.02 * (J - 1)),
                    1e-9 * (q_work + 1));
        EXPECT_EQ(r1.dissipated, r0.dissipated);
      } else {
        EXPECT_EQ(b.first.internal_energy, a.first.internal_energy);
        EXPECT_NEAR(r1.dissipated - r0.dissipated, q_work, 1e-12 * (q_work + 1));
      }
      if (rate > 0) {
        EXPECT_EQ(q_work, 0.0);
      } else {
        EXPECT_GT(q_work, 0.0);
      }
    }
  }
}

/// The InputError message of parsing a [[material]] table (empty if it parses).
std::string material_error(const std::string& text) {
  toml::table t = toml::parse(text);
  try {
    materia::scene::parse_material(t, "scene.toml", 1, 1e-3);
  } catch (const materia::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MieGruneisen, SceneErrorsNameTheKey) {
  const std::string head =
      "name = \"cu\"\nmodel = \"solid\"\ndensity = 8930.0\n"
      "strength = { model = \"j2\", shear_modulus = 46e9, yield_stress = 1e8 }\n";
  const std::string mg = "eos = { model = \"mie_gruneisen\", sound_speed = 3940.0, slope = 1.489, gamma0 = 2.02 }\n";
  EXPECT_EQ(material_error(head + mg), "");
  EXPECT_EQ(material_error(head + mg + "viscosity = {}\n"), "");
  EXPECT_NE(
      material_error(head + "eos = { model = \"mie_gruneisen\", sound_speed = 3940.0, slope = 12.0, gamma0 = 2 }\n")
          .find("slope"),
      std::string::npos);
  EXPECT_NE(
      material_error(head + "eos = { model = \"mie_gruneisen\", sound_speed = 3940.0, slope = 1.5 }\n").find("gamma0"),
      std::string::npos);
  EXPECT_NE(material_error(head + mg + "viscosity = { linaer = 0.1 }\n").find("linaer"), std::string::npos);
  const std::string lin = "eos = { model = \"linear\", bulk_modulus = 1.3e11 }\n";
  EXPECT_EQ(material_error(head + lin + "viscosity = { linear = 0.06, quadratic = 1.5 }\n"), "");
  const std::string heat = material_error(head + lin + "viscosity = { work = \"heat\" }\n");
  EXPECT_NE(heat.find("internal energy"), std::string::npos) << heat;
  EXPECT_NE(material_error(head + mg + "viscosity = { quadratic = -1.0 }\n").find("quadratic"), std::string::npos);
}

TEST(MieGruneisen, TheViscosityLengthIsTheCellSize) {
  toml::table t = toml::parse(
      "name = \"cu\"\nmodel = \"solid\"\ndensity = 8930.0\n"
      "strength = { model = \"j2\", shear_modulus = 46e9, yield_stress = 1e8 }\n"
      "eos = { model = \"mie_gruneisen\", sound_speed = 3940.0, slope = 1.489, gamma0 = 2.02 }\n"
      "viscosity = { linear = 0.06, quadratic = 1.5 }\n");
  const mm::Material m = materia::scene::parse_material(t, "scene.toml", 3, 2.5e-4);
  const auto& p = std::get<MGSolid::Params>(m.params);
  EXPECT_TRUE(p.viscosity.on);
  EXPECT_EQ(p.viscosity.length, 2.5e-4);
  EXPECT_EQ(p.viscosity.linear, 0.06);
  EXPECT_EQ(p.viscosity.quadratic, 1.5);
  EXPECT_EQ(p.viscosity.work, mm::Viscosity::Work::heat);
  EXPECT_EQ(p.eos.density, 8930.0);
}

}  // namespace
