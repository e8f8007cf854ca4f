#!/usr/bin/env bash
# Batches, side by side in one run on 20 frames of 3840x2160 (links to one EXR, half-float
# PIZ; PFM outputs, which pfstmo writes too):
#   chiaro tonemap IN... -o DIR/        one process for the batch
#   chiaro tonemap IN OUT, per file     one process per file
#   pfsin | pfstmo_reinhard02 | pfsoutpfm, per file
#   python3 -m chiaro.batch tonemap     Dask LocalCluster, 1 and 2 workers
# and the Python module on a 4K array: chiaro.tonemap against numpy.copyto of the array.
# Optional tooling, not part of `make test`.
# Usage: bench/batch.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
build=${1:-build/release}
chiaro="$build/apps/chiaro/chiaro"
[[ -x $chiaro ]] || { echo "batch: build first (make)" >&2; exit 2; }
src=/usr/share/blender/datafiles/studiolights/world/interior.exr
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3
export PYTHONPATH="$build/python"
mkdir -p "$work/in"
oiiotool "$src" --resize 3840x2160 -d half --compression piz -o "$work/frame.exr"
for i in $(seq -w 0 19); do ln -s "$work/frame.exr" "$work/in/f$i.exr"; done
# pfsin's input (it reads PFM fastest; OpenImageIO cannot write PFM, chiaro can)
$py -c "import sys, chiaro; chiaro.write_image(sys.argv[2], chiaro.read_image(sys.argv[1]))" \
  "$work/frame.exr" "$work/frame.pfm"
for i in $(seq -w 0 19); do ln -s "$work/frame.pfm" "$work/in/p$i.pfm"; done

secs() { local a b; a=$(date +%s%N); bash -c "$1" >/dev/null 2>&1; b=$(date +%s%N); awk "BEGIN{printf \"%.2f\", ($b - $a) / 1e9}"; }
echo "20 frames of 3840x2160 (EXR half PIZ, PFM for pfstmo), reinhard, PFM out; $(nproc) cores, $(date -I)"
one=$(secs "'$chiaro' -q tonemap $work/in/f*.exr -o '$work/o1' --format pfm")
mkdir -p "$work/o2" "$work/o3"
each=$(secs "for f in $work/in/f*.exr; do '$chiaro' -q tonemap \$f '$work/o2/'\$(basename \$f .exr).pfm; done")
pfs=$(secs "for f in $work/in/p*.pfm; do pfsin \$f | pfstmo_reinhard02 | pfsoutpfm '$work/o3/'\$(basename \$f); done")
d1=$(secs "$py -m chiaro.batch tonemap '$work/in/f*.exr' '$work/o4' --format pfm --workers 1 -q")
d2=$(secs "$py -m chiaro.batch tonemap '$work/in/f*.exr' '$work/o5' --format pfm --workers 2 -q")
printf '%-52s %8s %10s\n' "batch of 20 (whole command)" "seconds" "per file"
for row in "chiaro, one process:$one" "chiaro, one process per file:$each" \
  "pfstmo_reinhard02, per file (PFM in):$pfs" "Dask LocalCluster, 1 worker:$d1" \
  "Dask LocalCluster, 2 workers:$d2"; do
  printf '%-52s %8s %8.3f s\n' "${row%%:*}" "${row##*:}" "$(awk "BEGIN{print ${row##*:} / 20}")"
done
$py - "$work/frame.exr" <<'PY'
import sys, time, numpy as np, chiaro
img = chiaro.read_image(sys.argv[1])
dst = np.empty_like(img)
def best(f, n=5):
    f(); t = []
    for _ in range(n):
        a = time.perf_counter(); f(); t.append(time.perf_counter() - a)
    return sorted(t)[n // 2] * 1e3
copy = best(lambda: np.copyto(dst, img))
for op in ("reinhard", "drago", "reinhard-local"):
    ms = best(lambda: chiaro.tonemap(img, op))
    print(f"python chiaro.tonemap(4K, {op!r}) -> uint8: {ms:7.1f} ms  "
          f"numpy.copyto of the array: {copy:5.1f} ms  ratio {ms / copy:5.1f}x")
PY
