# Install the built tree into a scratch prefix, then configure, build and run a consumer.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${VBI_BUILD_DIR}" --prefix "${WORK_DIR}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
# Each project is compiled like vbi itself (a sanitizer build needs the runtime first), then
# every program it names is run and must return 0.
function(build_and_run source build)
  execute_process(COMMAND ${CMAKE_COMMAND} -S "${source}" -B "${build}" -G Ninja
                          "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix" "-DCMAKE_CXX_FLAGS=${CONSUMER_CXX_FLAGS}"
                          "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_LINKER_FLAGS}" RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "configuring ${source} failed: ${rc}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build "${build}" RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "building ${source} failed: ${rc}")
  endif()
  foreach(program IN LISTS ARGN)
    execute_process(COMMAND "${build}/${program}" RESULT_VARIABLE rc)
    if(rc)
      message(FATAL_ERROR "${program} returned ${rc}")
    endif()
  endforeach()
endfunction()
build_and_run("${CONSUMER_SOURCE_DIR}" "${WORK_DIR}/build" consumer)
if(EXAMPLES_SOURCE_DIR)
  build_and_run("${EXAMPLES_SOURCE_DIR}" "${WORK_DIR}/examples" moving_load_in_code sprung_mass_in_code)
endif()
