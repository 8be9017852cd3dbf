cmake_minimum_required(VERSION 3.25)
project(nefsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(NEFSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NEFSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
# AVX2 and FMA when the build machine has them (the binary is built where it runs); not
# -march=native, whose AVX-512 paths trip GCC 12 false-positive warnings inside Eigen.
set(NEFSIM_ARCH "auto" CACHE STRING "Target CPU for -march (auto: x86-64-v3 when this CPU has AVX2 and FMA; empty: compiler default)")
set(NEFSIM_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(NEFSIM_BUILD_PYTHON "Build the Python package nefsim (pybind11; frontend/python)" ON)
option(NEFSIM_FUZZ "Build the libFuzzer targets (fuzz/; clang++ with NEFSIM_SANITIZE=address,undefined, as ./dev.sh fuzz does)" OFF)

# No FMA contraction and no fast-math: the same source gives the same bits whether or
# not the compiler vectorises a loop, which keeps runs reproducible across thread counts.
add_compile_options(-Wall -Wextra -ffp-contract=off)
# The static libraries go into the Python module (a shared object) as well as the executables.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# GCC 12 reports a false -Wrestrict inside std::string's operator+ at -O2 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(NEFSIM_ARCH STREQUAL "auto")
  set(NEFSIM_ARCH "")
  if(EXISTS /proc/cpuinfo)
    file(READ /proc/cpuinfo cpuinfo)
    if(cpuinfo MATCHES " avx2 " AND cpuinfo MATCHES " fma " AND cpuinfo MATCHES " bmi2 ")
      set(NEFSIM_ARCH "x86-64-v3")
    endif()
  endif()
endif()
if(NEFSIM_ARCH)
  add_compile_options(-march=${NEFSIM_ARCH})
endif()
message(STATUS "nefsim: -march=${NEFSIM_ARCH}")
if(NEFSIM_SANITIZE)
  add_compile_options(-fsanitize=${NEFSIM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${NEFSIM_SANITIZE})
endif()

# Precompiled Eigen (and GoogleTest for the tests): parsing Eigen costs about 2.5 s in every
# translation unit, most of a clean build's time on two cores.
# The libraries share nefsim_core's precompiled header (their flags are the same), so a
# clean build compiles it once instead of once per library.
option(NEFSIM_PCH "Precompile the Eigen and GoogleTest headers" ON)
function(nefsim_precompile target)
  if(NOT NEFSIM_PCH)
    return()
  endif()
  if(ARGN OR target STREQUAL "nefsim_core")
    target_precompile_headers(${target} PRIVATE <Eigen/Dense> <Eigen/SparseCore> <string> <vector> ${ARGN})
  else()
    target_precompile_headers(${target} REUSE_FROM nefsim_core)
  endif()
endfunction()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
# summary.json, map and sweep outputs (README "Dependencies" says why).
find_package(nlohmann_json 3.10 REQUIRED)

add_subdirectory(core)
add_subdirectory(models)
add_subdirectory(frontend)
add_subdirectory(backends)
add_subdirectory(run)
include(cmake/install.cmake)
if(NEFSIM_BUILD_PYTHON)
  add_subdirectory(frontend/python)
endif()


if(NEFSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NEFSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(NEFSIM_FUZZ)
  add_subdirectory(fuzz)
endif()
