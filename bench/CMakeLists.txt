add_executable(chiaro_bench chiaro_bench.cpp)
target_link_libraries(chiaro_bench PRIVATE chiaro_tonemap chiaro_io benchmark::benchmark)
