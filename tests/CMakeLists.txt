find_package(GTest REQUIRED)
include(GoogleTest)

set(concur_unit_tests grasp exact filter ladder sector criterion forces certificate polygon float_reference io judge validate cgal_core critical)
foreach(t IN LISTS concur_unit_tests)
  add_executable(test_${t} test_${t}.cpp)
  target_include_directories(test_${t} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${t} PRIVATE concur::concur CGAL::CGAL PkgConfig::MPFR GTest::gtest_main)
  if(t STREQUAL "cgal_core")
    target_link_libraries(test_${t} PRIVATE CGAL::CGAL_Core)
  endif()
  target_compile_options(test_${t} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-frounding-math>)
  target_compile_definitions(test_${t} PRIVATE CONCUR_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  target_link_libraries(test_${t} PRIVATE nlohmann_json::nlohmann_json)
  gtest_discover_tests(test_${t} DISCOVERY_TIMEOUT 60)
endforeach()

if(CONCUR_BUILD_TOOLS)
  add_test(NAME cli_contract
           COMMAND ${CMAKE_COMMAND} -DCONCUR=$<TARGET_FILE:concur_cli> -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_contract.cmake)
endif()
if(CONCUR_BUILD_EXAMPLES AND CONCUR_BUILD_TOOLS)
  add_test(NAME example_paper_table
           COMMAND sh -c "$<TARGET_FILE:concur_cli> judge ${PROJECT_SOURCE_DIR}/examples/data/paper_ellipsoid.jsonl | $<TARGET_FILE:paper_table> > paper_table.txt && grep -q 'concur verdict: FALSE at Step 4' paper_table.txt")
  add_test(NAME example_degenerate_certificate COMMAND degenerate_certificate)
endif()

if(CONCUR_PACKAGE_TEST)
add_test(NAME cmake_package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
# concur by add_subdirectory: the library alone, no tcmalloc lookup, no
# build-type warning (it compiles the library again: a few minutes).
add_test(NAME cmake_subdirectory_consumer
         COMMAND ${CMAKE_COMMAND} -DCONCUR=${PROJECT_SOURCE_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer_subdir
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_subdir.cmake)
set_tests_properties(cmake_subdirectory_consumer PROPERTIES TIMEOUT 2400)
endif()

if(CONCUR_BUILD_TOOLS AND PYTHON_EXECUTABLE)
  # Validating float code: verdict files and the corpus float code reads
  # (the program only: it runs in the sanitizer builds too).
  add_test(NAME cli_validation
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/validation)
  set_tests_properties(cli_validation PROPERTIES ENVIRONMENT "CONCUR_CLI=$<TARGET_FILE:concur_cli>" TIMEOUT 900)
  # The critical friction coefficient from the command line (judge
  # --critical-mu, profile, generate --kind fc-tie).
  add_test(NAME cli_critical
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/critical)
  set_tests_properties(cli_critical PROPERTIES ENVIRONMENT "CONCUR_CLI=$<TARGET_FILE:concur_cli>" TIMEOUT 900)
  # The pyramid model against the face planes and the 6-D wrench test (exact rationals).
  add_test(NAME cli_pyramid
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/pyramid)
  set_tests_properties(cli_pyramid PROPERTIES ENVIRONMENT "CONCUR_CLI=$<TARGET_FILE:concur_cli>" TIMEOUT 900)
  # The concurrent polygon's certified area against exact shoelace areas (fractions).
  add_test(NAME cli_area COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/area)
  set_tests_properties(cli_area PROPERTIES ENVIRONMENT "CONCUR_CLI=$<TARGET_FILE:concur_cli>" TIMEOUT 900)
  # judge --certificate against the independent verifier (examples/verify_certificate.py).
  add_test(NAME cli_certificate
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/certificate)
  set_tests_properties(cli_certificate PROPERTIES ENVIRONMENT "CONCUR_CLI=$<TARGET_FILE:concur_cli>" TIMEOUT 900)
endif()
if(CONCUR_BUILD_PYTHON AND CONCUR_BUILD_TOOLS)
  add_test(NAME pytest COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CONCUR_CLI=$<TARGET_FILE:concur_cli>;CONCUR_BUILD_DIR=${PROJECT_BINARY_DIR}"
    TIMEOUT 900)
endif()

if(CONCUR_BUILD_PYTHON AND CONCUR_BUILD_TOOLS)
  # The Dask scale-out on a 2-worker LocalCluster, byte for byte the CLI's output.
  add_test(NAME dask_scaleout
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/scaleout)
  set_tests_properties(dask_scaleout PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CONCUR_CLI=$<TARGET_FILE:concur_cli>" TIMEOUT 900)
endif()

if(CONCUR_BUILD_EXAMPLES)
  add_test(NAME example_validate_float COMMAND validate_float 300 1)
  set_tests_properties(example_validate_float PROPERTIES PASS_REGULAR_EXPRESSION "force_closure +[0-9.]+%")
endif()

if(CONCUR_BUILD_TOOLS AND CONCUR_BUILD_PYTHON)
  # The reliability issue's probes against the program and the module.
  add_test(NAME cli_reliability
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/reliability)
  set_tests_properties(cli_reliability PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CONCUR_CLI=$<TARGET_FILE:concur_cli>" TIMEOUT 900)
endif()
if(CONCUR_BUILD_TOOLS)
  # The pictures of `concur draw`: XML, librsvg rendering, geometry.
  add_test(NAME draw_pictures
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/draw)
  set_tests_properties(draw_pictures PROPERTIES
    ENVIRONMENT "CONCUR_CLI=$<TARGET_FILE:concur_cli>;CONCUR_SOURCE=${PROJECT_SOURCE_DIR}" TIMEOUT 600)
endif()
