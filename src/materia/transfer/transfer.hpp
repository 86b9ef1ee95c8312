// The closed choices of particle-grid transfer and stress-update order.
#pragma once
#include <array>
#include <type_traits>

#include "materia/core/names.hpp"

#include "materia/shape/kernels_1d.hpp"

namespace materia::transfer {

/// Particle-grid velocity transfer.
enum class Transfer { pic, flip, apic, mls };
/// Where the stress update sits in the step (Bardenhagen 2002; Nairn 2003).
enum class Scheme { usf, usl, musl };

/// Names (simulation.transfer, simulation.scheme) and what `materia list` says of each.
inline constexpr std::array<Named<Transfer>, 4> transfer_choices = {{
    {Transfer::pic, "pic", "v_p = sum w v_i: stable, dissipative"},
    {Transfer::flip, "flip", "v_p += sum w (v_i^new - v_i), blended with PIC by flip_ratio [default 0.99]"},
    {Transfer::apic, "apic", "affine PIC, conserves angular momentum (Jiang et al. 2015)"},
    {Transfer::mls, "mls", "MLS-MPM, needs bspline2 or bspline3 (Hu et al. 2018)"},
}};
inline constexpr std::array<Named<Scheme>, 3> scheme_choices = {{
    {Scheme::usf, "usf", "update stress first, from the velocity at the start of the step"},
    {Scheme::usl, "usl", "update stress last, from the updated grid velocity"},
    {Scheme::musl, "musl", "modified USL: remap updated particle momentum, then update stress"},
}};

/// Shapes with a constant APIC inertia tensor D_p = inertia h^2 I (the B-splines). Only these carry
/// MLS-MPM, whose force and velocity gradient use D_p^-1 (Hu et al. 2018).
template <class S>
concept HasConstantInertia = requires {
  S::inertia;
};

template <class S>
inline constexpr bool supports_mls = HasConstantInertia<S>;

/// True for the transfers whose particles carry an affine velocity C_p.
constexpr bool is_affine(Transfer t) {
  return t == Transfer::apic || t == Transfer::mls;
}

/// Call f.template operator()<T>() with the transfer as a compile-time constant: the choice is made
/// once per pass, outside the particle loop.
template <class F>
decltype(auto) with_transfer(Transfer t, F&& f) {
  switch (t) {
    case Transfer::pic: return f.template operator()<Transfer::pic>();
    case Transfer::flip: return f.template operator()<Transfer::flip>();
    case Transfer::apic: return f.template operator()<Transfer::apic>();
    case Transfer::mls: return f.template operator()<Transfer::mls>();
  }
  return f.template operator()<Transfer::apic>();
}

}  // namespace materia::transfer
