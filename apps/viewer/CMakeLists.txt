# The interactive viewer (`chiaro view`): GLFW + Dear ImGui over the renderer. Debian's
# libimgui-dev ships the core as a library and the backends as sources; these two are
# compiled here.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
set(imgui_backends /usr/share/doc/libimgui-dev/examples/backends)
add_library(chiaro_imgui_backends STATIC ${imgui_backends}/imgui_impl_glfw.cpp
  ${imgui_backends}/imgui_impl_opengl3.cpp)
target_include_directories(chiaro_imgui_backends SYSTEM PUBLIC /usr/include/imgui
  /usr/include/imgui/backends)
target_link_libraries(chiaro_imgui_backends PUBLIC PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS})
set_target_properties(chiaro_imgui_backends PROPERTIES CXX_CLANG_TIDY "")
target_compile_options(chiaro_imgui_backends PRIVATE -w) # third-party sources

add_library(chiaro_viewer STATIC viewer.cpp orbit_camera.cpp viewer_script.cpp inspector.cpp
  ground_truth.cpp)
target_include_directories(chiaro_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(chiaro_viewer PUBLIC chiaro_render chiaro_ao chiaro_io
  PRIVATE chiaro_gpu_window chiaro_imgui_backends nlohmann_json::nlohmann_json)

if(CHIARO_BUILD_TESTS)
  add_executable(viewer_test orbit_camera_test.cpp viewer_script_test.cpp)
  target_link_libraries(viewer_test PRIVATE chiaro_viewer GTest::gtest_main)
  gtest_discover_tests(viewer_test DISCOVERY_TIMEOUT 60)
endif()
