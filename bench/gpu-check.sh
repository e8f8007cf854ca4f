#!/usr/bin/env bash
# One short script for a machine with an NVIDIA GPU (the `device` tool): builds, checks that
# EGL's device platform finds the GPU (not llvmpipe), runs the GPU tests on it and prints
# the per-pass times of the built-in scene at 1920x1080. Needs the NVIDIA EGL vendor library
# (libnvidia-egl / glvnd's 10_nvidia.json) besides scripts/install-deps.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build build/release -j "$(nproc)" --target chiaro gpu_test render_test overlay_bench
echo "== EGL devices"
build/release/src/chiaro/gpu_test --gtest_filter='GpuContext.*' 2>&1 | grep -E 'EGL|hardware|OK|FAILED'
echo "== GPU tests"
build/release/src/chiaro/gpu_test && build/release/src/chiaro/render_test
echo "== 1080p frame"
bash bench/render.sh build/release 30
echo "== 1080p frame with GTAO (high), and the SSAO methods' pass times at 1080p"
bash bench/render.sh build/release 30 --ao gtao
build/release/apps/chiaro/chiaro ao eval builtin -o "${OUT:-/tmp}/ao-eval-gpu" --views 1 \
  --size 320x180 --gt-samples 16 --max-distance 0.5 --time-size 1920x1080 \
  --methods crytek,hemisphere,hbao,gtao+low,gtao+medium,gtao,gtao+ultra,gtao+halfres,gtao+noblur
echo "== object-space AO per vertex: the disks' brute force and tree on the CPU and the GPU, the hemicube"
build/release/apps/chiaro/chiaro ao eval --vertex builtin:demo -o "${OUT:-/tmp}/vertex-eval-gpu" \
  --methods disks,disks-gpu,disks-hier,disks-gpu-hier,hemicube --gt-samples 256
echo "== the disks per frame in the renderer (the deforming bar, 3.2k vertices): CPU tree, GPU tree"
for m in disks disks-gpu; do
  build/release/apps/chiaro/chiaro render builtin:deforming --ao "$m" --frames 30 --size 1920x1080 \
    -o "${OUT:-/tmp}/deforming-$m.png" --profile -q | grep -E '^(vertex|frame)'
done
echo "== disk AO per pixel at 1080p on the GPU (the triangle tree at every pixel; the room, R = 0.5)"
build/release/apps/chiaro/chiaro render builtin --ao disks-pixel --disk-execution gpu --size 1920x1080 \
  --frames 3 -o "${OUT:-/tmp}/disks-pixel.png" --profile -q | grep -E '^(diskPixelAo|frame|disks-pixel)'
build/release/apps/chiaro/chiaro render builtin:deforming --ao disks-pixel --disk-execution gpu \
  --size 1920x1080 --frames 30 -o "${OUT:-/tmp}/deforming-pixel.png" --profile -q |
  grep -E '^(diskPixelAo|frame|disks-pixel)'
echo "== image-based lighting at 1080p: the environment pass prefilters a 1k cube (first frame)"
echo "   and a 256 cube (the default); the lighting pass with IBL; the sky re-prefiltered"
worlds=/usr/share/blender/datafiles/studiolights/world
for size in 1024 256; do
  build/release/apps/chiaro/chiaro render builtin:spheres -o "${OUT:-/tmp}/ibl-$size.png" --size 1920x1080 \
    --environment "$worlds/city.exr" --environment-size "$size" --profile | grep -E 'environment|lighting|frame'
done
build/release/apps/chiaro/chiaro render builtin:spheres -o "${OUT:-/tmp}/sky.png" --size 1920x1080 \
  --sky preetham --profile | grep -E 'environment|lighting|frame'
echo "== the viewer's ImGui overlay at 1080p, windowless (goal: < 1 ms), against a 1080p blit"
build/release/bench/overlay_bench 300
echo "== HDRLighting glare at 1080p (goal for the star: <= 0.3 ms), every star shape"
for g in camera cross-screen snow-cross sunny-cross cine-vertical; do
  echo "-- --glare $g"
  build/release/apps/chiaro/chiaro render builtin -o "${OUT:-/tmp}/glare-$g.png" --size 1920x1080 \
    --ambient 40 --glare "$g" --profile | grep -E 'bloom|glare|frame'
