// Basic scalar and index types shared by every module, and the precision of the build.
//
// The library is compiled twice: in double precision (the default) and, with MATERIA_SINGLE, in
// single precision. The single build is also compiled with -Dmateria=materia_f32 (CMakeLists.txt),
// so its symbols live in namespace materia_f32 and both builds link into one executable; the
// command line (app/cli.cpp) hands a single-precision scene or benchmark to the single build.
#pragma once
#include <cstddef>
#include <cstdint>

namespace materia {

#ifdef MATERIA_SINGLE
/// Floating-point type of all physical fields (SI units): single precision in this build.
using Real = float;
inline constexpr const char* precision_name = "single";
#else
/// Floating-point type of all physical fields (SI units): double precision in this build.
using Real = double;
inline constexpr const char* precision_name = "double";
#endif
/// Index of a particle or a grid node.
using Index = std::int64_t;

}  // namespace materia

/// Before a loop the compiler must not vectorise (clang; g++ 12 has no such pragma and is left to
/// its cost model).
#if defined(__clang__)
#define MATERIA_SCALAR_LOOP _Pragma("clang loop vectorize(disable)")
#else
#define MATERIA_SCALAR_LOOP
#endif
