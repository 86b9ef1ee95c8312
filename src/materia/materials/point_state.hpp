// The per-particle state a material model reads and writes in its stress update.
#pragma once
#include "materia/core/vec.hpp"

namespace materia::materials {

/// Borrowed view of one particle's material state for the stress update.
template <int D>
struct PointState {
  const Mat<D>& F;          ///< deformation gradient, already advanced to the end of the step
  const Mat<D>& L;          ///< velocity gradient (1/s) over the step
  Real volume0;             ///< m^3, reference volume
  Mat<D>& stress;           ///< Pa, Cauchy stress: in at the start of the step, out at its end
  Real& strain_energy;      ///< J, V0 W (stored energy of the particle)
  Real& dissipated_energy;  ///< J, accumulated dissipation of the particle
};

}  // namespace materia::materials
