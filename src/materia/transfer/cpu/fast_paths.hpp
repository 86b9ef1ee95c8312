// Which P2G passes the CPU backend runs in vector lanes: the one table the generic dispatch
// (transfer/p2g.hpp) asks, so that no generic code tests for a shape or a transfer itself.
#pragma once
#include <type_traits>

#include "materia/shape/kernels_1d.hpp"
#include "materia/transfer/deposit.hpp"
#include "materia/transfer/transfer.hpp"

namespace materia::transfer {

/// True when a pass with transfer T needs the weight gradients: everything but MLS, whose force
/// and velocity gradient use w_ip D_p^-1 (x_i - x_p) instead (Hu et al. 2018, eq. 17).
template <class S, Transfer T>
inline constexpr bool uses_mls_gradient = T == Transfer::mls&& supports_mls<S>;

/// The passes that run a cell's particles at a time with the stencil nodes in vector lanes
/// (p2g_linear.hpp): linear shapes in 3D, without affine terms (PIC, FLIP, or forces only).
template <int D, class S, Transfer T, Deposit What>
inline constexpr bool p2g_in_lanes =
    D == 3 && std::is_same_v<S, shape::Linear> && !(deposits_momentum(What) && is_affine(T));

/// The passes whose per-particle set-up runs eight particles per vector lane (p2g_mls.hpp): MLS
/// with quadratic B-splines in 3D, without body forces.
template <int D, class S, Transfer T>
inline constexpr bool p2g_setup_in_lanes = D == 3 && std::is_same_v<S, shape::BSpline2>&& uses_mls_gradient<S, T>;

}  // namespace materia::transfer
