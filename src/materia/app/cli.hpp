// The command line of each precision's build (app/cli.cpp), as plain functions outside the
// namespace, so that each build can call the other: main() calls the double one.
#pragma once

int materia_cli_double(int argc, char** argv);
int materia_cli_single(int argc, char** argv);
