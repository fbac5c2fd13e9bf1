# Coverage-guided fuzzing of the case loader, --set, --vary and the sweep-record reader (clang + libFuzzer), built
# with VBI_BUILD_FUZZ=ON by the "fuzz" preset; scripts/fuzz runs it with a time limit.
#
# The target links the loader's part of the library only: the sources below, a static library of
# their own, compiled with the fuzz preset's instrumentation. They are the link closure of
# load_case_from_string and BeamModel::build (37 of the library's ~80 files, about a third of its
# compile time): the dynamics (simulate/, integrate/, the rail check's runs) are never called by
# the loader and need no coverage build. A new dependency of the loader shows as an undefined
# symbol when this target links; add the file that defines it here.
set(VBI_LOADER_SOURCES
  beam/beam_model.cpp beam/element.cpp beam/modes.cpp beam/rigid_modes.cpp beam/spd_solver.cpp
  case/axle_file.cpp case/load_case.cpp case/multibody_reader.cpp case/profile_reader.cpp
  case/run_plan.cpp case/sweep_grid.cpp case/toml_reader.cpp case/vehicle_reader.cpp
  core/echo.cpp core/version.cpp
  loads/moving_load.cpp loads/moving_path.cpp loads/train.cpp
  mbd/constraints.cpp mbd/driving_profile.cpp mbd/dynamics.cpp mbd/generalized_force.cpp
  mbd/geometry.cpp mbd/kinematics.cpp mbd/mechanism_probe.cpp mbd/model.cpp
  output/atomic_file.cpp
  profile/defects.cpp profile/profile_csv.cpp profile/profile_spec.cpp profile/random_profile.cpp
  profile/sampled_profile.cpp profile/spectrum.cpp
  rail/damping.cpp rail/hslm.cpp
  units/quantity.cpp
  vehicle/builders.cpp)
list(TRANSFORM VBI_LOADER_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/src/)
add_library(vbi_loader_for_fuzz STATIC ${VBI_LOADER_SOURCES})
target_include_directories(vbi_loader_for_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(vbi_loader_for_fuzz PRIVATE VBI_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(vbi_loader_for_fuzz
  PUBLIC Eigen3::Eigen
  PRIVATE SuiteSparse::CHOLMOD tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json)

add_executable(vbi_case_loader_fuzz case_loader_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/apps/vbi/sweep_record.cpp ${PROJECT_SOURCE_DIR}/apps/vbi/sweep_plan.cpp)
target_include_directories(vbi_case_loader_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/apps/vbi)
target_link_libraries(vbi_case_loader_fuzz PRIVATE vbi_loader_for_fuzz fmt::fmt
  SuiteSparse::CHOLMOD tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_options(vbi_case_loader_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(vbi_case_loader_fuzz PRIVATE -fsanitize=fuzzer)
