find_package(benchmark REQUIRED)
add_executable(bench_judge bench_judge.cpp)
target_link_libraries(bench_judge PRIVATE concur::concur benchmark::benchmark ${concur_program_libs})
