# 3.22: Ubuntu 22.04 / ROS 2 Humble; policies up to 3.25 where the CMake has them.
cmake_minimum_required(VERSION 3.22...3.25)
project(concur VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(concur_top_level OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(concur_top_level ON)
endif()
# Release by default when concur is the project built; as a subproject the
# parent's choice stands.
if(concur_top_level AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(CONCUR_BUILD_TESTS "Build the GoogleTest suite" ${concur_top_level})
option(CONCUR_BUILD_TOOLS "Build the concur command-line program" ${concur_top_level})
option(CONCUR_BUILD_EXAMPLES "Build the examples" ${concur_top_level})
option(CONCUR_BUILD_BENCHMARKS "Build the benchmarks" ${concur_top_level})
option(CONCUR_BUILD_PYTHON "Build the Python module (pybind11)" ${concur_top_level})
option(CONCUR_BUILD_FUZZERS "Build the libFuzzer harnesses (clang)" OFF)
option(CONCUR_PACKAGE_TEST "Test the installed CMake package with a consumer project" ON)
if(CONCUR_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage feedback from the library too
endif()
set(CONCUR_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
if(CONCUR_SANITIZE)
  # vptr is off: CGAL's arrangement iterators downcast list nodes in a way
  # UBSan's vptr check flags (inside CGAL, not concur).
  add_compile_options(-fsanitize=${CONCUR_SANITIZE} -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CONCUR_SANITIZE})
endif()

# CGAL warns when the build type is empty; concur's use of CGAL is private,
# so as a subproject the parent's (perhaps empty) choice is not CGAL's to
# question.  A parent that wants the warning sets the variable FALSE first.
if(NOT concur_top_level AND NOT DEFINED CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE)
  set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE CACHE BOOL "concur: no CGAL build-type warning in a parent project")
endif()
find_package(CGAL REQUIRED COMPONENTS Core)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
find_package(nlohmann_json 3.10 REQUIRED)

# The Boolean polygon (CGAL arrangements, CORE numbers) allocates heavily; the
# programs concur builds link tcmalloc, which halves judge's time.  The library
# itself leaves the allocator to its user.
# Looked up only when a program is built; without it the programs use the
# default allocator (a warning says so).
option(CONCUR_USE_TCMALLOC "Link the concur programs with tcmalloc_minimal" ON)
set(concur_program_libs "")
if(CONCUR_USE_TCMALLOC AND (CONCUR_BUILD_TOOLS OR CONCUR_BUILD_EXAMPLES OR CONCUR_BUILD_BENCHMARKS))
  pkg_check_modules(TCMALLOC IMPORTED_TARGET libtcmalloc_minimal)
  if(TCMALLOC_FOUND)
    set(concur_program_libs PkgConfig::TCMALLOC)
  else()
    message(WARNING "concur: tcmalloc_minimal not found (libgoogle-perftools-dev): the programs use the default "
                    "allocator, and the Boolean polygon takes about twice as long")
  endif()
endif()

add_library(concur
  src/grasp.cpp
  src/sector.cpp
  src/criterion.cpp
  src/judge.cpp
  src/draw.cpp
  src/forces.cpp
  src/printed_forces.cpp
  src/canonical_witness.cpp
  src/certificate.cpp
  src/polygon.cpp
  src/area.cpp
  src/halfplane.cpp
  src/explain.cpp
  src/prepared.cpp
  src/polygon_cgal.cpp
  src/float_reference.cpp
  src/validate.cpp
  src/generate.cpp
  src/critical_friction.cpp
  src/critical_value.cpp
  src/critical_events.cpp
  src/io_read.cpp
  src/io_write.cpp
  src/io_critical.cpp
  src/io_stream.cpp
  src/float_adapter.cpp
  src/json_line.cpp
  src/exact/field.cpp
  src/exact/ladder.cpp
  src/exact/dw_frame.cpp
  src/exact/dw_atan.cpp
  src/exact/angles.cpp
  src/exact/planar.cpp
  src/exact/planar_lazy.cpp
  src/exact/pyramid.cpp
  src/exact/oracle.cpp
  src/exact/embedding.cpp
  src/exact/roots.cpp
  src/exact/polynomial.cpp)
add_library(concur::concur ALIAS concur)
set_target_properties(concur PROPERTIES POSITION_INDEPENDENT_CODE ON)  # also linked into the Python module
# The version, from project(VERSION) above: include/concur/version.hpp.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/concur/version.hpp @ONLY)
target_include_directories(concur
  PUBLIC  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
          $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_features(concur PUBLIC cxx_std_17)
find_package(Threads REQUIRED)
target_link_libraries(concur
  PUBLIC  PkgConfig::GMPXX Threads::Threads
  PRIVATE CGAL::CGAL CGAL::CGAL_Core PkgConfig::MPFR nlohmann_json::nlohmann_json)
# Interval arithmetic changes the rounding mode: keep GCC from folding across it.
target_compile_options(concur PRIVATE $<$<CXX_COMPILER_ID:GNU>:-frounding-math> -Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # clang has no -frounding-math guarantee in version 14; CGAL's interval code
  # protects itself with volatile barriers (CGAL_IA_FORCE_TO_DOUBLE).
  target_compile_options(concur PRIVATE -ffp-model=strict)
endif()

# The CMake package: find_package(concur) gives concur::concur.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(concur PROPERTIES EXPORT_NAME concur)
install(TARGETS concur EXPORT concurTargets COMPONENT devel
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/concur DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
install(FILES ${PROJECT_BINARY_DIR}/include/concur/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/concur
        COMPONENT devel)
install(EXPORT concurTargets NAMESPACE concur:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concur COMPONENT devel)
configure_package_config_file(cmake/concurConfig.cmake.in ${PROJECT_BINARY_DIR}/concurConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concur)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/concurConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/concurConfig.cmake ${PROJECT_BINARY_DIR}/concurConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concur COMPONENT devel)

if(CONCUR_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  add_executable(concur_cli tools/concur.cpp)
  set_target_properties(concur_cli PROPERTIES OUTPUT_NAME concur)
  target_link_libraries(concur_cli PRIVATE concur CLI11::CLI11 nlohmann_json::nlohmann_json ${concur_program_libs})
  install(TARGETS concur_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
endif()

# The Python interpreter (the module, the Python-driven tests): found with
# FindPython3, -DPython3_EXECUTABLE=... to choose one.  When none is chosen,
# Debian's /usr/bin/python3 (where python3-numpy and friends are) is
# preferred to whatever python3 comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND DEFINED PYTHON_EXECUTABLE)
  set(Python3_EXECUTABLE ${PYTHON_EXECUTABLE})  # the older spelling still works
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
if(CONCUR_BUILD_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
else()
  find_package(Python3 COMPONENTS Interpreter)
endif()
if(Python3_Interpreter_FOUND)
  set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})  # the tests' runner, and pybind11's
endif()

if(CONCUR_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)  # pybind11 takes the Python3 found above
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_concur python/bindings.cpp)
  target_link_libraries(_concur PRIVATE concur)
  set_target_properties(_concur PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/concur)
  configure_file(python/concur/__init__.py ${PROJECT_BINARY_DIR}/python/concur/__init__.py COPYONLY)
  configure_file(python/concur/__init__.pyi ${PROJECT_BINARY_DIR}/python/concur/__init__.pyi COPYONLY)
  configure_file(python/concur/py.typed ${PROJECT_BINARY_DIR}/python/concur/py.typed COPYONLY)
  # cmake --install puts the package into the interpreter's site-packages,
  # taken relative to its prefix (so that --prefix moves it along): a venv's
  # lib/python3.X/site-packages stays itself under the venv; Debian's
  # /usr/lib/python3/dist-packages becomes PREFIX/lib/python3.X/dist-packages.
  if(NOT DEFINED CONCUR_PYTHON_INSTALL_DIR)
    execute_process(
      COMMAND ${Python3_EXECUTABLE} -c
              "import os, sys; print(os.path.relpath(os.path.realpath(sys.argv[1]), os.path.realpath(sys.prefix)))"
              ${Python3_SITEARCH}
      OUTPUT_VARIABLE concur_site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE concur_site_rc)
    if(NOT concur_site_rc EQUAL 0 OR concur_site MATCHES "^\\.\\.")
      set(concur_site lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
    elseif(concur_site STREQUAL "lib/python3/dist-packages")
      # Debian's: PREFIX/lib/python3.X/dist-packages is on its path for /usr
      # and /usr/local alike, PREFIX/lib/python3/dist-packages only for /usr.
      set(concur_site lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
    endif()
    set(CONCUR_PYTHON_INSTALL_DIR ${concur_site} CACHE STRING
        "Where cmake --install puts the concur Python package, relative to the install prefix")
  endif()
  install(TARGETS _concur LIBRARY DESTINATION ${CONCUR_PYTHON_INSTALL_DIR}/concur COMPONENT python)
  install(FILES python/concur/__init__.py python/concur/__init__.pyi python/concur/py.typed
          DESTINATION ${CONCUR_PYTHON_INSTALL_DIR}/concur COMPONENT python)
endif()

if(CONCUR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(CONCUR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(CONCUR_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(CONCUR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
