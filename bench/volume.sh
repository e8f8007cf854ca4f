#!/usr/bin/env bash
# Flying Edges and the NRRD reader next to VTK 9.1 (Debian's python3-vtk9, installed on
# demand) on the same files, in one run: the CT head phantom at 256³ and 512³ (int16, gzip)
# and the gyroid at 256³, each on 1 and 2 threads, best of N in-process repeats; then the
# gzip NRRD read against zlib inflating the same stream. Optional tooling, not `make test`.
# Usage: bench/volume.sh [BUILD_DIR] [REPEATS]   (default build/release, 7)
set -euo pipefail
build=${1:-build/release}
repeats=${2:-7}
chiaro="$build/apps/chiaro/chiaro"
bench="$build/bench/volume_bench"
here=$(cd "$(dirname "$0")" && pwd)
[[ -x $chiaro && -x $bench ]] || { echo "volume.sh: build first (make; cmake --build $build --target volume_bench)" >&2; exit 2; }
if ! /usr/bin/python3 -c 'import vtkmodules.vtkFiltersCore' 2>/dev/null; then
  echo "volume.sh: installing python3-vtk9" >&2
  sudo_=; [[ $(id -u) -ne 0 ]] && sudo_=sudo
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq --no-install-recommends python3-vtk9 >/dev/null
fi
# Both tools keep freed memory for their next repeat (glibc's dynamic thresholds otherwise
# hand big blocks back and forth to the kernel, and a fresh page costs ~10 µs on this VM:
# VTK's 512³ run then spends most of its time in page faults). Best-of-N is the warm case.
export GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=4294967296
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$chiaro" volume phantom -q --size 256 -o "$work/head256.nrrd"
"$chiaro" volume phantom -q --size 512 -o "$work/head512.nrrd"
"$chiaro" volume phantom -q --kind gyroid --noise 0 --size 256 -o "$work/gyroid256.nrrd"
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores"
printf '%-10s %7s %10s %10s %10s %7s %10s %s\n' volume threads triangles "chiaro ms" "VTK ms" ratio "memcpy ms" "chiaro passes (ms)"
for f in head256 head512 gyroid256; do
  for t in 1 2; do
    c=$("$bench" iso "$work/$f.nrrd" 300 "$t" "$repeats")
    v=$(/usr/bin/python3 "$here/vtk_flying_edges.py" "$work/$f.nrrd" 300 --threads "$t" --repeats "$repeats")
    /usr/bin/python3 - "$f" "$c" "$v" <<'PY'
import json, sys
name, c, v = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3])
assert c["triangles"] == v["triangles"], (c["triangles"], v["triangles"])
p = " ".join(f"{k} {x:.1f}" for k, x in c["passes_ms"].items())
print(f'{name:<10} {c["threads"]:>7} {c["triangles"]:>10} {c["best_ms"]:>10.1f} {v["best_ms"]:>10.1f}'
      f' {v["best_ms"] / c["best_ms"]:>6.2f}x {c["memcpy_ms"]:>10.1f}  {p}')
PY
  done
done
echo
printf '%-10s %10s %10s %10s %8s\n' file "MB gzip" "read ms" "zlib ms" "read/zlib"
for f in head256 head512; do
  "$bench" read "$work/$f.nrrd" 3 | /usr/bin/python3 -c '
import json, sys
j = json.load(sys.stdin)
r, z = j["read_ms"], j["zlib_inflate_ms"]
print("%-10s %10.1f %10.1f %10.1f %7.2fx" % (sys.argv[1], j["compressed_mb"], r, z, r / z))' "$f"
done
