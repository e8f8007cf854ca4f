#!/usr/bin/env bash
# The screen-space AO comparison of docs/ao.md: every method against the Embree ray-traced
# reference on the built-in scene, Sponza (from ../shared/data) and the Stanford bunny on a
# ground plane. Writes OUT/{builtin,sponza,bunny}/{results.json,results.md,sheet.png}.
# Usage: scripts/ao-eval.sh [BUILD_DIR] [OUT]   (about 5 minutes on 2 cores with llvmpipe)
set -euo pipefail
build=${1:-build/release}
out=${2:-out/ao-eval-docs}
chiaro="$build/apps/chiaro/chiaro"
data=${CHIARO_SHARED_DATA:-../shared/data}
[[ -x $chiaro ]] || { echo "ao-eval: $chiaro not built" >&2; exit 2; }
common=(--views 4 --size 640x360 --gt-samples 1024 --time-size 1920x1080 --tile 200 --progress)
"$chiaro" ao eval builtin -o "$out/builtin" --max-distance 0.5 "${common[@]}"
if [[ -f $data/mesh/sponza_decimated_187k.glb ]]; then
  "$chiaro" ao eval "$data/mesh/sponza_decimated_187k.glb" --inside -o "$out/sponza" \
    --max-distance 1.0 "${common[@]}"
else
  echo "ao-eval: $data/mesh/sponza_decimated_187k.glb missing: Sponza skipped" >&2
fi
if [[ -f $data/mesh/stanford_bunny.obj ]]; then
  "$chiaro" ao eval "$data/mesh/stanford_bunny.obj" --ground -o "$out/bunny" \
    --max-distance 0.02 "${common[@]}"
else
  echo "ao-eval: $data/mesh/stanford_bunny.obj missing: bunny skipped" >&2
fi
