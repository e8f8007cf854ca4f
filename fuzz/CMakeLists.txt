# Fuzz targets: each is one LLVMFuzzerTestOneInput over a reader of untrusted input, with a
# seed corpus under corpus/<name>/.
#  - In the `fuzz` preset (clang, CHIARO_FUZZ=ON; `make fuzz`) they link libFuzzer with
#    ASan and UBSan for a coverage-guided search.
#  - In every other build they link replay_main.cpp, and CTest replays each corpus and
#    mutates it for a few seconds (Fuzz.<name>), so `make test` catches regressions.
set(chiaro_fuzz_targets ply gltf pfm hdr exr png camera_path cli_numbers)
set(chiaro_fuzz_libs_ply chiaro_scene)
set(chiaro_fuzz_libs_gltf chiaro_scene)
set(chiaro_fuzz_libs_pfm chiaro_io)
set(chiaro_fuzz_libs_hdr chiaro_io)
set(chiaro_fuzz_libs_exr chiaro_io)
set(chiaro_fuzz_libs_png chiaro_io)
set(chiaro_fuzz_libs_camera_path chiaro_scene)
set(chiaro_fuzz_libs_cli_numbers chiaro_io CLI11::CLI11)

set(all "")
foreach(t ${chiaro_fuzz_targets})
  set(sources fuzz_${t}.cpp)
  if(t MATCHES "^(pfm|hdr|exr|png)$")
    set(sources fuzz_image.cpp)
  endif()
  if(t STREQUAL "cli_numbers")
    list(APPEND sources ${PROJECT_SOURCE_DIR}/apps/chiaro/cli_util.cpp)
  endif()
  if(CHIARO_FUZZ)
    add_executable(fuzz_${t} ${sources})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} ${sources} replay_main.cpp)
  endif()
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/apps/chiaro)
  target_link_libraries(fuzz_${t} PRIVATE chiaro_options ${chiaro_fuzz_libs_${t}})
  if(t MATCHES "^(pfm|hdr|exr|png)$")
    target_compile_definitions(fuzz_${t} PRIVATE CHIARO_FUZZ_EXT=".${t}")
  endif()
  list(APPEND all fuzz_${t})
  if(CHIARO_BUILD_TESTS AND NOT CHIARO_FUZZ)
    add_test(NAME Fuzz.${t}
      COMMAND fuzz_${t} --seconds 3 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(Fuzz.${t} PROPERTIES TIMEOUT 300)
  endif()
endforeach()
add_custom_target(fuzz_targets DEPENDS ${all})
