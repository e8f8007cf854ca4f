# The Python module: the package `chiaro` (python/chiaro/*.py and the extension _chiaro) is
# assembled in <build>/python/chiaro/, so `PYTHONPATH=<build>/python python3 -c "import
# chiaro"` works from the build tree; `cmake --install` puts it in the interpreter's
# site-packages under the install prefix (CHIARO_PYTHON_INSTALL_DIR).
set(package_dir ${CMAKE_BINARY_DIR}/python/chiaro)

# NO_EXTRAS: no LTO and no stripping of the static libraries' code (build time, debug info).
pybind11_add_module(chiaro_python MODULE NO_EXTRAS chiaro_module.cpp)
set_target_properties(chiaro_python PROPERTIES OUTPUT_NAME _chiaro
  LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(chiaro_python PRIVATE chiaro_options chiaro_tonemap chiaro_io chiaro_ao
  chiaro_scene chiaro_render)

set(package_files __init__.py batch.py)
foreach(f ${package_files})
  configure_file(chiaro/${f} ${package_dir}/${f} COPYONLY)
endforeach()

# lib/python3.11/dist-packages on Debian: the interpreter's platlib, relative to its prefix
# (Debian's scheme adds a local/ for /usr/local, which the install prefix already says).
execute_process(COMMAND ${Python_EXECUTABLE} -c
  "import os, sysconfig; p = os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_config_var('platbase')); print(p[6:] if p.startswith('local/') else p)"
  OUTPUT_VARIABLE default_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(CHIARO_PYTHON_INSTALL_DIR ${default_site} CACHE STRING
  "Where cmake --install puts the package chiaro, relative to the install prefix")
install(TARGETS chiaro_python LIBRARY DESTINATION ${CHIARO_PYTHON_INSTALL_DIR}/chiaro)
list(TRANSFORM package_files PREPEND chiaro/)
install(FILES ${package_files} DESTINATION ${CHIARO_PYTHON_INSTALL_DIR}/chiaro)

if(CHIARO_BUILD_TESTS)
  # One CTest entry per test file, run by pytest with the build tree's package and CLI.
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${python_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME Python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(Python.${name} PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CHIARO_EXE=$<TARGET_FILE:chiaro>;CHIARO_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp/python")
  endforeach()
endif()
