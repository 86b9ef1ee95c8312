// Linear equation of state: the pressure from the volume ratio alone, with a constant bulk modulus.
#pragma once
#include <algorithm>
#include <cmath>

#include "materia/materials/params.hpp"

namespace materia::materials::eos {

/// Logarithmic linear EOS (the volumetric part of Hencky's model, e.g. Simo & Hughes 1998 sec. 9.2):
///   Kirchhoff pressure J p = -K ln J, so p = -K ln(J) / J (Pa), J = V / V0;
///   stored energy per reference volume U(J) = K/2 (ln J)^2, whose derivative gives exactly that p
///   (dU/dJ = -p), so the pdV work books into the stored energy without drift.
/// For small strains p = K (1 - J) + O((1 - J)^2).
struct Linear {
  static constexpr const char* name = "linear";
  static constexpr const char* summary = "p = -K ln(J) / J (K constant; p = K (1 - J) at small strain)";
  struct Params {
    Real bulk_modulus = 0;  ///< Pa, K
  };
  static constexpr Param<Params> params[] = {
      {"bulk_modulus", "Pa", "bulk modulus K", required, positive, &Params::bulk_modulus},
  };

  /// Pressure (Pa, positive in compression) at J.
  static Real pressure(const Params& p, Real J) { return -p.bulk_modulus * std::log(J) / J; }
  /// Stored energy per reference volume (J/m^3).
  static Real energy_density(const Params& p, Real J) {
    const Real lj = std::log(J);
    return Real(0.5) * p.bulk_modulus * lj * lj;
  }
  /// rho0 dp/drho = K (1 - ln J) (Pa), the EOS's share of rho0 c^2 (bounded below by 0).
  static Real rho0_c2(const Params& p, Real J) {
    return p.bulk_modulus * std::max(Real(1) - std::log(std::max(J, Real(1e-12))), Real(0));
  }
};

}  // namespace materia::materials::eos
