#!/usr/bin/env bash
# `make demo`: tone-maps the bundled default HDR images with every operator and draws the
# contact sheets. Writes out/tonemap/. Usage: scripts/demo.sh BUILD_DIR
set -euo pipefail
build=${1:-build/release}
chiaro="$build/apps/chiaro/chiaro"
# Default data: CC0 HDR environment maps from Debian's blender-data (installed by
# scripts/install-deps.sh); see data/README.md.
worlds=/usr/share/blender/datafiles/studiolights/world
main="$worlds/interior.exr"
[[ -x $chiaro ]] || { echo "demo: $chiaro not built" >&2; exit 2; }
[[ -f $main ]] || { echo "demo: $main missing (is blender-data installed? run scripts/install-deps.sh)" >&2; exit 2; }

out=out/tonemap
rm -rf "$out"
mkdir -p "$out"
ops=$("$chiaro" operators --names) # every operator, from the registry

"$chiaro" info --json "$main" >"$out/interior-info.json"
for op in $ops; do
  curve=()
  [[ $op != reinhard-local && $op != segmented && $op != durand02 ]] && curve=(--curve-csv "$out/interior-$op-curve.csv")
  "$chiaro" -q tonemap "$main" "$out/interior-$op.png" --op "$op" \
    --stats-json "$out/interior-$op.json" "${curve[@]}"
done
# Ward 1997 with every human-vision option (pcond -h), and a 16-bit blue-noise-dithered
# Reinhard for comparison of encodings.
"$chiaro" -q tonemap "$main" "$out/interior-ward-histogram-human.png" --op ward-histogram --human \
  --stats-json "$out/interior-ward-histogram-human.json" --curve-csv "$out/interior-ward-histogram-human-curve.csv"
"$chiaro" -q tonemap "$main" "$out/interior-reinhard-16bit.png" --bits 16 --dither blue-noise
# For an HDR display: BT.2100 PQ at 1000 cd/m² as a 16-bit PNG (cICP) and HLG as a 10-bit AVIF.
"$chiaro" -q tonemap "$main" "$out/interior-pq.png" --display pq --peak-nits 1000
"$chiaro" -q tonemap "$main" "$out/interior-hlg.avif" --display hlg --peak-nits 1000
"$chiaro" -q compare "$main" -o "$out/interior-sheet.png" --plot "$out/interior-curves.png" --columns 3 --tile-width 400 \
  --quality --json "$out/interior-sheet.json"
for w in sunset night city; do
  [[ -f $worlds/$w.exr ]] && "$chiaro" -q compare "$worlds/$w.exr" -o "$out/$w-sheet.png" --columns 3 --tile-width 400
done

