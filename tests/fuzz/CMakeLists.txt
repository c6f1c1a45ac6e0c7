# libFuzzer harnesses (clang only): configure a separate build with
#   CXX=clang++ cmake -S . -B build-fuzz -DCONCUR_BUILD_FUZZERS=ON
foreach(f fuzz_judge_line fuzz_api_doubles fuzz_shapes)
  add_executable(${f} ${f}.cpp)
  target_link_libraries(${f} PRIVATE concur::concur nlohmann_json::nlohmann_json)
  target_include_directories(${f} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${f} PRIVATE -fsanitize=fuzzer)
  target_link_options(${f} PRIVATE -fsanitize=fuzzer)
endforeach()
