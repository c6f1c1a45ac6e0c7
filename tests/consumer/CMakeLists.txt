# A project that uses an installed concur through find_package (the packaging test).
cmake_minimum_required(VERSION 3.22...3.25)
project(concur_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(concur 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE concur::concur)
