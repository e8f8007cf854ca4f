cmake_minimum_required(VERSION 3.25)
project(chiaro VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CHIARO_WERROR "Treat warnings as errors (CI)" OFF)
option(CHIARO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Off for a project that builds chiaro as a dependency; this repository's presets turn
# them on.
option(CHIARO_BUILD_TESTS "Build the tests" OFF)
option(CHIARO_BUILD_BENCH "Build the benchmarks" OFF)
# The Python module (pybind11): built by default when pybind11 and Python's headers are
# there (scripts/install-deps.sh installs them); python/CMakeLists.txt says where it goes.
option(CHIARO_PYTHON "Build the Python module chiaro (python/)" ON)
# The `fuzz` preset: clang, libFuzzer, ASan and UBSan on every target (see fuzz/).
option(CHIARO_FUZZ "Build the fuzz targets with libFuzzer (clang)" OFF)

# OpenImageIO's CMake package on Debian 12 names OpenCV's include folder, which only
# exists with libopencv-dev installed; its pkg-config file has no such problem.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(TBB CONFIG REQUIRED)
find_package(hwy CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED) # PNG written by chiaro: deflate in parallel bands (io/png_encode.cpp)
find_package(fmt CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)

if(CHIARO_PYTHON AND (CHIARO_SANITIZE OR CHIARO_FUZZ))
  # The sanitizers' runtime would have to be loaded into python3 before anything else.
  message(STATUS "chiaro: the Python module is not built with sanitizers")
  set(CHIARO_PYTHON OFF)
endif()
if(CHIARO_PYTHON)
  # Debian's interpreter, the one python3-numpy and python3-distributed belong to, unless
  # one is named: a python3 earlier on PATH (pyenv, a venv) may lack them.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    # The static libraries go into the module: position-independent code everywhere.
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "chiaro: pybind11 not found, the Python module is not built "
      "(scripts/install-deps.sh installs pybind11-dev)")
    set(CHIARO_PYTHON OFF)
  endif()
endif()

# Options every target of ours gets.
add_library(chiaro_options INTERFACE)
target_compile_options(chiaro_options INTERFACE -Wall -Wextra -Wpedantic
  # Without it sqrt/log loops do not vectorise (errno is a side effect).
  -fno-math-errno
  $<$<CONFIG:Release>:-O3>)
if(CHIARO_WERROR)
  target_compile_options(chiaro_options INTERFACE -Werror)
endif()
if(CHIARO_SANITIZE)
  target_compile_options(chiaro_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(chiaro_options INTERFACE -fsanitize=address,undefined)
endif()
target_compile_definitions(chiaro_options INTERFACE GLM_FORCE_XYZW_ONLY)

if(CHIARO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
add_subdirectory(src/chiaro)
add_subdirectory(apps/viewer)
add_subdirectory(apps/chiaro)
if(CHIARO_PYTHON)
  add_subdirectory(python)
endif()
if(CHIARO_BUILD_TESTS)
  # The shared formulas must stay valid GLSL as well as C++.
  add_test(NAME SharedHeaders.CompileAsGlsl COMMAND bash ${PROJECT_SOURCE_DIR}/shaders/check_glsl.sh)
  set_tests_properties(SharedHeaders.CompileAsGlsl PROPERTIES SKIP_RETURN_CODE 77)
  # The installed package works for a project outside the tree (examples/consumer). Not in
  # the sanitizer build: its libraries need -fsanitize at the consumer's link, which the
  # package does not impose.
  if(NOT CHIARO_SANITIZE)
    add_test(NAME Install.ConsumerBuildsAndRunsAgainstThePackage
      COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test-consumer.sh ${CMAKE_BINARY_DIR}
        ${CMAKE_BINARY_DIR}/test-tmp/consumer)
    set_tests_properties(Install.ConsumerBuildsAndRunsAgainstThePackage PROPERTIES TIMEOUT 600)
  endif()
endif()
if(CHIARO_BUILD_TESTS OR CHIARO_FUZZ)
  add_subdirectory(fuzz)
endif()
if(CHIARO_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()
