// The run loop and check report instantiated for 3D, every shape function.
#include "materia/app/bench.hpp"
#include "materia/app/bench_runner.hpp"
#include "materia/app/runner.hpp"

namespace materia::app {

int run_scene_3d(const scene::Scene& s, const RunOptions& o) {
  return run_dimension<3>(s, o);
}
int check_scene_3d(const scene::Scene& s) {
  return check_dimension<3>(s);
}

BenchResult bench_scene_3d(const scene::Scene& s, long steps) {
  return bench_dimension<3>(s, steps);
}

}  // namespace materia::app