echo "demo: wrote $(ls "$out" | wc -l) files to $out/"
echo "  contact sheet: $out/interior-sheet.png   curves: $out/interior-curves.png"
# A batch in one process: every bundled environment map with Drago's operator, the next
# file read while this one is written (docs/distributed.md). Writes out/batch/.
rm -rf out/batch
"$chiaro" tonemap "$worlds"/*.exr -o out/batch/ --op drago --suffix _drago --stats-json out/batch.json
python3 - "$out" <<'PY' 2>/dev/null || true
import json, sys, glob, os
rows = []
for f in sorted(glob.glob(os.path.join(sys.argv[1], "interior-*.json"))):
    if f.endswith("-info.json"): continue
    j = json.load(open(f))
    extra = f"key {j['key']:.3f}, white {j['white']:.3g}" if "white" in j else ""
    t = j["timings_ms"]
    name = os.path.basename(f)[len("interior-"):-len(".json")]
    rows.append(f"  {name:<22} read {t['read']:6.1f} ms  tone-map {t['tonemap']:6.1f} ms  write {t['write']:6.1f} ms  {extra}")
print("\n".join(rows))
PY

# Ray-traced ambient occlusion of the generated demo scene (a floor with a sphere, a torus,
# a box and a small sphere in the box's corner): the AO map and a glTF that uses it, per-
# vertex AO, and the per-pixel ground truth from the default camera. Writes out/ao/.
ao=out/ao
rm -rf "$ao"
mkdir -p "$ao"
"$chiaro" ao bake builtin:demo -o "$ao/demo_ao.png" --resolution 1024 --samples 128 --bent-normals \
  --gltf "$ao/demo_ao.glb" --stats-json "$ao/bake-texel.json"
"$chiaro" ao bake builtin:demo -o "$ao/demo_vertex_ao.ply" --samples 64 --stats-json "$ao/bake-vertex.json"
cam=(--eye 4.2,3.4,5.6 --target 0.1,0.4,-0.3 --fov 38)
"$chiaro" ao render builtin:demo -o "$ao/demo_render.png" --size 960x540 --samples 128 --exr "${cam[@]}" \
  --stats-json "$ao/render.json"
"$chiaro" ao render builtin:demo -o "$ao/demo_render_local.png" --size 960x540 --samples 128 "${cam[@]}" \
  --max-distance local --falloff smooth
echo "demo: wrote $(ls "$ao" | wc -l) files to $ao/"
echo "  AO map: $ao/demo_ao.png (glTF with it: $ao/demo_ao.glb)   per-pixel AO: $ao/demo_render.png"

# The GPU renderer (headless EGL; llvmpipe here): the built-in scene as a still with its HDR
# frame, and a short walk from the dim room into the sunlit yard that shows the eye adapting.
# Writes out/render/.
rd=out/render
rm -rf "$rd"
mkdir -p "$rd"
"$chiaro" -q render -o "$rd/room.png" --size 1280x720 --hdr-out "$rd/room_hdr.exr" \
  --stats-json "$rd/room.json" --profile >"$rd/room-profile.txt"
"$chiaro" -q render -o "$rd/walk.png" --size 480x270 --frames 48 --fps 12 --stats-json "$rd/walk.json"
"$chiaro" -q tonemap "$rd/room_hdr.exr" "$rd/room_cpu_reinhard.png" # the CPU operator on the same frame
# Reinhard's local operator on the GPU (dodging and burning every frame).
"$chiaro" -q render -o "$rd/room_reinhard_local.png" --size 960x540 --op reinhard-local
# Durand's bilateral operator on the GPU's bilateral grid: the window's sky kept, the room darker.
"$chiaro" -q render -o "$rd/room_durand02.png" --size 960x540 --op durand02
# Screen-space AO (GTAO) in the renderer, with its AO buffer.
"$chiaro" -q render -o "$rd/room_gtao.png" --size 1280x720 --ao gtao --ao-guard-band 64 \
  --ao-out "$rd/room_gtao_ao.png" --graph "$rd/frame-graph.png" --profile >"$rd/room-gtao-profile.txt"
echo "demo: wrote $(ls "$rd" | wc -l) files to $rd/ (per-pass GPU times: $rd/room-profile.txt, with GTAO: $rd/room-gtao-profile.txt; the frame graph: $rd/frame-graph.png)"

# Image-based lighting and the sky (docs/rendering.md#image-based-lighting-and-the-sky): a
# sheet per bundled environment (the map, its SH9 irradiance, metal spheres at three
# roughnesses), Preetham's sky at three sun elevations, and the spheres test card lit by an
# environment and by the sky. Writes out/env/.
ev=out/env
rm -rf "$ev"
mkdir -p "$ev"
for w in city courtyard forest interior night studio sunrise sunset; do
  [[ -f $worlds/$w.exr ]] || continue
  "$chiaro" -q env "$worlds/$w.exr" -o "$ev/$w" --size 64 --levels 6 --samples 128 \
    --irradiance-json "$ev/$w-irradiance.json"
  cp "$ev/$w/preview.png" "$ev/$w-sheet.png"
done
for e in 5 20 60; do
  "$chiaro" -q env sky --sun-elevation "$e" --sun-azimuth 135 --size 1024x512 -o "$ev/sky-$e.exr"
  "$chiaro" -q env "$ev/sky-$e.exr" -o "$ev/sky-$e" --size 64 --levels 6 --samples 128 \
    --irradiance-json "$ev/sky-$e-irradiance.json"
  cp "$ev/sky-$e/preview.png" "$ev/sky-$e-sheet.png"
  "$chiaro" -q render builtin:spheres -o "$ev/spheres-sky-$e.png" --size 960x540 --sky preetham \
    --sun-elevation "$e" --ao gtao --no-adaptation
done
"$chiaro" -q render builtin:spheres -o "$ev/spheres-city.png" --size 960x540 --environment "$worlds/city.exr" --ao gtao
"$chiaro" -q render builtin:spheres -o "$ev/spheres-studio.png" --size 960x540 --environment "$worlds/studio.exr" \
  --background blur:0.6 --ao gtao
# A time of day: the sun rising from 2° to 60° over 8 frames; the sky, its prefiltered cube
# and the shadow map follow every frame.
"$chiaro" -q render builtin:spheres -o "$ev/day.png" --size 480x270 --sky preetham --sun-elevation 2 \
  --sun-elevation-end 60 --frames 8 --fps 2 --ao gtao
# The DirectX HDRCubeMap sample's scene: a mirror sphere, a thick glass torus and a thin
# glass bubble reflecting and refracting the environment.
"$chiaro" -q render builtin:cubemap -o "$ev/cubemap-courtyard.png" --size 960x540 --environment "$worlds/courtyard.exr" --no-adaptation
"$chiaro" -q render builtin:cubemap -o "$ev/cubemap-city.png" --size 960x540 --environment "$worlds/city.exr" \
  --environment-rotation 120 --no-adaptation
# The AO demo mesh under the default sky (no lights of its own): AO where the parts meet.
"$chiaro" -q render builtin:demo -o "$ev/demo-sky.png" --size 960x540 --ao gtao --no-adaptation
"$chiaro" -q render builtin:demo -o "$ev/demo-sky-noao.png" --size 960x540 --no-adaptation
# The shared test data, where this machine has it: the helmet in an environment, Sponza
# under the sky at three sun elevations.
shared=../shared/data/mesh
if [[ -f $shared/DamagedHelmet/DamagedHelmet.gltf ]]; then
  "$chiaro" -q render "$shared/DamagedHelmet/DamagedHelmet.gltf" -o "$ev/helmet-courtyard.png" --size 960x720 \
    --environment "$worlds/courtyard.exr" --ao gtao
  "$chiaro" -q render "$shared/DamagedHelmet/DamagedHelmet.gltf" -o "$ev/helmet-sky.png" --size 960x720 --ao gtao
fi
if [[ -f $shared/sponza_decimated_187k.glb ]]; then
  for e in 10 35 70; do
    "$chiaro" -q render "$shared/sponza_decimated_187k.glb" -o "$ev/sponza-sky-$e.png" --size 960x540 \
      --camera 9,1.8,-0.5,-8,4.5,0.5,0,1,0,70 --sky preetham --sun-elevation "$e" --sun-azimuth 60 \
      --ao gtao --ao-radius 1
  done
fi
echo "demo: wrote $(ls "$ev" | wc -l) files to $ev/ (sheets: $ev/*-sheet.png; renders: $ev/spheres-*.png)"

# The screen-space AO methods against the ray-traced reference, small (the full comparison
# of docs/ao.md is scripts/ao-eval.sh). Writes out/ao-eval/.
ae=out/ao-eval
rm -rf "$ae" "$ae-environment"
"$chiaro" -q ao eval builtin -o "$ae" --views 2 --size 480x270 --gt-samples 128 --max-distance 0.5 \
  --time-size 960x540 --tile 240 --methods crytek,hemisphere,hbao,gtao,gtao+guardband,gtao+noblur
echo "demo: wrote $ae/ (sheet.png, results.md, results.json)"
cat "$ae/results.md"
# Do bent normals improve environment lighting? Each method's diffuse lighting by the sky
# (its disc left out) against Embree's shadowed irradiance (docs/ao.md).
"$chiaro" -q env sky --no-sun-disc --sun-elevation 40 --size 512x256 -o "$ev/sky-40-nodisc.exr"
"$chiaro" -q ao eval builtin -o "$ae-environment" --views 2 --size 480x270 --gt-samples 128 --max-distance 0.5 \
  --no-timing --methods hbao,gtao --environment "$ev/sky-40-nodisc.exr"
echo "demo: wrote $ae-environment/ (results.md: diffuse lighting with and without bent normals)"
sed -n '/Diffuse lighting/,$p' "$ae-environment/results.md"

# The interactive viewer, driven by a script (the same events a person's mouse and keys
# give): the panels, the resource inspector, an orbit, ray-traced AO on demand and its
# error map. Under a private Xvfb when there is no display. Writes out/viewer/.
vw=out/viewer
rm -rf "$vw"
mkdir -p "$vw"
cat >"$vw/session.json" <<JSON
[{"wait": 8}, {"screenshot": "$vw/panels.png", "ui": true},
 {"set": {"name": "inspect", "value": "hdr"}}, {"wait": 2},
 {"screenshot": "$vw/inspector-hdr.png", "ui": true},
 {"set": {"name": "inspect", "value": "none"}},
 {"drag": {"from": [700, 360], "to": [820, 330], "frames": 8}}, {"wait": 2},
 {"screenshot": "$vw/orbit.png"}, {"hdr": "$vw/orbit.exr"},
 {"ground-truth": {"samples": 64}}, {"wait": 2},
 {"screenshot": "$vw/ground-truth.png", "ui": true},
 {"stats": "$vw/stats.json"}]
JSON
XVFB_SCREEN=1280x720x24 bash scripts/with-xvfb.sh "$chiaro" -q view builtin --size 1280x720 \
  --ambient 40 --ao gtao --script "$vw/session.json" --capture-dir "$vw" ||
  echo "demo: the viewer needs an X server (Xvfb): out/viewer/ skipped" >&2
echo "demo: wrote $vw/ (panels.png, inspector-hdr.png, orbit.png, ground-truth.png, stats.json)"

# The DirectX HDRFormats sample, measured: what each HDR texel encoding does to the bundled
# environments and to a frame of the renderer in cd/m² (error heat maps and figures;
# docs/hdr-samples.md's table comes from these JSON files). Writes out/hdr-samples/.
hs=out/hdr-samples
rm -rf "$hs"
mkdir -p "$hs"
"$chiaro" -q render builtin --size 640x360 --ambient 40 -o "$hs/frame.png" --hdr-out "$hs/frame.exr"
for w in interior sunrise night; do
  [[ -f $worlds/$w.exr ]] && "$chiaro" -q formats "$worlds/$w.exr" --json "$hs/formats-$w.json" \
    -o "$hs/formats-$w.png"
done
"$chiaro" formats "$hs/frame.exr" --json "$hs/formats-frame.json" -o "$hs/formats-frame.png"
echo "demo: wrote $hs/ (formats-*.png: error heat maps per encoding; formats-*.json)"

# The HDRLighting sample's glare presets on the built-in room (the windows and the sunlit
# floor), Spencer's glare of the eye and the blue shift of night vision on the night sky,
# and the HDRPipeline views of a walk from the dim room into the sunlit yard.
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
label() { # label IMAGE TEXT: the text drawn into the image's top-left corner
  oiiotool "$1" --text:x=8:y=24:size=18:color=1,1,1:font="$font" "$2" -o "$1" 2>/dev/null || true
}
glares=(none bloom camera natural cheap-lens cross-screen spectral-cross snow-cross
  spectral-snow-cross sunny-cross spectral-sunny-cross cine-vertical cine-horizontal spencer)
tiles=()
for g in "${glares[@]}"; do
  "$chiaro" -q render builtin --size 480x270 --ambient 40 --glare "$g" -o "$hs/glare-$g.png"
  label "$hs/glare-$g.png" "--glare $g"
  tiles+=("$hs/glare-$g.png")
done
tiles+=("$hs/glare-none.png") # 15 tiles: 5 x 3
oiiotool "${tiles[@]}" --mosaic:pad=4 5x3 -o "$hs/glare-sheet.png"
"$chiaro" -q glare "$worlds/night.exr" "$hs/night-spencer-scotopic.exr" --fov 90 --vision scotopic \
  --json "$hs/night-spencer-scotopic.json"
"$chiaro" -q glare "$worlds/night.exr" "$hs/night-spencer-photopic.exr" --fov 90 --vision photopic
"$chiaro" -q tonemap "$worlds/night.exr" "$hs/night.png"
"$chiaro" -q tonemap "$hs/night-spencer-photopic.exr" "$hs/night-spencer-photopic.png"
"$chiaro" -q tonemap "$hs/night-spencer-scotopic.exr" "$hs/night-spencer-scotopic.png"
"$chiaro" -q tonemap "$worlds/night.exr" "$hs/night-blue-shift.png" --blue-shift --nits-per-unit 1
label "$hs/night.png" "night.exr, Reinhard"
label "$hs/night-spencer-photopic.png" "+ glare of the eye (Spencer 1995), photopic"
label "$hs/night-spencer-scotopic.png" "+ glare of the eye, scotopic: the lenticular halo"
label "$hs/night-blue-shift.png" "+ blue shift at 0.03 cd/m2 (tonemap --blue-shift)"
oiiotool "$hs/night.png" "$hs/night-spencer-photopic.png" "$hs/night-spencer-scotopic.png" \
  "$hs/night-blue-shift.png" --mosaic:pad=4 2x2 -o "$hs/night-sheet.png"
# The renderer's own HDR target in each storage (render --hdr-format): the same room (its
# sunlit windows 10 stops over it), 32 bits a pixel instead of RGBA16F's 64, pre-exposed; the
# fixed-range RGBM6 and RGBD clip the sky, and without pre-exposure RGBM6 clips at 6 cd/m².
targets=(rgba16f rgbe8 logluv32 logluv24 rgb9e5 r11g11b10f rgbm6 rgbd)
tiles=()
for t in "${targets[@]}"; do
  "$chiaro" -q render builtin --size 480x270 --hdr-format "$t" -o "$hs/target-$t.png" \
    --stats-json "$hs/target-$t.json"
  label "$hs/target-$t.png" "--hdr-format $t"
  tiles+=("$hs/target-$t.png")
done
"$chiaro" -q render builtin --size 480x270 --hdr-format rgbm6 --no-pre-exposure \
  -o "$hs/target-rgbm6-no-pre-exposure.png"
label "$hs/target-rgbm6-no-pre-exposure.png" "rgbm6 --no-pre-exposure"
tiles+=("$hs/target-rgbm6-no-pre-exposure.png")
oiiotool "${tiles[@]}" --mosaic:pad=4 3x3 -o "$hs/target-sheet.png"
# 8 frames (0.23 s): the eye is still adapting to the yard, so the windows glare.
"$chiaro" -q render builtin --size 640x360 --ambient 40 --glare camera --frames 8 \
  -o "$hs/walk.png" --dump "$hs/stages" --dump-sheet "$hs/pipeline-sheet.png"
rm -f "$hs"/walk_000?.png # keep the stages, not every frame of the walk
echo "demo: wrote $hs/ (glare-sheet.png, night-sheet.png, target-sheet.png, pipeline-sheet.png, stages/)"

# Shadows for every light and volumetric fog (docs/rendering.md, "Shadows and volumetric fog"):
# the room's shadow masks against Embree's visibility from the same lights (sun, lamps, desk
# lamp), the three filters side by side, and light shafts through the windows in fog, under
# the room's sun and under Preetham's sky at three sun elevations; volumetric clouds at three
# times of day. Writes out/shadows/.
sh=out/shadows
rm -rf "$sh"
mkdir -p "$sh"
"$chiaro" -q shadow eval builtin -o "$sh/eval" --size 480x270 --views 3 --no-timing
tiles=()
for f in hard pcf pcss; do
  "$chiaro" -q render builtin -o "$sh/filter-$f.png" --size 640x360 --shadow-filter "$f" --light-radius 0.15
  label "$sh/filter-$f.png" "--shadow-filter $f"
  tiles+=("$sh/filter-$f.png")
done
"$chiaro" -q render builtin -o "$sh/fog.png" --size 640x360 --fog-density 0.05
label "$sh/fog.png" "--fog-density 0.05 (light shafts)"
tiles+=("$sh/fog.png")
oiiotool "${tiles[@]}" --mosaic:pad=4 2x2 -o "$sh/shadows-sheet.png"
"$chiaro" -q render builtin -o "$sh/room-fog.png" --size 1280x720 --fog-density 0.05 --profile >"$sh/room-fog-profile.txt"
tiles=()
for e in 10 25 45; do
  "$chiaro" -q render builtin -o "$sh/fog-sky-$e.png" --size 480x270 --sky preetham --sun-elevation "$e" \
    --sun-azimuth 0 --fog-density 0.03 --fog-height 1.5 --fog-height-falloff 0.3
  label "$sh/fog-sky-$e.png" "sun at ${e} degrees, height fog"
  tiles+=("$sh/fog-sky-$e.png")
done
oiiotool "${tiles[@]}" --mosaic:pad=4 3x1 -o "$sh/fog-sky-sheet.png"
# Volumetric clouds under Preetham's sky at three times of day, looking towards the sun: the
# low sun's orange light, silver linings, dark bases; then the sun rising from 3° to 50° over
# 8 frames with the clouds drifting, and the room without clouds and in a cloud's shadow.
tiles=()
for e in 4 15 50; do
  "$chiaro" -q render builtin:spheres -o "$sh/clouds-$e.png" --size 480x270 --sky preetham \
    --sun-elevation "$e" --sun-azimuth 20 --clouds 0.4 --camera 0,1.5,6,0,3.5,-6,0,1,0,80
  label "$sh/clouds-$e.png" "--clouds 0.4, sun at ${e} degrees"
  tiles+=("$sh/clouds-$e.png")
done
oiiotool "${tiles[@]}" --mosaic:pad=4 3x1 -o "$sh/clouds-sheet.png"
"$chiaro" -q render builtin:spheres -o "$sh/clouds-day.png" --size 320x180 --sky preetham --sun-elevation 3 \
  --sun-elevation-end 50 --sun-azimuth 20 --frames 8 --fps 1 --clouds 0.4 --cloud-wind 60,0 \
  --camera 0,1.5,6,0,3.5,-6,0,1,0,80
oiiotool "$sh"/clouds-day_*.png --mosaic:pad=4 4x2 -o "$sh/clouds-day-sheet.png"
"$chiaro" -q render builtin -o "$sh/room-clear.png" --size 640x360
label "$sh/room-clear.png" "no clouds"
"$chiaro" -q render builtin -o "$sh/room-clouds.png" --size 640x360 --clouds 0.4 --profile >"$sh/room-clouds-profile.txt"
label "$sh/room-clouds.png" "--clouds 0.4: the room in a cloud's shadow"
oiiotool "$sh/room-clear.png" "$sh/room-clouds.png" --mosaic:pad=4 2x1 -o "$sh/room-clouds-sheet.png"
echo "demo: wrote $sh/ (eval/sheet.png and results.json: masks vs rays; shadows-sheet.png; room-fog.png; fog-sky-sheet.png; clouds-sheet.png; clouds-day-sheet.png; room-clouds-sheet.png)"

# Object-space AO and precomputed radiance transfer (docs/ao.md#object-space-ao-and-prt):
# the disk, hemicube and PRT AO of two meshes against the ray-traced oracle per vertex, and
# the demo mesh relit by PRT under the courtyard turning about it (8 frames: SH rotation, no
# rebake), with PRT's error against ray-traced environment lighting.
# Writes out/object-ao/.
oa=out/object-ao
rm -rf "$oa"
mkdir -p "$oa"
# (--scaling would add the time-against-vertices plot of docs/ao.md: 40 s more.)
"$chiaro" -q ao eval --vertex builtin:demo -o "$oa/vertex-eval" --samples 64 --gt-samples 1024 --tile 320
cat "$oa/vertex-eval/results.md"
# The hemicube draws the mesh 5 times a vertex (slow on llvmpipe): on the small mesh.
"$chiaro" -q ao eval --vertex builtin:sphere-on-plane -o "$oa/vertex-eval-hemicube" --tile 320 \
  --methods raytraced,disks,disks-hier,hemicube,prt
cat "$oa/vertex-eval-hemicube/results.md"
# The deforming bar's disk AO, recomputed every frame (elements, tree, one pass) as it bends.
"$chiaro" -q ao animate -o "$oa/deforming.png" --frames 8 --stats-json "$oa/deforming.json"
oiiotool "$oa"/deforming_000?.png --mosaic:pad=4 4x2 -o "$oa/deforming-sheet.png"
# The same bar in the renderer under the courtyard: the disk AO a pass of the frame, per
# vertex, recomputed as the mesh bends (top), against no AO (bottom).
"$chiaro" -q render builtin:deforming --ao disks --frames 4 --size 480x270 \
  --environment "$worlds/courtyard.exr" -o "$oa/render-disks.png" --stats-json "$oa/render-disks.json"
"$chiaro" -q render builtin:deforming --frames 4 --size 480x270 \
  --environment "$worlds/courtyard.exr" -o "$oa/render-no-ao.png"
tiles=()
for kind in disks no-ao; do
  for f in 0 1 2 3; do
    label "$oa/render-${kind}_000$f.png" "frame $f, $( [ $kind = disks ] && echo 'render --ao disks' || echo 'no AO')"
    tiles+=("$oa/render-${kind}_000$f.png")
  done
done
oiiotool "${tiles[@]}" --mosaic:pad=4 4x2 -o "$oa/render-disks-sheet.png"
# Per-pixel disk AO (the triangle tree at every pixel; on the CPU under llvmpipe) against the
# ray tracer and GTAO in the built-in room, with the same max distance.
"$chiaro" -q ao eval builtin --methods gtao,disks-pixel -o "$oa/pixel-eval" --size 480x270 \
  --views 2 --gt-samples 256 --time-size 960x540
cat "$oa/pixel-eval/results.md"
# Indirect light from the disks: the Cornell box lit by one lamp, without and with two bounces.
"$chiaro" -q render builtin:cornell --size 480x360 -o "$oa/cornell-direct.png"
"$chiaro" -q render builtin:cornell --size 480x360 --indirect disks --indirect-bounces 2 \
  -o "$oa/cornell-indirect.png" --stats-json "$oa/cornell-indirect.json"
label "$oa/cornell-direct.png" "direct light only"
label "$oa/cornell-indirect.png" "--indirect disks --indirect-bounces 2"
oiiotool "$oa/cornell-direct.png" "$oa/cornell-indirect.png" --mosaic:pad=4 2x1 -o "$oa/cornell-sheet.png"
"$chiaro" -q prt bake builtin:demo -o "$oa/demo_prt.ply" --order 4 --samples 512 --bounces 2 \
  --stats-json "$oa/prt-bake.json"
"$chiaro" -q prt render "$oa/demo_prt.ply" -o "$oa/prt-courtyard.png" --environment "$worlds/courtyard.exr" \
  --frames 8 --size 480x270 --stats-json "$oa/prt-render.json"
# PRT per texel: transfer maps of the same rays, rendered per pixel beside the per-vertex bake.
"$chiaro" -q prt bake builtin:demo -o "$oa/demo_maps.exr" --resolution 256 --samples 512 --bounces 2
"$chiaro" -q prt render "$oa/demo_maps.exr" --mesh builtin:demo -o "$oa/prt-maps.png" \
  --environment "$worlds/courtyard.exr" --size 480x270
"$chiaro" -q prt render "$oa/demo_prt.ply" -o "$oa/prt-vertex.png" --environment "$worlds/courtyard.exr" --size 480x270
label "$oa/prt-vertex.png" "PRT per vertex"
label "$oa/prt-maps.png" "PRT per texel (256x256 maps)"
oiiotool "$oa/prt-vertex.png" "$oa/prt-maps.png" --mosaic:pad=4 2x1 -o "$oa/prt-maps-sheet.png"
tiles=()
for f in 0 1 2 3 4 5 6 7; do
  label "$oa/prt-courtyard_000$f.png" "environment turned $((f * 45)) degrees"
  tiles+=("$oa/prt-courtyard_000$f.png")
done
oiiotool "${tiles[@]}" --mosaic:pad=4 4x2 -o "$oa/prt-courtyard-sheet.png"
"$chiaro" prt eval builtin:demo --environment "$worlds/courtyard.exr" --samples 512 --reference-samples 1024 \
  --stats-json "$oa/prt-eval-courtyard.json" | tee "$oa/prt-eval-courtyard.txt"
echo "demo: wrote $oa/ (vertex-eval*/sheet.png, pixel-eval/sheet.png, deforming-sheet.png, render-disks-sheet.png, cornell-sheet.png, prt-courtyard-sheet.png, prt-maps-sheet.png, prt-eval-courtyard.txt)"