done
echo "== HDRFormats: the HDR frame stored in each format at 1080p (the passes that write and"
echo "   read it: lighting, luminance, bloom, tonemap; 32-bit storages halve its traffic)"
for f in rgba16f rgbe8 rgb9e5 r11g11b10f logluv32 logluv24 rgbm6; do
  echo "-- --hdr-format $f"
  build/release/apps/chiaro/chiaro render builtin -o "${OUT:-/tmp}/target-$f.png" --size 1920x1080 \
    --ambient 40 --hdr-format "$f" --profile | grep -E '^(lighting|luminance|bloom|tonemap|frame|hdr)'
done
echo "== HdrDisplay: the tone-mapping pass writing sRGB (RGBA8) vs PQ and HLG (RGBA16) at 1080p"
for d in sdr pq hlg; do
  echo "-- --display $d"
  build/release/apps/chiaro/chiaro render builtin -o "${OUT:-/tmp}/display-$d.png" --size 1920x1080 \
    --display "$d" --profile | grep -E '^(tonemap|frame)'
done
echo "== LocalToneMap: reinhard-local's GPU passes (luminance, 9 blurs, scale selection) and"
echo "   durand02's bilateral grid (range, splat, 3 blurs, slice, percentiles, output) against"
echo "   the global reinhard curve at 1080p (goal <= 0.5 ms on an H100-class GPU)"
for op in reinhard reinhard-local durand02; do
  echo "-- --op $op"
  build/release/apps/chiaro/chiaro render builtin -o "${OUT:-/tmp}/local-$op.png" --size 1920x1080 \
    --op "$op" --profile | grep -E '^(tonemap|frame)'
done
echo "== Shadows and fog at 1080p: the atlas (the room's sun cascades, 3 lamps, the desk lamp),"
echo "   the shadow mask per filter, and the froxel fog (goal <= 1 ms at 1080p on an H100-class GPU)"
for f in hard pcf pcss; do
  echo "-- --shadow-filter $f"
  build/release/apps/chiaro/chiaro render builtin -o "${OUT:-/tmp}/shadows-$f.png" --size 1920x1080 \
    --frames 3 --shadow-filter "$f" --profile | grep -E '^(shadow|shadowMask|lighting|frame)'
done
echo "-- --fog-density 0.05 (240x135x64 froxels)"
build/release/apps/chiaro/chiaro render builtin -o "${OUT:-/tmp}/fog.png" --size 1920x1080 --frames 3 \
  --fog-density 0.05 --profile | grep -E '^(fog|lighting|frame)'
echo "-- --clouds 0.4 at 1080p, looking at the sky (goal <= 1.5 ms on an H100-class GPU; frames 2"
echo "   and 3 march once, the first frame four times)"
build/release/apps/chiaro/chiaro render builtin:spheres -o "${OUT:-/tmp}/clouds.png" --size 1920x1080 \
  --frames 3 --sky preetham --sun-elevation 15 --clouds 0.4 --camera 0,1.5,6,0,3.5,-6,0,1,0,80 \
  --profile | grep -E '^(clouds|lighting|frame)'
echo "-- the issue's load: 4 cascades + 8 spot + 4 point lights would need a scene with them;"
echo "   shadow eval times the room's maps (all, cascades alone) and the mask at 1080p"
build/release/apps/chiaro/chiaro shadow eval builtin -o "${OUT:-/tmp}/shadow-eval" --size 640x360 \
  --views 2 --time-size 1920x1080 | tail -4
echo "== direct volume rendering: a 512^3 CT phantom (int16) at 1080p, ct-bone, ct-skin and the"
echo "   two-dimensional ct-boundaries"
echo "   (goal <= 4 ms on an H100-class GPU); the volume pass's GPU time and the frame's"
build/release/apps/chiaro/chiaro volume phantom -q --size 512 -o "${OUT:-/tmp}/head512.nrrd"
for tf in ct-bone ct-skin ct-boundaries; do
  build/release/apps/chiaro/chiaro volume render "${OUT:-/tmp}/head512.nrrd" --transfer "$tf" \
    --size 1920x1080 -o "${OUT:-/tmp}/dvr-$tf.png" --stats-json "${OUT:-/tmp}/dvr-$tf.json" -q
  grep -E '"(gpu|volume_ms|frame_ms|light_ms)"' "${OUT:-/tmp}/dvr-$tf.json" | tr -d '\n'; echo
done
