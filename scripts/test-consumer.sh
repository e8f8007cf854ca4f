#!/usr/bin/env bash
# Installs the build tree BUILD into a fresh prefix under WORK, builds examples/consumer
# against it with find_package(chiaro), and runs both programs on inputs made here (an HDR
# frame from `chiaro render --hdr-out`, a cube as OBJ). Fails on any error.
# Usage: scripts/test-consumer.sh BUILD WORK
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
work=$2
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# Nothing of the source tree is on the consumer's include path.
test ! -e "$work/prefix/include/chiaro/testing"
cmake -S "$here/examples/consumer" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" >/dev/null
"$work/prefix/bin/chiaro" render -o "$work/frame.png" --size 64x36 --hdr-out "$work/frame.exr" --quiet
"$work/build/tonemap_exr" "$work/frame.exr" "$work/mapped.png"
test -s "$work/mapped.png"
cat > "$work/box.obj" <<'OBJ'
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
OBJ
# A convex box: no ray from a vertex into its normal's hemisphere can hit it, so AO is 1.
"$work/build/bake_ao" "$work/box.obj" 32 | tee "$work/bake.txt"
grep -q "8 vertices, AO mean 1.000, min 1.000" "$work/bake.txt"
# The Python module, where it was built: installed under the prefix, it imports from there
# (not from the build tree) and finds its OpenImageIO module in the prefix.
if [[ -e "$build/python/chiaro/__init__.py" ]]; then
  site=$(sed -n 's/^CHIARO_PYTHON_INSTALL_DIR:STRING=//p' "$build/CMakeCache.txt")
  py=$(sed -n 's/^_Python_EXECUTABLE:INTERNAL=//p' "$build/CMakeCache.txt")
  PYTHONPATH="$work/prefix/$site" "${py:-python3}" - "$work" <<'PY'
import sys, chiaro
work = sys.argv[1]
assert chiaro.__file__.startswith(work + "/prefix/"), chiaro.__file__
codes, report = chiaro.tonemap(chiaro.read_image(work + "/frame.exr"), "reinhard")
chiaro.write_image(work + "/mapped_py.png", codes)
print(f"consumer: python {codes.shape} log-average {report['log_average']:.3g}")
PY
  test -s "$work/mapped_py.png"
fi
echo "consumer: built against $work/prefix and ran"