# Volumes: a CT head phantom made here (Hounsfield units, int16 NRRD), its bone isosurface
# by Flying Edges with per-vertex AO, and direct volume rendering on the GPU with three
# transfer-function presets (one over value × gradient), lit by a sun and the sky in cd/m². Writes out/volume/.
vo=out/volume
rm -rf "$vo"
mkdir -p "$vo"
"$chiaro" -q volume phantom --size 192 -o "$vo/head.nrrd"
"$chiaro" volume info "$vo/head.nrrd" | tee "$vo/head-info.txt"
"$chiaro" -q volume iso "$vo/head.nrrd" --value 300 --ao 64 --ao-distance 80 -o "$vo/skull.glb" \
  --stats-json "$vo/skull.json"
"$chiaro" -q volume iso "$vo/head.nrrd" --value 300 -o "$vo/skull.ply"
"$chiaro" -q ao render "$vo/skull.ply" -o "$vo/skull-ao.png" --up 0,0,1 --eye 130,-520,110 \
  --target 0,0,-10 --fov 35 --size 640x640 --samples 64 --max-distance 80 --exr
# The AO (1 = open) on a grey background, where the depth says there is no surface (0), so
# the skull's open outer surface does not vanish into a white page.
oiiotool "$vo/skull-ao.png" --subc 0.3 "$vo/skull-ao_depth.exr" --mulc 1e6 --clamp:min=0:max=1 --mul \
  --addc 0.3 --ch 0,0,0 --chnames R,G,B -d uint8 -o "$vo/skull-ao.png"
