#!/usr/bin/env bash
# Runs chiaro next to peer tone mappers on the same 3840x2160 image and prints the ratios.
#   pfstmo_reinhard02, pfstmo_drago03, pfstmo_durand02, pfstmo_mantiuk08 (Debian pfstmo):
#   whole commands,
#   file in -> file out
#   OpenCV createTonemapDrago (python3-opencv):      in-memory process() call
# Optional tooling, not part of `make test`; installs python3-opencv on demand.
# Usage: bench/peers.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
build=${1:-build/release}
chiaro="$build/apps/chiaro/chiaro"
bench="$build/bench/chiaro_bench"
src=/usr/share/blender/datafiles/studiolights/world/interior.exr
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[[ -x $chiaro ]] || { echo "peers: build first (make)" >&2; exit 2; }
py=/usr/bin/python3 # Debian's Python, where python3-opencv installs
export OPENCV_IO_ENABLE_OPENEXR=1
if ! $py -c 'import cv2' 2>/dev/null; then
  echo "peers: installing python3-opencv" >&2
  sudo_=; [[ $(id -u) -ne 0 ]] && sudo_=sudo
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq --no-install-recommends python3-opencv >/dev/null
fi
oiiotool "$src" --resize 3840x2160 -d float -o "$work/in.exr"
# A PFM copy (pfsin reads it; negative DWAB pixels clamped) and a NumPy copy for OpenCV.
$py - "$work" <<'PY'
import sys, cv2, numpy as np
w = sys.argv[1]
img = cv2.imread(w + "/in.exr", cv2.IMREAD_UNCHANGED | cv2.IMREAD_ANYDEPTH)
img = np.clip(np.nan_to_num(img), 0, None).astype(np.float32)
with open(w + "/in.pfm", "wb") as f:  # PFM: bottom-to-top rows, little-endian
    f.write(b"PF\n%d %d\n-1.0\n" % (img.shape[1], img.shape[0]))
    f.write(np.ascontiguousarray(img[::-1, :, ::-1]).tobytes())
np.save(w + "/in.npy", img)
PY

t() { # median wall time of 3 runs of a command, in ms
  local best=()
  for _ in 1 2 3; do
    local a b; a=$(date +%s%N); bash -c "$1" >/dev/null 2>&1; b=$(date +%s%N)
    best+=($(( (b - a) / 1000000 )))
  done
  printf '%s\n' "${best[@]}" | sort -n | sed -n 2p
}
echo "image: 3840x2160 float RGB (interior.exr resized), machine: $(nproc) cores, $(date -I)"
ours_r=$(t "'$chiaro' -q tonemap --op reinhard --key 0.18 --white max '$work/in.pfm' '$work/o1.pfm'")
peer_r=$(t "pfsin '$work/in.pfm' | pfstmo_reinhard02 --key 0.18 | pfsoutpfm '$work/o2.pfm'")
ours_d=$(t "'$chiaro' -q tonemap --op drago '$work/in.pfm' '$work/o3.pfm'")
peer_d=$(t "pfsin '$work/in.pfm' | pfstmo_drago03 | pfsoutpfm '$work/o4.pfm'")
# Durand 2002 with pfstmo's sigma_s of 40 px (chiaro's default is 2% of the long side)
ours_b=$(t "'$chiaro' -q tonemap --op durand02 --sigma-s 40 '$work/in.pfm' '$work/o5.pfm'")
peer_b=$(t "pfsin '$work/in.pfm' | pfstmo_durand02 --quiet | pfsoutpfm '$work/o6.pfm'")
# Mantiuk 2008 with pfstmo's units (input in cd/m²) and its default display (lcd)
ours_m=$(t "'$chiaro' -q tonemap --op mantiuk08 --nits-per-unit 1 '$work/in.pfm' '$work/o7.pfm'")
peer_m=$(t "pfsin '$work/in.pfm' | pfstmo_mantiuk08 --quiet | pfsoutpfm '$work/o8.pfm'")
printf '%-44s %8s %8s %7s\n' "command (PFM in -> PFM out)" "chiaro" "peer" "ratio"
printf '%-44s %6d ms %6d ms %6.1fx\n' "reinhard global vs pfstmo_reinhard02" "$ours_r" "$peer_r" "$(awk "BEGIN{print $peer_r / $ours_r}")"
printf '%-44s %6d ms %6d ms %6.1fx\n' "drago vs pfstmo_drago03" "$ours_d" "$peer_d" "$(awk "BEGIN{print $peer_d / $ours_d}")"
printf '%-44s %6d ms %6d ms %6.1fx\n' "durand02 vs pfstmo_durand02" "$ours_b" "$peer_b" "$(awk "BEGIN{print $peer_b / $ours_b}")"
printf '%-44s %6d ms %6d ms %6.1fx\n' "mantiuk08 vs pfstmo_mantiuk08" "$ours_m" "$peer_m" "$(awk "BEGIN{print $peer_m / $ours_m}")"
cv_ms=$($py - "$work" <<'PY'
import sys, time, cv2, numpy as np
img = np.load(sys.argv[1] + "/in.npy")
op = cv2.createTonemapDrago(gamma=1.0, saturation=1.0, bias=0.85)
op.process(img)
ts = []
for _ in range(3):
    a = time.perf_counter(); op.process(img); ts.append((time.perf_counter() - a) * 1000)
print(f"{sorted(ts)[1]:.1f}")
PY
)
ours_mem=$("$bench" --benchmark_filter='BM_Operator/drago/' --benchmark_format=json 2>/dev/null |
  $py -c 'import json,sys; b=json.load(sys.stdin)["benchmarks"][0]; print("%.1f" % b["real_time"])')
printf '%-44s %6s ms %6s ms %6.1fx\n' "drago in memory vs OpenCV createTonemapDrago" "$ours_mem" "$cv_ms" "$(awk "BEGIN{print $cv_ms / $ours_mem}")"
echo "(chiaro in memory: statistics + operator + 8-bit sRGB; OpenCV: process() to float)"
