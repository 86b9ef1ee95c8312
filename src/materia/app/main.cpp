// The `materia` executable: the double-precision command line, which hands single-precision
// scenes and benchmarks to the single-precision build (app/cli.cpp).
#include "materia/app/cli.hpp"
#include "materia/app/threads.hpp"

int main(int argc, char** argv) {
  materia::app::choose_wait_policy(argc, argv);  // may execute materia again (app/threads.hpp)
  return materia_cli_double(argc, argv);
}
