// A solid composed of an equation of state (the pressure) and a strength model (the deviatoric
// stress), chosen once per material group and dispatched statically.
#pragma once
#include <string>

#include "materia/materials/kinematics.hpp"
#include "materia/materials/model.hpp"
#include "materia/materials/viscosity.hpp"

namespace materia::materials {

/// The State of a composed model: its parts' States one after the other (an empty part takes no
/// room).
template <class A, class B>
struct JoinedState {
  [[no_unique_address]] A first;
  [[no_unique_address]] B second;
};

/// sigma = dev - (p + q) I: the EOS gives the pressure p from J = det F (and, for an EOS with
/// history, its internal energy), the strength model the deviatoric stress (3D internally: plane
/// strain and uniaxial strain carry their out-of-plane deviator in the state), q the optional
/// artificial bulk viscosity (materials/viscosity.hpp). Stored energy V0 U(J) (or V0 E, the EOS's
/// internal energy) + V s:s/(4G); the strength's plastic work goes into the dissipated energy (all
/// of it: no cold work is stored), and so does the viscosity's unless it heats the material.
template <class E, class S>
struct Solid {
  using Eos = E;
  using Strength = S;
  static constexpr const char* name = "solid";
  static std::string part_names() { return std::string(Eos::name) + " + " + Strength::name; }
  struct Params {
    Real density = 0;  ///< kg/m^3, rho0
    typename Eos::Params eos;
    typename Strength::Params strength;
    Viscosity viscosity;
  };
  static constexpr Param<Params> params[] = {
      {"density", "kg/m^3", "reference density rho0", required, positive, &Params::density},
  };
  static constexpr Param<Viscosity> viscosity_params[] = {
      {"linear", "-", "linear coefficient A1 of q = rho h |tr D| (A1 c + A2 h |tr D|)", Real(0.2), non_negative,
       &Viscosity::linear},
      {"quadratic", "-", "quadratic coefficient A2", Real(2.0), non_negative, &Viscosity::quadratic},
      {"work", "-", "where q's work goes: heat (the EOS's internal energy) or dissipated", optional_key, any_value,
       nullptr, "heat with an EOS that has internal energy, else dissipated"},
  };
  static Params read(const ParamSource& src) {
    Params p = read_declared<Params>(src, params);
    p.eos = read_params<Eos>(src.part("eos"));
    p.strength = read_params<Strength>(src.part("strength"));
    if constexpr (requires { p.eos.density; }) p.eos.density = p.density;
    if constexpr (requires { p.strength.density; }) p.strength.density = p.density;
    if (src.has("viscosity")) {
      const ParamSource& v = src.part("viscosity");
      p.viscosity = read_declared<Viscosity>(v, viscosity_params);
      p.viscosity.on = true;
      const std::string work = v.choice("work", {"heat", "dissipated"}, has_state<Eos> ? "heat" : "dissipated");
      if (work == "heat" && !has_state<Eos>)
        v.fail("work", std::string("= \"heat\" needs an equation of state with internal energy (the ") + Eos::name +
                           " EOS has none): use \"dissipated\" or eos.model = \"mie_gruneisen\"");
      p.viscosity.work = work == "heat" ? Viscosity::Work::heat : Viscosity::Work::dissipated;
    }
    return p;
  }

  using State = JoinedState<materials::State<Eos>, materials::State<Strength>>;
  static constexpr auto state_fields = join(state_field_array<Eos>(), state_field_array<Strength>());
  static constexpr auto node_fields = join(node_field_array<Eos>(), node_field_array<Strength>());

  /// The history at t = 0: each part's initial_state where it has one (a temperature), else zero.
  static State initial_state(const Params& p) {
    State st{};
    if constexpr (requires { Eos::initial_state(p.eos); }) st.first = Eos::initial_state(p.eos);
    if constexpr (requires { Strength::initial_state(p.strength); }) st.second = Strength::initial_state(p.strength);
    return st;
  }

  template <int D>
  static void update(const Params& p, Real dt, PointState<D>& s, State& st) {
    const Mat<3> F = embed3<D>(s.F, 1), L = embed3<D>(s.L, 0);
    const Real J = det(F);
    Real plastic_work = 0;
    const Mat<3> dev = Strength::deviatoric_stress(p.strength, F, L, dt, st.second, plastic_work);
    // F was advanced as F_{n+1} = (I + dt L) F_n, so J_n = J / det(I + dt L); only an EOS with
    // history and the viscosity's work need it.
    const Real J_old = has_state<Eos> || p.viscosity.on ? J / det(Mat<3>::identity() + dt * L) : J;
    const Real q = p.viscosity.on
                       ? p.viscosity.pressure(p.density / J, std::sqrt(Eos::rho0_c2(p.eos, J) / p.density), trace(L))
                       : Real(0);
    const Real q_work = -q * (J - J_old);  // per reference volume, >= 0
    const bool heats = p.viscosity.work == Viscosity::Work::heat;
    Real pressure, stored;
    if constexpr (has_state<Eos>) {  // an EOS with history (internal energy) advances it
      pressure = Eos::advance(p.eos, J_old, J, heats ? q_work : Real(0), st.first);
      stored = Eos::energy_density(p.eos, J, st.first);
    } else {
      pressure = Eos::pressure(p.eos, J);
      stored = Eos::energy_density(p.eos, J);
    }
    Mat<3> sigma = dev;
    for (int i = 0; i < 3; ++i) sigma(i, i) -= pressure + q;
    s.stress = block_of<D>(sigma);
    const Real volume = s.volume0 * J;
    s.strain_energy = s.volume0 * stored + volume * Strength::stored_energy_density(p.strength, dev);
    s.dissipated_energy += volume * plastic_work;
    if (q > 0 && !(has_state<Eos> && heats)) s.dissipated_energy += s.volume0 * q_work;
  }

  /// c = sqrt((rho0 dp/drho + 4/3 G J) / rho0) (m/s): the elastic longitudinal wave speed, rho = rho0 / J.
  template <int D>
  static Real wave_speed(const Params& p, const Mat<D>& F) {
    const Real J = det(F);
    const Real shear = Real(4) / 3 * Strength::shear_modulus(p.strength) * std::max(J, Real(0));
    return std::sqrt((Eos::rho0_c2(p.eos, J) + shear) / p.density);
  }
};

}  // namespace materia::materials
