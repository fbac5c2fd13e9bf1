# vbi as a C++ library: examples that build models in code (no TOML), run them and read the
# results. A project of its own, built against the installed package:
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=<vbi install prefix>
#   cmake --build build/examples && build/examples/moving_load_in_code
# ctest builds and runs both (InstalledPackageBuildsTheExamples).
cmake_minimum_required(VERSION 3.20)
project(vbi_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(vbi REQUIRED CONFIG)
foreach(example moving_load_in_code sprung_mass_in_code)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE vbi::vbi)
endforeach()
