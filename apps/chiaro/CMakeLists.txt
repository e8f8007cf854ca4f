add_executable(chiaro main.cpp cli_util.cpp batch_cli.cpp tonemap_options.cpp info_command.cpp
  operators_command.cpp tonemap_command.cpp compare_command.cpp ao_command.cpp ao_eval_command.cpp
  render_command.cpp render_setup.cpp ssao_options.cpp env_command.cpp view_command.cpp
  formats_command.cpp glare_command.cpp flip_command.cpp prt_command.cpp mesh_argument.cpp
  ao_animate_command.cpp shadow_command.cpp volume_command.cpp)
target_link_libraries(chiaro PRIVATE chiaro_tonemap chiaro_metrics chiaro_hdr chiaro_ao chiaro_env chiaro_render chiaro_io chiaro_volume
  chiaro_viewer CLI11::CLI11)
# Run from a build folder, the viewer's hot reload reads the source tree's shaders.
target_compile_definitions(chiaro PRIVATE CHIARO_SOURCE_SHADERS="${PROJECT_SOURCE_DIR}/shaders"
  CHIARO_BUILD_DIR="${CMAKE_BINARY_DIR}")
install(TARGETS chiaro RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(CHIARO_BUILD_TESTS)
  add_executable(cli_test cli_test.cpp ao_cli_test.cpp output_cli_test.cpp env_cli_test.cpp
    hdr_cli_test.cpp batch_cli_test.cpp object_ao_cli_test.cpp volume_cli_test.cpp)
  target_link_libraries(cli_test PRIVATE chiaro_io chiaro_hdr nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(cli_test PRIVATE CHIARO_EXE="$<TARGET_FILE:chiaro>"
    CHIARO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    CHIARO_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
  add_dependencies(cli_test chiaro)
  # `chiaro render` runs on Mesa's llvmpipe: no leak checking under ASan there (see
  # src/chiaro/CMakeLists.txt); every other CLI test keeps it.
  if(CHIARO_SANITIZE)
    gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60 TEST_FILTER "-RenderCli.*" PROPERTIES TIMEOUT 600)
    gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60 TEST_FILTER "RenderCli.*"
      PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  else()
    gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()

  # The viewer's end-to-end tests need an X server: the whole binary runs under a private
  # Xvfb (scripts/with-xvfb.sh), one CTest test (exit 77: skipped where there is no Xvfb).
  add_executable(view_cli_test view_cli_test.cpp)
  target_link_libraries(view_cli_test PRIVATE PkgConfig::OIIO glm::glm
    nlohmann_json::nlohmann_json fmt::fmt GTest::gtest_main)
  target_compile_definitions(view_cli_test PRIVATE CHIARO_EXE="$<TARGET_FILE:chiaro>"
    CHIARO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CHIARO_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
  add_dependencies(view_cli_test chiaro)
  add_test(NAME RenderCli.Viewer
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/with-xvfb.sh $<TARGET_FILE:view_cli_test>)
  set_tests_properties(RenderCli.Viewer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
