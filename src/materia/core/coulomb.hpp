// Coulomb's friction law, once for every place that applies it: multi-field contact
// (contact/contact_law.hpp), the grid collider of mesh obstacles (boundary/obstacle.hpp) and the
// friction of penalty obstacles (boundary/penalty.hpp). In core because both contact and boundary
// use it and neither may include the other (ARCHITECTURE.md, modules).
#pragma once
#include "materia/core/types.hpp"

namespace materia {

/// The share of a tangential slip of speed `slip` that friction removes in one step, given the
/// friction bound `bound` = mu |normal velocity change| (same units; infinite for stick):
/// all of it (stick) when slip <= bound, else bound / slip (the slip is reduced by the bound).
inline Real coulomb_share(Real slip, Real bound) {
  return slip <= bound ? Real(1) : bound / slip;
}

}  // namespace materia
