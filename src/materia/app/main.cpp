// The `materia` executable: the double-precision command line, which hands single-precision
// scenes and benchmarks to the single-precision build (app/cli.cpp).
#include "materia/app/cli.hpp"

int main(int argc, char** argv) {
  return materia_cli_double(argc, argv);
}
