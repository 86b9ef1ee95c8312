// The closed choices of particle-grid transfer and stress-update order.
#pragma once
#include <type_traits>

#include "materia/shape/kernels_1d.hpp"

namespace materia::transfer {

/// Particle-grid velocity transfer.
enum class Transfer { pic, flip, apic, mls };
/// Where the stress update sits in the step (Bardenhagen 2002; Nairn 2003).
enum class Scheme { usf, usl, musl };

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
