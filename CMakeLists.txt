cmake_minimum_required(VERSION 3.25)
project(vsdm VERSION 0.1.0 LANGUAGES CXX)

# vsdm: certified volumetric mapping of organ meshes (the vSDM paper, with an
# exact-predicate geometry layer). See README.md and docs/.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VSDM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(VSDM_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(VSDM_BUILD_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
option(VSDM_BUILD_PYTHON "Build the Python module vsdm (python/; needs python3-pybind11, pybind11-dev)" ON)
# The Python module is a shared object holding the static libraries: they
# must be position-independent code.
if(VSDM_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# CGAL must never silently drop its own checks into nothing: we keep them as
# they are in Release (NDEBUG) and never rely on CGAL assertions for results.
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-add contraction: the inline orientation filter
# (kernel/exact/orientation_filter.h) uses CGAL's error bound, which holds
# for separately rounded products and sums.
add_compile_options(-ffp-contract=off)

# Generated version header, so the report names the exact tool version.
configure_file(${CMAKE_SOURCE_DIR}/cli/version.h.in ${CMAKE_BINARY_DIR}/generated/vsdm_version.h @ONLY)

add_subdirectory(kernel)
add_subdirectory(io)
add_subdirectory(mapping)
add_subdirectory(cli)

if(VSDM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(workflow)  # the cohort workflow (docs/cohorts.md)
endif()
if(VSDM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VSDM_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(VSDM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
