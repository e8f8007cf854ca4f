add_executable(chiaro main.cpp)
target_link_libraries(chiaro PRIVATE chiaro_tonemap chiaro_io CLI11::CLI11)
