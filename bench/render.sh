#!/usr/bin/env bash
# Renders the built-in scene at 1920x1080 and prints the GPU time of every pass and of the
# frame (median-free: the last of N frames, after the shader cache and buffers are warm).
# On llvmpipe read the shares, not the milliseconds.
# Usage: bench/render.sh [BUILD] [FRAMES] [RENDER OPTIONS...]   e.g. ... 10 --ao gtao
set -euo pipefail
build=${1:-build/release}
frames=${2:-10}
shift $(( $# > 2 ? 2 : $# ))
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/apps/chiaro/chiaro" render -o "$out/frame.png" --size 1920x1080 --frames "$frames" \
  --profile --stats-json "$out/stats.json" "$@"
python3 - "$out/stats.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"GPU: {j['gpu']}, {j['width']}x{j['height']}, frame {j['frame_ms']:.2f} ms")
PY
