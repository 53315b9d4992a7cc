cmake_minimum_required(VERSION 3.25)
project(densa VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DENSA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DENSA_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(DENSA_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(DENSA_SANITIZE "" CACHE STRING "Sanitizers: '', 'address;undefined' or 'thread'")
# x86-64-v2 (SSE4.2, 2009+) inlines floor/round in the kernels; 'native' for the build machine,
# empty for the compiler default.
set(DENSA_ARCH "x86-64-v2" CACHE STRING "Value for -march (empty: compiler default)")
if(DENSA_ARCH)
  add_compile_options(-march=${DENSA_ARCH})
endif()
# No fused multiply-adds the source does not write: with FMA (-march=native, x86-64-v3) the
# compiler would otherwise fuse a product into a sum in one code path and not in another (the
# pair forces added to per-particle sums, or stored as records), and the bitwise equality of
# 1 and 2 threads, with and without the pair detail, would depend on its choices.
add_compile_options(-ffp-contract=off)

# Warnings on for our own code; third-party headers come in as SYSTEM includes.
add_library(densa_warnings INTERFACE)
target_compile_options(densa_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)

if(DENSA_SANITIZE)
  string(REPLACE ";" "," _san "${DENSA_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
endif()
# Fuzzing (fuzz/, docs/reliability.md): clang only; the libraries get coverage instrumentation,
# the fuzz targets link libFuzzer's main.
if(DENSA_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel
  FiltersCore FiltersSources FiltersGeneral RenderingCore RenderingOpenGL2 RenderingFreeType
  RenderingAnnotation IOImage IOXML IOCore)

add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(app)

if(DENSA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DENSA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(DENSA_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
