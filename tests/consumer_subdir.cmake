# Configures and builds tests/consumer_subdir (concur by add_subdirectory)
# with no build type and no tcmalloc lookup, then runs its program.
set(build ${OUT}/consumer-subdir-build)
file(REMOVE_RECURSE ${build})
foreach(step
    "${CMAKE_COMMAND};-S;${SRC};-B;${build};-DCONCUR_SOURCE_DIR=${CONCUR};-DCONCUR_USE_TCMALLOC=ON"
    "${CMAKE_COMMAND};--build;${build};-j2"
    "${build}/consumer")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${step}\n${out}\n${err}")
  endif()
  if(step MATCHES "-S;" AND (err MATCHES "CMAKE_BUILD_TYPE" OR out MATCHES "tcmalloc"))
    message(FATAL_ERROR "configuring a subproject: a build-type warning or a tcmalloc lookup\n${out}\n${err}")
  endif()
endforeach()
message(STATUS "${out}")
