cmake_minimum_required(VERSION 3.20)
project(vbi VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Vehicle-bridge interaction dynamics: multibody vehicles on flexible multi-span beams")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(VBI_WERROR "Treat compiler warnings as errors" OFF)
option(VBI_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(VBI_BUILD_APPS "Build the vbi command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(VBI_BUILD_BENCH "Build the benchmarks (needs libbenchmark-dev)" ${PROJECT_IS_TOP_LEVEL})
# The sanitizer build's test sources at -O0 and without sanitizer instrumentation: a test TU is
# mostly GoogleTest macros and Eigen templates, and compiles in about half the instrumented -O1
# time. The library and the CLI, where the tests spend their time and the physics is, keep the
# preset's optimisation and instrumentation (ASan and UBSan work across mixed objects; Eigen's
# allocator must match, src/CMakeLists.txt). The debug
# preset turns it on.
option(VBI_TESTS_UNOPTIMISED "Compile the test sources at -O0 without sanitizers" OFF)

include(Deps)

add_library(vbi_warnings INTERFACE)
target_compile_options(vbi_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${VBI_WERROR}>:-Werror>)

add_subdirectory(src)

if(VBI_BUILD_APPS)
  find_package(CLI11 2 REQUIRED CONFIG)
  add_subdirectory(apps)
endif()

# The Python module `vbi` (apps/python; pybind11-dev, python3-dev). Debian's /usr/bin/python3
# unless told otherwise: a pyenv python3 earlier on PATH has no python3-numpy/matplotlib.
option(VBI_BUILD_PYTHON "Build the Python module vbi when Python 3 and pybind11 are found" ${PROJECT_IS_TOP_LEVEL})
if(VBI_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the vbi module and its tests")
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    find_package(pybind11 2.10 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    add_subdirectory(apps/python)
  else()
    message(STATUS "vbi: Python module skipped (needs Python 3 development files and pybind11: "
                   "apt-get install python3-dev pybind11-dev)")
  endif()
endif()

if(VBI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(VBI_BUILD_BENCH)
  find_package(benchmark 1.7 CONFIG QUIET)
  if(benchmark_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()

include(vbiInstall)
