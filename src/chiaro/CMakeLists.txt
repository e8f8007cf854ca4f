# The chiaro library, one static library per module; tests beside the code.

# Headers are included as "chiaro/<module>/x.h"; the formulas shared with GLSL as
# "common/x.glsl" (shaders/common here, include/chiaro/glsl/common once installed).
add_library(chiaro_core STATIC core/image.cpp core/progress.cpp core/input_file.cpp
  core/memory.cpp core/simplex_qp.cpp core/batch.cpp core/large_buffer.cpp core/simd.cpp)
target_include_directories(chiaro_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders>
  $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/chiaro/glsl>)
# Our warning flags are for our own code, not a consumer's; glm's configuration is part of
# the headers' meaning, so it travels with them.
target_compile_definitions(chiaro_core PUBLIC GLM_FORCE_XYZW_ONLY)
target_link_libraries(chiaro_core PUBLIC $<BUILD_INTERFACE:chiaro_options> fmt::fmt TBB::tbb glm::glm
  hwy::hwy)
# SIMD kernels (core/simd.h): compiled once per target by Highway. No contraction into FMA,
# so every target rounds as the portable one and gives the same bits.
set(CHIARO_SIMD_KERNELS io/encode_kernels.cpp tonemap/luminance_kernels.cpp
  tonemap/global_curve_kernels.cpp tonemap/gaussian_kernels.cpp
  tonemap/reinhard_local_kernels.cpp)
