// Deterministic reductions: partial results computed in parallel, one per piece of work (a grid
// block, a particle bin), then combined in the pieces' order, so that a sum never depends on the
// thread count (and, once the pieces are global blocks in key order, not on the rank count).
#pragma once
#include <cstddef>
#include <vector>

#include "materia/parallel/exec.hpp"

namespace materia::parallel {

/// combine(total, partial(i)) for i = 0, 1, ..., n - 1 in that order, starting from `total`, with
/// every partial(i) computed in parallel first. Returns the total.
template <class T, class Partial, class Combine>
T ordered_reduce(std::size_t n, T total, Partial&& partial, Combine&& combine) {
  std::vector<T> parts(n);
  for_each(static_cast<std::ptrdiff_t>(n),
           [&](std::ptrdiff_t i) { parts[static_cast<std::size_t>(i)] = partial(static_cast<std::size_t>(i)); });
  for (const T& p : parts) combine(total, p);
  return total;
}

}  // namespace materia::parallel
