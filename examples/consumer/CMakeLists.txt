# A project outside the chiaro tree that uses the installed package:
#   cmake --install build/release --prefix PREFIX
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/consumer
cmake_minimum_required(VERSION 3.25)
project(chiaro_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(chiaro REQUIRED)

add_executable(tonemap_exr tonemap_exr.cpp)
target_link_libraries(tonemap_exr PRIVATE chiaro::tonemap)

add_executable(bake_ao bake_ao.cpp)
target_link_libraries(bake_ao PRIVATE chiaro::ao)
