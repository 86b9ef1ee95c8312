// The command line of each precision's build (app/cli.cpp): main() calls the double one.
#pragma once
#include "materia/core/types.hpp"

namespace materia::f64::app {
int cli_main(int argc, char** argv);
}
namespace materia::f32::app {
int cli_main(int argc, char** argv);
}
