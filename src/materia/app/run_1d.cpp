// The run loop and check report instantiated for 1D, every shape function.
#include "materia/app/runner.hpp"

namespace materia::app {

int run_scene_1d(const scene::Scene& s, const RunOptions& o) {
  return run_dimension<1>(s, o);
}
int check_scene_1d(const scene::Scene& s) {
  return check_dimension<1>(s);
}

}  // namespace materia::app
