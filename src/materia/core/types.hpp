// Basic scalar and index types shared by every module, and the precision of the build.
//
// The library is compiled twice: in double precision (the default) and with MATERIA_SINGLE in
// single precision. Everything lives in the inline namespace materia::f64 or materia::f32, so
// both builds link into one executable and `materia::X` names the build's own precision; the
// command line (app/cli.cpp) hands a single-precision scene or benchmark to materia::f32.
#pragma once
#include <cstddef>
#include <cstdint>

#ifdef MATERIA_SINGLE
#define MATERIA_NS f32
namespace materia {
inline namespace f32 {}
namespace f64 {}
}  // namespace materia
#else
#define MATERIA_NS f64
namespace materia {
inline namespace f64 {}
namespace f32 {}
}  // namespace materia
#endif

namespace materia::inline MATERIA_NS {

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

}  // namespace materia::inline MATERIA_NS
