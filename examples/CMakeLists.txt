add_executable(paper_table paper_table.cpp)
target_link_libraries(paper_table PRIVATE nlohmann_json::nlohmann_json)

add_executable(degenerate_certificate degenerate_certificate.cpp)
target_link_libraries(degenerate_certificate PRIVATE concur::concur)

add_executable(validate_float validate_float.cpp)
target_link_libraries(validate_float PRIVATE concur::concur ${concur_program_libs})
