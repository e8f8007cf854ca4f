#!/usr/bin/env bash
# Compiles the shared headers of shaders/common/ as GLSL 450 (compute stage) with
# glslangValidator, calling every function once, so a formula that is valid C++ but not
# GLSL (log10, double literals, C++-only syntax) fails the build's tests here rather than
# in the GPU renderer. Exit 77 (CTest "skipped") when glslangValidator is missing.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
command -v glslangValidator >/dev/null || { echo "glslangValidator not installed: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
{
  printf '#version 450\n#define CHIARO_FN\n#define CHIARO_CONST const\n'
  cat "$here/common/color.glsl" "$here/common/tone_curves.glsl" "$here/common/sampling.glsl" "$here/common/global_tone_map.glsl" "$here/common/exposure.glsl"
  cat <<'GLSL'
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Out { vec4 v[]; };
void main() {
    vec3 c = vec3(0.5);
    v[0] = vec4(acesNarkowicz(c) + acesHill(c) + hable(c) + pbrNeutral(c) + agx(c), 1.0);
    v[1] = vec4(reinhardExtended(0.5, 4.0), wardContrastScale(10.0, 100.0),
                drago2003(1.0, 10.0, 0.85, 1.0), luminance(c));
    v[2] = vec4(srgbOetf(c), srgbEotf(0.5));
    v[3] = vec4(rec709ToXyz(c) + xyzToRec709(c), 1.0);
    vec2 u = scrambledSobol2(3u, sobolSeeds(hashPcg(7u))) + random2(1u, 2u);
    v[6] = vec4(ev100FromLuminance(2.0), luminanceFromEv100(3.0), 0.0, 1.0);
    v[5] = vec4(globalToneMap(kToneReinhard, c, 1.0, 1.0, 4.0, 1.0, 0.85, 1.0), 1.0);
    v[4] = vec4(frameAround(normalize(c)) * cosineHemisphere(u), float(owenScramble(5u, 9u)));
}
GLSL
} >"$work/shared.comp"
glslangValidator -S comp "$work/shared.comp"
echo "shaders/common compiles as GLSL 450"