"$chiaro" -q volume render "$vo/head.nrrd" --transfer ct-bone -o "$vo/dvr-bone.png" --size 640x640 \
  --stats-json "$vo/dvr-bone.json"
"$chiaro" -q volume render "$vo/head.nrrd" --transfer ct-skin -o "$vo/dvr-skin.png" --size 640x640
# Two-dimensional (value × gradient magnitude): the air-skin boundary as glass over bone.
"$chiaro" -q volume render "$vo/head.nrrd" --transfer ct-boundaries -o "$vo/dvr-boundaries.png" \
  --size 640x640
label "$vo/skull-ao.png" "isosurface at 300 HU (Flying Edges): ray-traced AO"
label "$vo/dvr-bone.png" "direct volume rendering: ct-bone"
label "$vo/dvr-skin.png" "direct volume rendering: ct-skin"
label "$vo/dvr-boundaries.png" "2-D transfer function (value x gradient): ct-boundaries"
# The same isosurface as surfels (EWA-style splats of its vertices) beside its mesh.
"$chiaro" -q volume splat "$vo/head.nrrd" --value 300 -o "$vo/surfels.png" --mesh-out "$vo/mesh.png" \
  --size 640x640 --stats-json "$vo/surfels.json"
label "$vo/mesh.png" "the isosurface as triangles"
label "$vo/surfels.png" "the same as surfels (splatted)"
oiiotool "$vo/skull-ao.png" "$vo/dvr-bone.png" "$vo/dvr-skin.png" "$vo/dvr-boundaries.png" \
  --mosaic:pad=4 2x2 -o "$vo/volume-sheet.png"
oiiotool "$vo/mesh.png" "$vo/surfels.png" --mosaic:pad=4 2x1 -o "$vo/surfels-sheet.png"
echo "demo: wrote $vo/ (volume-sheet.png, surfels-sheet.png, skull.glb with per-vertex AO, head.nrrd)"
