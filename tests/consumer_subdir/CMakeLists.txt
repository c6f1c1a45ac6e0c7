# A project that builds concur as a subproject (add_subdirectory) and links
# it: no find_package, no install (the other packaging test).  concur then
# builds only the library (no tests, tools, examples, benchmarks or Python
# module), needs no tcmalloc and leaves the build type to this project.
cmake_minimum_required(VERSION 3.22...3.25)
project(concur_subdir_consumer LANGUAGES CXX)
add_subdirectory(${CONCUR_SOURCE_DIR} concur)
add_executable(consumer ${CMAKE_CURRENT_SOURCE_DIR}/../consumer/main.cpp)
target_link_libraries(consumer PRIVATE concur::concur)  # the alias, as from the package
foreach(t concur_cli _concur test_judge bench_judge)
  if(TARGET ${t})
    message(FATAL_ERROR "concur as a subproject defined ${t}")
  endif()
endforeach()
