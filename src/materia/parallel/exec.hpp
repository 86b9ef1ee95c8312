// The parallel layer: every loop that runs on several threads goes through these, so that the
// physics headers hold no OpenMP (and a distributed or GPU backend replaces one file). Each loop's
// iterations must be independent, or their results combined in an order fixed by the data (blocks,
// bins, particle indices), never by the thread count: see docs/design/determinism.md.
#pragma once
#include <omp.h>

#include <algorithm>

namespace materia::parallel {

/// The most threads a parallel loop may use.
inline int max_threads() {
  return omp_get_max_threads();
}

/// The calling thread's index in its parallel loop, 0 .. max_threads() - 1 (0 outside a loop).
inline int thread_index() {
  return omp_get_thread_num();
}

/// fn(i) for every i in [0, n), the range split evenly between the threads.
template <class I, class Fn>
void for_each(I n, Fn&& fn) {
#pragma omp parallel for schedule(static)
  for (I i = 0; i < n; ++i) fn(i);
}

/// fn(i) for every i in [0, n), handed out `chunk` at a time (iterations of uneven cost).
template <class I, class Fn>
void for_each_balanced(I n, int chunk, Fn&& fn) {
#pragma omp parallel for schedule(dynamic, chunk)
  for (I i = 0; i < n; ++i) fn(i);
}

/// The smallest of `init` and fn(i) over i in [0, n) (the first failing index of a pass), the range
/// split evenly.
template <class I, class T, class Fn>
T min_over(I n, T init, Fn&& fn) {
  T m = init;
#pragma omp parallel for schedule(static) reduction(min : m)
  for (I i = 0; i < n; ++i) m = std::min(m, fn(i));
  return m;
}

/// min_over with the iterations handed out `chunk` at a time.
template <class I, class T, class Fn>
T min_over_balanced(I n, int chunk, T init, Fn&& fn) {
  T m = init;
#pragma omp parallel for schedule(dynamic, chunk) reduction(min : m)
  for (I i = 0; i < n; ++i) m = std::min(m, fn(i));
  return m;
}

}  // namespace materia::parallel
