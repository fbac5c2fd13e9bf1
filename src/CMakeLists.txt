# One library, vbi::vbi. Each room (units, case, beam, integrate, ...) is a folder here,
# mirrored in include/vbi/ and tests/.
file(GLOB VBI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
# Shared by default; static for the pip build (pyproject.toml), which links it into the module.
option(VBI_STATIC_LIBRARY "Build libvbi as a static library" OFF)
if(VBI_STATIC_LIBRARY)
  add_library(vbi STATIC ${VBI_SOURCES})
else()
  add_library(vbi SHARED ${VBI_SOURCES})
endif()
add_library(vbi::vbi ALIAS vbi)
target_include_directories(vbi PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(vbi PUBLIC cxx_std_20)
# With VBI_TESTS_UNOPTIMISED the tests are compiled without ASan and the library with it. Eigen
# picks its allocator by __SANITIZE_ADDRESS__ (Memory.h: its own aligned malloc under ASan, the
# system's otherwise), and a matrix allocated on one side and freed on the other aborts; so every
# target that shares Eigen objects with libvbi takes one choice from its interface.
if(VBI_TESTS_UNOPTIMISED)
  target_compile_definitions(vbi PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=0)
endif()
target_compile_definitions(vbi PRIVATE VBI_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(vbi
  PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:vbi_warnings>
          SUNDIALS::cvode SUNDIALS::ida SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
          SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsoldense SUNDIALS::sunlinsolklu
          SUNDIALS::sunnonlinsolnewton SUNDIALS::sunnonlinsolfixedpoint
          SuiteSparse::CHOLMOD SuiteSparse::KLU tomlplusplus::tomlplusplus fmt::fmt
          nlohmann_json::nlohmann_json hdf5::hdf5 hdf5::hdf5_hl)
set_target_properties(vbi PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON)
# Start-up cost of every vbi process (a sweep point is a few hundred microseconds, so it shows):
# inline functions and templates (Eigen's, mostly) are not exported, and calls inside the
# library bind to its own definitions, which leaves the dynamic loader far fewer symbols.
target_compile_options(vbi PRIVATE -fvisibility-inlines-hidden)
# Eigen, fmt and the standard headers every source file reads, parsed once per build instead of
# once per file (a precompiled header: about 1.5 s of each file's compile).
target_precompile_headers(vbi PRIVATE <Eigen/Dense> <Eigen/SparseCore> <fmt/format.h> <string> <vector>
  <memory> <optional> <functional> <algorithm> <cmath>)
target_link_options(vbi PRIVATE -Wl,-Bsymbolic-functions)