set_source_files_properties(${CHIARO_SIMD_KERNELS} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# tinygltf, compiled here (see io/tinygltf_impl.cpp); third-party code, so without our
# warning flags.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(chiaro_tinygltf STATIC io/tinygltf_impl.cpp)
target_compile_options(chiaro_tinygltf PRIVATE -w)
target_link_libraries(chiaro_tinygltf PUBLIC PkgConfig::STB nlohmann_json::nlohmann_json)

# OpenImageIO lives in a module that chiaro_io loads on first use (io/oiio_plugin.h says
# why: linking it costs every process 0.7 s of start-up); it links nothing of chiaro's.
include(GNUInstallDirs)
add_library(chiaro_oiio MODULE io/oiio_plugin.cpp)
target_include_directories(chiaro_oiio PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(chiaro_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(chiaro_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS chiaro_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/chiaro)

add_library(chiaro_io STATIC io/image_io.cpp io/pfm.cpp io/oiio_loader.cpp io/encode.cpp
  io/png_chunks.cpp io/avif.cpp io/atomic_file.cpp io/output_set.cpp io/canvas.cpp
  io/mesh_export.cpp io/encode_kernels.cpp io/exr.cpp io/png.cpp io/png_encode.cpp)
pkg_check_modules(AVIF REQUIRED IMPORTED_TARGET libavif)
target_link_libraries(chiaro_io PUBLIC chiaro_core nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::AVIF chiaro_tinygltf OpenEXR::OpenEXR PNG::PNG ZLIB::ZLIB
  ${CMAKE_DL_LIBS})
# Where the loader finds the module: the build tree's, then the configured install prefix's.
target_compile_definitions(chiaro_io PRIVATE
  CHIARO_OIIO_PLUGIN_BUILD="$<TARGET_FILE:chiaro_oiio>"
  CHIARO_OIIO_PLUGIN_INSTALL="${CMAKE_INSTALL_FULL_LIBDIR}/chiaro/$<TARGET_FILE_NAME:chiaro_oiio>")
add_dependencies(chiaro_io chiaro_oiio)

add_library(chiaro_tonemap STATIC
  tonemap/luminance_stats.cpp tonemap/reinhard.cpp tonemap/reinhard_local.cpp
  tonemap/segmented.cpp tonemap/operators/segmented.cpp tonemap/durand.cpp
  tonemap/mantiuk08.cpp tonemap/operators/mantiuk08.cpp tonemap/sequence.cpp
  tonemap/operators/durand.cpp
  tonemap/gaussian.cpp tonemap/ward_histogram.cpp tonemap/operators.cpp
  tonemap/contact_sheet.cpp tonemap/blue_shift.cpp tonemap/operator_options.cpp
  tonemap/sequence_report.cpp tonemap/luminance_kernels.cpp tonemap/global_curve_kernels.cpp
  tonemap/gaussian_kernels.cpp tonemap/reinhard_local_kernels.cpp
  tonemap/operators/linear.cpp tonemap/operators/reinhard.cpp tonemap/operators/reinhard_local.cpp
  tonemap/operators/ward_histogram.cpp tonemap/operators/ward_contrast.cpp
  tonemap/operators/drago.cpp tonemap/operators/filmic.cpp)
target_link_libraries(chiaro_tonemap PUBLIC chiaro_core chiaro_io nlohmann_json::nlohmann_json)

# Image quality metrics: TMQI (tone-mapped against HDR) and FLIP (test against reference).
add_library(chiaro_metrics STATIC metrics/tmqi.cpp metrics/flip.cpp)
target_link_libraries(chiaro_metrics PUBLIC chiaro_core)

# The scene model: meshes, materials, photometric lights, cameras and camera paths, and the
# importers (glTF through tinygltf, every other mesh format through assimp).
add_library(chiaro_scene STATIC scene/mesh.cpp scene/mesh_import.cpp scene/camera.cpp
  scene/procedural.cpp scene/light.cpp scene/scene.cpp scene/builtin_scene.cpp
  scene/camera_path.cpp scene/gltf_import.cpp scene/gltf_document.cpp scene/gltf_validate.cpp
  scene/scene_loader.cpp scene/ply_reader.cpp scene/surfel.cpp)
target_link_libraries(chiaro_scene PUBLIC chiaro_core
  PRIVATE assimp::assimp chiaro_tinygltf nlohmann_json::nlohmann_json)

# Environment maps and the sky (CPU): layouts, SH9 irradiance, GGX prefiltering, the DFG
# table, Preetham's sky; the reference the GPU environment pass is tested against.
add_library(chiaro_env STATIC env/environment.cpp env/cube_map.cpp env/sh9.cpp
  env/prefilter.cpp env/sky.cpp env/sh.cpp)
target_link_libraries(chiaro_env PUBLIC chiaro_core chiaro_io chiaro_scene)

# HDR texel encodings (shaders/common/hdr_encodings.glsl on the CPU), their error
# statistics, and the glare of the eye. libtiff gives LogLuv24's (u', v') table.
# libtiff's LogLuv routines are not exported by Debian's shared libtiff: the build-time
# tool and the tests (which compare with libtiff's codec) link the static one.
pkg_check_modules(TIFF REQUIRED libtiff-4)
find_library(CHIARO_TIFF_STATIC NAMES libtiff.a REQUIRED)
set(chiaro_tiff_static ${CHIARO_TIFF_STATIC} ${TIFF_STATIC_LIBRARIES})
list(REMOVE_ITEM chiaro_tiff_static tiff)
add_executable(chiaro_logluv_rows hdr/logluv_rows_tool.cpp)
target_include_directories(chiaro_logluv_rows PRIVATE ${TIFF_INCLUDE_DIRS})
target_link_libraries(chiaro_logluv_rows PRIVATE ${chiaro_tiff_static})
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/logluv24_rows.inc
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND chiaro_logluv_rows > ${CMAKE_CURRENT_BINARY_DIR}/generated/logluv24_rows.inc
  DEPENDS chiaro_logluv_rows COMMENT "LogLuv24 cell table from libtiff" VERBATIM)
add_library(chiaro_hdr STATIC hdr/encodings.cpp hdr/format_error.cpp hdr/format_sheet.cpp
  hdr/spencer_glare.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/logluv24_rows.inc)
target_include_directories(chiaro_hdr PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Bit-exact with the GPU's `precise` code: never contract a*b+c into an FMA.
set_source_files_properties(hdr/encodings.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3f)
target_link_libraries(chiaro_hdr PUBLIC chiaro_core chiaro_io chiaro_tonemap PRIVATE PkgConfig::FFTW)

add_library(chiaro_ao STATIC ao/embree.cpp ao/raytraced.cpp ao/texel_bake.cpp ao/screen_ao.cpp ao/light_ray.cpp
  ao/disks.cpp ao/prt.cpp ao/hemicube.cpp ao/disk_light.cpp)
target_link_libraries(chiaro_ao PUBLIC chiaro_scene chiaro_core embree)

# Volumes (scan and simulation data): the readers (NRRD, raw + JSON sidecar), statistics,
# isosurfaces by Flying Edges.
add_library(chiaro_volume STATIC volume/volume.cpp volume/volume_io.cpp volume/cube_cases.cpp
  volume/isosurface.cpp volume/isosurface_popcnt.cpp volume/phantom.cpp
  volume/transfer_function.cpp volume/dvr_reference.cpp volume/dicom.cpp volume/openvdb_io.cpp)
# DICOM through GDCM. Debian's GDCMConfig.cmake names the gdcm command-line tools (another
# package), so the headers and libraries are found directly.
find_path(CHIARO_GDCM_INCLUDE gdcmImageReader.h PATH_SUFFIXES gdcm-3.0 REQUIRED)
find_library(CHIARO_GDCM_MSFF gdcmMSFF REQUIRED)
find_library(CHIARO_GDCM_DSED gdcmDSED REQUIRED)
find_library(CHIARO_GDCM_COMMON gdcmCommon REQUIRED)
target_include_directories(chiaro_volume SYSTEM PRIVATE ${CHIARO_GDCM_INCLUDE})
# OpenVDB: its library and Imath's (half floats, which its headers use); Debian's
# FindOpenVDB.cmake would also look for Blosc, Boost's libraries and log4cplus, which
# libopenvdb.so already links.
find_library(CHIARO_OPENVDB openvdb REQUIRED)
find_library(CHIARO_IMATH Imath-3_1 REQUIRED)
target_link_libraries(chiaro_volume PUBLIC chiaro_core chiaro_scene
  PRIVATE chiaro_io ZLIB::ZLIB nlohmann_json::nlohmann_json
  ${CHIARO_GDCM_MSFF} ${CHIARO_GDCM_DSED} ${CHIARO_GDCM_COMMON} ${CHIARO_OPENVDB} ${CHIARO_IMATH})

# GPU: shaders under shaders/ are embedded into the library at build time.
file(GLOB_RECURSE chiaro_shader_files RELATIVE ${PROJECT_SOURCE_DIR}/shaders CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/shaders/*.glsl ${PROJECT_SOURCE_DIR}/shaders/*.comp
  ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag)
list(TRANSFORM chiaro_shader_files PREPEND ${PROJECT_SOURCE_DIR}/shaders/ OUTPUT_VARIABLE chiaro_shader_paths)
string(JOIN "|" chiaro_shader_list ${chiaro_shader_files})
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/shaders "-DFILES=${chiaro_shader_list}"
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${chiaro_shader_paths} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders" VERBATIM)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy egl)
add_library(chiaro_gpu STATIC gpu/context.cpp gpu/gl.cpp gpu/shader_source.cpp gpu/program.cpp
  gpu/transfer.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
target_link_libraries(chiaro_gpu PUBLIC chiaro_core PkgConfig::EPOXY)
# The window context (viewer) is its own library: headless tools do not link GLFW.
find_package(glfw3 CONFIG REQUIRED)
add_library(chiaro_gpu_window STATIC gpu/glfw_context.cpp)
target_link_libraries(chiaro_gpu_window PUBLIC chiaro_gpu PRIVATE glfw)

# The renderer: the frame graph and its passes (render/passes/<name>/<name>_pass.*, shaders
# under shaders/passes/<name>/), the scene upload, and the frames built from them.
add_library(chiaro_render STATIC render/gpu_mesh.cpp render/gpu_scene.cpp render/graph.cpp
  render/renderer.cpp render/render_parameters.cpp render/ao_frame.cpp render/ao_eval.cpp
  render/hdr_target.cpp
  render/passes/gbuffer/gbuffer_pass.cpp render/passes/gbuffer/surfel_splatting.cpp render/shadows.cpp
  render/passes/shadow/shadow_maps_pass.cpp render/passes/shadow/shadow_mask_pass.cpp render/shadow_eval.cpp
  render/passes/fog/fog_pass.cpp
  render/passes/clouds/cloud_pass.cpp render/passes/volume/volume_pass.cpp
  render/passes/lighting/lighting_pass.cpp render/passes/ssao/ssao_pass.cpp
  render/passes/ssao/ssao_cpu.cpp render/passes/luminance/luminance_pass.cpp
  render/passes/adaptation/adaptation_pass.cpp render/passes/bloom/bloom_pass.cpp
  render/passes/tonemap/tonemap_pass.cpp render/passes/tonemap/durand_gpu.cpp render/passes/environment/environment_pass.cpp
  render/passes/glare/glare_pass.cpp render/passes/glare/glare_presets.cpp render/pipeline_views.cpp
  render/prt_render.cpp render/prt_eval.cpp render/vertex_ao_eval.cpp
  render/hemicube_ao.cpp render/disk_ao_pass.cpp render/drawn_meshes.cpp render/passes/vertex_ao/vertex_ao_pass.cpp
  render/passes/disk_pixel_ao/disk_pixel_ao_pass.cpp)
target_link_libraries(chiaro_render PRIVATE chiaro_tinygltf)
target_link_libraries(chiaro_render PUBLIC chiaro_gpu chiaro_tonemap chiaro_hdr chiaro_scene chiaro_io chiaro_ao
  chiaro_env chiaro_volume)

# The installed package: find_package(chiaro) gives chiaro::core, chiaro::io, chiaro::tonemap,
# chiaro::metrics,
# chiaro::scene, chiaro::ao, chiaro::gpu, chiaro::gpu_window and chiaro::render (the same names
# work inside this tree). Static libraries: their private dependencies are linked by the
# consumer, so chiaroConfig.cmake finds them too.
set(chiaro_modules core io tonemap metrics hdr scene env ao volume gpu gpu_window render tinygltf)
foreach(module ${chiaro_modules})
  set_target_properties(chiaro_${module} PROPERTIES EXPORT_NAME ${module})
  add_library(chiaro::${module} ALIAS chiaro_${module})
endforeach()
list(TRANSFORM chiaro_modules PREPEND chiaro_ OUTPUT_VARIABLE chiaro_module_targets)
include(GNUInstallDirs)
install(TARGETS ${chiaro_module_targets} EXPORT chiaroTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION include)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/chiaro DESTINATION include
  FILES_MATCHING PATTERN "*.h" PATTERN "*_test*" EXCLUDE PATTERN "testing" EXCLUDE
  PATTERN "golden" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/common DESTINATION include/chiaro/glsl)
install(EXPORT chiaroTargets NAMESPACE chiaro:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chiaro)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/chiaroConfig.cmake.in
  ${CMAKE_BINARY_DIR}/chiaroConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chiaro)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/chiaroConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/chiaroConfig.cmake ${CMAKE_BINARY_DIR}/chiaroConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chiaro)

if(CHIARO_BUILD_TESTS)
  # One test binary per module; each test file sits beside the code it tests.
  function(chiaro_module_tests name)
    add_executable(${name}_test ${ARGN})
    target_link_libraries(${name}_test PRIVATE chiaro_${name} chiaro_io GTest::gtest_main)
    target_compile_definitions(${name}_test PRIVATE
      CHIARO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
      CHIARO_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp"
      CHIARO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # Mesa's llvmpipe leaks ~112 bytes inside its driver, which eglTerminate unloads, so
    # LeakSanitizer cannot even name the library; the GPU modules' tests run without leak
    # checking under ASan (every other module keeps it).
    set(env "")
    if(CHIARO_SANITIZE AND name MATCHES "^(gpu|render|hdr)$")
      set(env ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    elseif(CHIARO_SANITIZE)
      # OpenVDB's own leak when it reads a cut file (cmake/lsan.supp says which).
      set(env ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan.supp")
    endif()
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${env})
  endfunction()
  chiaro_module_tests(core core/image_test.cpp core/color_test.cpp core/parallel_test.cpp
    core/memory_test.cpp core/batch_test.cpp
    core/fast_math_test.cpp core/simplex_qp_test.cpp core/simd_test.cpp)
  chiaro_module_tests(io io/image_io_test.cpp io/encode_test.cpp io/hdr_display_test.cpp
    io/mesh_export_test.cpp io/encode_kernels_test.cpp
    io/output_set_test.cpp io/png_encode_test.cpp)
  target_link_libraries(io_test PRIVATE chiaro_tinygltf PNG::PNG TBB::tbb)
  chiaro_module_tests(tonemap tonemap/luminance_stats_test.cpp tonemap/reinhard_test.cpp
    tonemap/reinhard_local_test.cpp tonemap/gaussian_test.cpp tonemap/ward_histogram_test.cpp
    tonemap/curves_test.cpp tonemap/pfstmo_test.cpp tonemap/blue_shift_test.cpp
    tonemap/segmented_test.cpp tonemap/durand_test.cpp
    tonemap/mantiuk08_test.cpp tonemap/sequence_test.cpp tonemap/operator_options_test.cpp
    tonemap/global_curve_kernels_test.cpp)
  chiaro_module_tests(gpu gpu/context_test.cpp)
  chiaro_module_tests(metrics metrics/tmqi_test.cpp metrics/flip_test.cpp)
  target_link_libraries(metrics_test PRIVATE chiaro_tonemap)
  chiaro_module_tests(hdr hdr/encodings_test.cpp hdr/format_error_test.cpp hdr/spencer_glare_test.cpp)
  target_include_directories(hdr_test PRIVATE ${TIFF_INCLUDE_DIRS})
  target_link_libraries(hdr_test PRIVATE chiaro_gpu ${chiaro_tiff_static})
  add_executable(gpu_window_test gpu/glfw_context_test.cpp)
  target_link_libraries(gpu_window_test PRIVATE chiaro_gpu_window chiaro_render chiaro_io GTest::gtest_main)
  target_compile_definitions(gpu_window_test PRIVATE
    CHIARO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data" CHIARO_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
  add_test(NAME GlfwContext.WindowContextRunsTheSamePasses
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/with-xvfb.sh $<TARGET_FILE:gpu_window_test>)
  set_tests_properties(GlfwContext.WindowContextRunsTheSamePasses PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  chiaro_module_tests(render render/deferred_test.cpp render/renderer_test.cpp
    render/shadows_test.cpp render/passes/shadow/shadow_pass_test.cpp render/passes/fog/fog_pass_test.cpp render/passes/clouds/cloud_pass_test.cpp render/passes/volume/volume_pass_test.cpp
    render/passes/gbuffer/surfel_test.cpp
    render/hdr_target_test.cpp
    render/graph_test.cpp render/gltf_scene_test.cpp render/ao_eval_test.cpp render/ambient_test.cpp
    render/ibl_test.cpp render/render_parameters_test.cpp render/prt_render_test.cpp
    render/hemicube_ao_test.cpp render/disk_ao_pass_test.cpp render/vertex_ao_eval_test.cpp
    render/passes/bloom/bloom_pass_test.cpp render/passes/glare/glare_pass_test.cpp
    render/passes/ssao/ssao_pass_test.cpp render/passes/vertex_ao/vertex_ao_pass_test.cpp
    render/passes/disk_pixel_ao/disk_pixel_ao_pass_test.cpp
    render/passes/tonemap/tonemap_pass_test.cpp render/passes/luminance/exposure_test.cpp)
  target_link_libraries(render_test PRIVATE chiaro_tinygltf)
  chiaro_module_tests(scene scene/mesh_test.cpp scene/camera_test.cpp scene/ply_reader_test.cpp
    scene/gltf_validate_test.cpp scene/surfel_cloud_test.cpp)
  target_link_libraries(scene_test PRIVATE assimp::assimp nlohmann_json::nlohmann_json)
  chiaro_module_tests(volume volume/volume_io_test.cpp volume/isosurface_test.cpp
    volume/dicom_test.cpp volume/openvdb_test.cpp volume/transfer_function_test.cpp)
  target_include_directories(volume_test SYSTEM PRIVATE ${CHIARO_GDCM_INCLUDE})
  target_link_libraries(volume_test PRIVATE ZLIB::ZLIB ${CHIARO_GDCM_MSFF} ${CHIARO_GDCM_DSED}
    ${CHIARO_GDCM_COMMON} ${CHIARO_OPENVDB} ${CHIARO_IMATH})
  chiaro_module_tests(env env/env_test.cpp env/sky_test.cpp env/sh_test.cpp)
  chiaro_module_tests(ao ao/embree_test.cpp ao/sampling_test.cpp ao/raytraced_test.cpp ao/texel_bake_test.cpp
    ao/disks_test.cpp ao/prt_test.cpp ao/disk_light_test.cpp
    ao/screen_ao_test.cpp ao/real_mesh_test.cpp)
endif()
