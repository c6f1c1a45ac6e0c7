# Installs the build tree's concur into a scratch prefix, builds the consumer
# project against it with find_package(concur), and runs it.
set(prefix ${OUT}/consumer-install)
set(build ${OUT}/consumer-build)
file(REMOVE_RECURSE ${prefix} ${build})
foreach(step
    "${CMAKE_COMMAND};--install;${BUILD};--prefix;${prefix};--component;devel"
    "${CMAKE_COMMAND};-S;${SRC};-B;${build};-DCMAKE_PREFIX_PATH=${prefix};-DCMAKE_BUILD_TYPE=Release"
    "${CMAKE_COMMAND};--build;${build}"
    "${build}/consumer")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${step}\n${out}\n${err}")
  endif()
endforeach()
message(STATUS "${out}")
