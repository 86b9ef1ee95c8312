// A solid composed of an equation of state (the pressure) and a strength model (the deviatoric
// stress), chosen once per material group and dispatched statically.
#pragma once
#include <string>

#include "materia/materials/kinematics.hpp"
#include "materia/materials/model.hpp"

namespace materia::materials {

/// The State of a composed model: its parts' States one after the other (an empty part takes no
/// room).
template <class A, class B>
struct JoinedState {
  [[no_unique_address]] A first;
  [[no_unique_address]] B second;
};

/// sigma = dev - p(J) I: the EOS gives the pressure from J = det F, the strength model the
/// deviatoric stress (3D internally: plane strain and uniaxial strain carry their out-of-plane
/// deviator in the state). Stored energy V0 U(J) + V s:s/(4G); the strength's plastic work goes
/// into the dissipated energy (all of it: no cold work is stored).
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
  };
  static constexpr Param<Params> params[] = {
      {"density", "kg/m^3", "reference density rho0", required, positive, &Params::density},
  };
  static Params read(const ParamSource& src) {
    Params p = read_declared<Params>(src, params);
    p.eos = read_params<Eos>(src.part("eos"));
    p.strength = read_params<Strength>(src.part("strength"));
    return p;
  }

  using State = JoinedState<materials::State<Eos>, materials::State<Strength>>;
  static constexpr auto state_fields = join(state_field_array<Eos>(), state_field_array<Strength>());
  static constexpr auto node_fields = join(node_field_array<Eos>(), node_field_array<Strength>());

  template <int D>
  static void update(const Params& p, Real dt, PointState<D>& s, State& st) {
    const Mat<3> F = embed3<D>(s.F, 1), L = embed3<D>(s.L, 0);
    const Real J = det(F);
    Real plastic_work = 0;
    const Mat<3> dev = Strength::deviatoric_stress(p.strength, F, L, dt, st.second, plastic_work);
    Mat<3> sigma = dev;
    Real pressure;
    if constexpr (has_state<Eos>)  // an EOS with history (internal energy, burn fraction) takes its State
      pressure = Eos::pressure(p.eos, J, st.first);
    else
      pressure = Eos::pressure(p.eos, J);
    for (int i = 0; i < 3; ++i) sigma(i, i) -= pressure;
    s.stress = block_of<D>(sigma);
    const Real volume = s.volume0 * J;
    s.strain_energy =
        s.volume0 * Eos::energy_density(p.eos, J) + volume * Strength::stored_energy_density(p.strength, dev);
    s.dissipated_energy += volume * plastic_work;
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
