#!/usr/bin/env bash
# Installs every Debian package chiaro needs to build, test and run its demo.
# Idempotent and quiet: when everything is present it prints nothing and makes
# no network access. `make` calls it before every target.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libopenimageio-dev openimageio-tools # image I/O (.hdr .exr .pfm .png .jpg .tif)
  libopenexr-dev                       # EXR read directly (multi-threaded, no OpenImageIO start-up)
  libpng-dev                           # PNG read directly (libpng's errors in chiaro's one line)
  zlib1g-dev                           # PNG written by chiaro: rows deflated in parallel bands
  libgdcm-dev                          # DICOM series (chiaro volume): GDCM reads every transfer syntax
  libopenvdb-dev libboost1.74-dev      # OpenVDB grids (chiaro volume); its headers include Boost's (headers only)
  libnanoflann-dev                     # k-nearest neighbours (nanoflann k-d tree): surfel radii of a point cloud
  libtbb-dev                           # parallel_for
  libhwy-dev                           # SIMD kernels with runtime dispatch (Highway: SSE4, AVX2, AVX-512)
  libtiff-dev                          # LogLuv24 (u'v') cell table, and the LogLuv reference the tests compare with
  libfftw3-dev                         # FFT convolution for the glare of the eye (chiaro glare)
  libavif-dev                          # AVIF output (HDR stills: PQ/HLG with their CICP)
  libglm-dev                           # GLSL-mirroring maths for shared headers
  libembree-dev                        # ray-traced AO (Embree 3)
  libassimp-dev                        # mesh import: OBJ, PLY, glTF 2.0, FBX
  libtinygltf-dev libstb-dev           # glTF reading and writing (tinygltf, compiled here with stb)
  libepoxy-dev libegl-dev libgl-dev    # OpenGL 4.5 function loading, EGL headless contexts
  libegl-mesa0 libgl1-mesa-dri         # Mesa's EGL and llvmpipe: GL without a GPU or display
  libglfw3-dev xvfb xauth              # window contexts (viewer); Xvfb gives their tests a display
  libimgui-dev                         # the viewer's panels (Dear ImGui; its GLFW/OpenGL3 backends are compiled here)
  x11-apps                             # xwd: the viewer's tests read back what reached the X screen
  libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  fonts-dejavu-core                    # labels on contact sheets
  pfstools pfstmo                      # reference tone mappers the tests compare against
  glslang-tools                        # checks that shaders/common/ is valid GLSL
  clang-format                         # `make format`
  clang libclang-rt-14-dev             # `make fuzz`: libFuzzer with ASan/UBSan
  blender-data                         # CC0 HDR environment maps used by `make demo`
  graphviz                             # `chiaro render --graph FILE.png`: the frame graph drawn
  pybind11-dev python3-dev python3-numpy # the Python module (chiaro.read_image, chiaro.tonemap ...)
  python3-pytest                       # its tests, run by CTest
  python3-distributed                  # python3 -m chiaro.batch: Dask clusters for batches
)

missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
((${#missing[@]} == 0)) && exit 0

echo "install-deps: installing ${missing[*]}" >&2
if [[ $(id -u) -ne 0 ]]; then sudo=sudo; else sudo=; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
