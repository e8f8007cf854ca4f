# The interactive viewer (`chiaro view`): GLFW + Dear ImGui over the renderer. Debian's
# libimgui-dev ships the core as a library and the backends as sources; these two are
# compiled here.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
set(imgui_backends /usr/share/doc/libimgui-dev/examples/backends)
# The OpenGL 3 backend loads GL through libepoxy, as the rest of chiaro does, instead of its
# own GLX-only loader: the same code then draws on a GLX window and on a headless EGL
# context (the overlay's benchmark on an NVIDIA GPU).
add_library(chiaro_imgui_gl STATIC ${imgui_backends}/imgui_impl_opengl3.cpp)
target_include_directories(chiaro_imgui_gl SYSTEM PUBLIC /usr/include/imgui
  /usr/include/imgui/backends)
target_compile_definitions(chiaro_imgui_gl PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(chiaro_imgui_gl PRIVATE -include epoxy/gl.h -w) # third-party source
target_link_libraries(chiaro_imgui_gl PUBLIC PkgConfig::IMGUI PRIVATE chiaro_gpu)
add_library(chiaro_imgui_glfw STATIC ${imgui_backends}/imgui_impl_glfw.cpp)
target_include_directories(chiaro_imgui_glfw SYSTEM PUBLIC /usr/include/imgui
  /usr/include/imgui/backends)
target_compile_options(chiaro_imgui_glfw PRIVATE -w)
target_link_libraries(chiaro_imgui_glfw PUBLIC PkgConfig::IMGUI glfw)

add_library(chiaro_viewer STATIC viewer.cpp orbit_camera.cpp viewer_script.cpp inspector.cpp
  ground_truth.cpp)
target_include_directories(chiaro_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(chiaro_viewer PUBLIC chiaro_render chiaro_ao chiaro_io
  PRIVATE chiaro_gpu_window chiaro_imgui_gl chiaro_imgui_glfw nlohmann_json::nlohmann_json)

if(CHIARO_BUILD_TESTS)
  add_executable(viewer_test orbit_camera_test.cpp viewer_script_test.cpp)
  target_link_libraries(viewer_test PRIVATE chiaro_viewer GTest::gtest_main)
  gtest_discover_tests(viewer_test DISCOVERY_TIMEOUT 60)
endif()
