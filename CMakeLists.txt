cmake_minimum_required(VERSION 3.25)
project(materia VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MATERIA_TESTS "Build the unit tests" ON)
option(MATERIA_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(MATERIA_NATIVE "Optimise for this machine's CPU (-march=native: AVX-512/AVX2 and FMA where present)" ON)
# Results are bitwise the same for any thread count with one build; a build with another
# MATERIA_NATIVE setting (or on another CPU) rounds differently (fused multiply-adds).
set(MATERIA_NATIVE_FLAGS -march=native -ffp-contract=fast)
if(MATERIA_NATIVE)
  add_compile_options(${MATERIA_NATIVE_FLAGS})
endif()
# No code reads errno after a math call or the floating-point exception flags, so neither needs to
# be kept: this lets the compiler vectorise std::floor (binning, the weights) and inline sqrt. The
# results are the same bit for bit (IEEE arithmetic, NaN and infinity unchanged); the gain is in
# docs/performance.md#math-flags.
set(MATERIA_MATH_FLAGS -fno-math-errno -fno-trapping-math)
add_compile_options(${MATERIA_MATH_FLAGS})

find_package(OpenMP REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)

set(MATERIA_WARNINGS -Wall -Wextra -Werror -Wno-unknown-pragmas)

# Build facts for --version and run.json.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE MATERIA_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MATERIA_GIT_COMMIT)
  set(MATERIA_GIT_COMMIT "unknown")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(MATERIA_COMPILER_FLAGS "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}")
if(MATERIA_NATIVE)
  list(JOIN MATERIA_NATIVE_FLAGS " " _flags)
  string(APPEND MATERIA_COMPILER_FLAGS " ${_flags}")
endif()
list(JOIN MATERIA_MATH_FLAGS " " _flags)
string(APPEND MATERIA_COMPILER_FLAGS " ${_flags}")
string(STRIP "${MATERIA_COMPILER_FLAGS}" MATERIA_COMPILER_FLAGS)
configure_file(src/materia/build_info.hpp.in ${CMAKE_BINARY_DIR}/generated/materia/build_info.hpp @ONLY)

# The library in double precision (materia_lib) and in single precision (materia_lib_f32, with
# MATERIA_SINGLE, and namespace materia renamed materia_f32 so both link into one executable):
# see src/materia/core/types.hpp. Tests link the double one.
set(MATERIA_SOURCES
  src/materia/scene/expression.cpp
  src/materia/scene/geometry.cpp
  src/materia/scene/suggest.cpp
  src/materia/scene/reader.cpp
  src/materia/scene/material_catalog.cpp
  src/materia/scene/material_presets.cpp
  src/materia/scene/overrides.cpp
  src/materia/scene/load.cpp
  src/materia/scene/contact_reader.cpp
  src/materia/scene/stl.cpp
  src/materia/io/files.cpp
  src/materia/io/output_directory.cpp
  src/materia/app/console.cpp
  src/materia/app/memory.cpp
  src/materia/app/run_bounds.cpp
  src/materia/app/list.cpp
  src/materia/app/bench.cpp
  src/materia/app/run_1d.cpp
  src/materia/app/run_2d.cpp
  src/materia/app/run_3d.cpp
  src/materia/app/cli.cpp
  src/materia/app/threads.cpp
)
# glibc's vector math library (libc6-dev): the stress update takes ln J of 8 particles per call.
find_library(MATERIA_LIBMVEC mvec)
foreach(lib materia_lib materia_lib_f32)
  add_library(${lib} STATIC ${MATERIA_SOURCES})
  if(MATERIA_LIBMVEC)
    target_link_libraries(${lib} PUBLIC ${MATERIA_LIBMVEC})
  else()
    target_compile_definitions(${lib} PUBLIC MATERIA_NO_LIBMVEC)
  endif()
  target_include_directories(${lib} PUBLIC src ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${lib} PUBLIC OpenMP::OpenMP_CXX PkgConfig::TOMLPP PkgConfig::MUPARSER CLI11::CLI11)
  target_compile_options(${lib} PRIVATE ${MATERIA_WARNINGS})
  if(MATERIA_SANITIZE)
    target_compile_options(${lib} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${lib} PUBLIC -fsanitize=address,undefined)
  endif()
endforeach()
target_compile_definitions(materia_lib_f32 PRIVATE MATERIA_SINGLE materia=materia_f32)


add_executable(materia src/materia/app/main.cpp)
target_link_libraries(materia PRIVATE materia_lib materia_lib_f32)
target_compile_options(materia PRIVATE ${MATERIA_WARNINGS})
install(TARGETS materia RUNTIME DESTINATION bin)

if(MATERIA_TESTS)
  enable_testing()
  # Every test runs single-threaded unless it asks for threads itself (`--threads N`): ctest -j
  # runs as many tests at once as there are cores, and two-thread runs side by side on two cores
  # spend their time in OpenMP barriers waiting for a descheduled thread (a CI run of two such
  # tests took 45x their time alone). The thread-count tests reserve both cores (PROCESSORS 2).
  set(MATERIA_TEST_ENV OMP_NUM_THREADS=1)
  add_subdirectory(tests)
  add_subdirectory(examples)
  add_subdirectory(verification)
endif()
