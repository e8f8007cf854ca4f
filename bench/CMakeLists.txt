add_executable(chiaro_bench chiaro_bench.cpp)
target_link_libraries(chiaro_bench PRIVATE chiaro_tonemap chiaro_io PNG::PNG benchmark::benchmark)

add_executable(ao_bench ao_bench.cpp)
target_link_libraries(ao_bench PRIVATE chiaro_ao benchmark::benchmark)

add_executable(env_bench env_bench.cpp)
target_link_libraries(env_bench PRIVATE chiaro_env benchmark::benchmark)

# The viewer's ImGui overlay on a headless context (bench/gpu-check.sh runs it on a GPU).
add_executable(overlay_bench overlay_bench.cpp)
target_link_libraries(overlay_bench PRIVATE chiaro_gpu chiaro_imgui_gl)

# HDR texel encodings at 4K against memcpy of their bytes.
add_executable(hdr_bench hdr_bench.cpp)
target_link_libraries(hdr_bench PRIVATE chiaro_hdr benchmark::benchmark TBB::tbb)

# Flying Edges and the NRRD reader against memcpy and zlib (bench/volume.sh: next to VTK).
add_executable(volume_bench volume_bench.cpp)
target_link_libraries(volume_bench PRIVATE chiaro_volume ZLIB::ZLIB nlohmann_json::nlohmann_json TBB::tbb)
