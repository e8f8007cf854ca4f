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
  printf '#version 450\n#define CHIARO_FN\n#define CHIARO_CONST const\n#define CHIARO_PRECISE precise\n'
  cat "$here/common/color.glsl" "$here/common/tone_curves.glsl" "$here/common/sampling.glsl" "$here/common/global_tone_map.glsl" "$here/common/exposure.glsl" "$here/common/lighting.glsl" "$here/common/ssao_noise.glsl" "$here/common/dither.glsl" "$here/common/tonemap_params.glsl" "$here/common/ssao_params.glsl" "$here/common/lighting_params.glsl" "$here/common/blue_shift.glsl" "$here/common/durand.glsl" "$here/common/durand_params.glsl" "$here/common/disk_ao.glsl" "$here/common/hemicube.glsl" "$here/common/view_position.glsl" "$here/common/shadow_params.glsl"
  cat <<'GLSL'
#define SsaoDepthSource int
float ssaoFetchDepth(SsaoDepthSource src, vec2 pixel, int lod) { return pixel.x + float(lod); }
float ssaoFetchBlurredDepth(SsaoDepthSource src, vec2 pixel) { return pixel.y; }
uvec2 hdrLogLuvRow(int row) { return uvec2(floatBitsToUint(0.1f), 10u | (uint(row) << 16u)); }
GLSL
  cat "$here/common/hdr_encodings.glsl" "$here/common/pre_exposure.glsl" "$here/common/hdr_display.glsl"
  sed '/#include/d' "$here/common/ssao.glsl" "$here/common/ibl.glsl" "$here/common/sh9.glsl" "$here/common/sh.glsl" "$here/common/fog.glsl" "$here/common/clouds.glsl" "$here/common/dvr.glsl" "$here/common/volume_params.glsl" "$here/common/surfel.glsl"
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
    GlobalCurve gc = GlobalCurve(kToneReinhard, 0.0, kWhiteAuto, 1.0, 1.0, 1.0, 100.0, 1.0, 0.85);
    GlobalExposure ge = exposureScale(gc, FrameLuminance(1.0, 0.01, 100.0, 200.0));
    ToneMapOutput to = ToneMapOutput(kSignalPq, kDitherOrdered, kFrameFromBlock, 1, 1000.0, 1.0 / 65535.0, 0, 0);
    v[8] = vec4(ge.scale, ge.whiteSq, bayer8(3, 4) + float(to.dither), float(to.signal) + to.peakNits);
    v[12] = vec4(blueShift(c, 0.1), rodWeight(0.5));
    SsaoSettings s = SsaoSettings(0.5, 4, 3, 0.1, 0.1, 0.0, 1, 0, 1, 64.0);
    SsaoCamera cam = SsaoCamera(vec2(64.0), vec2(0.5));
    v[7] = ssaoEstimate(kSsaoGtao, 0, cam, s, vec2(3.5), 2.0, c, kNoiseBlue, uvec2(3u), u, 0, 1) +
           ssaoEstimate(kSsaoHbao, 0, cam, s, vec2(3.5), 2.0, c, kNoiseTile4x4, uvec2(3u), u, 0, 1) +
           vec4(gtaoMultiBounce(0.5, c), octDecode(octEncode(c)).x);
    v[4] = vec4(frameAround(normalize(c)) * cosineHemisphere(u), float(owenScramble(5u, 9u)));
    vec2 dfg = dfgSample(0.5, 0.25, u);
    v[9] = vec4(equirectDirection(equirectUv(normalize(c))) + cubeDirection(2, u) +
                    tangentFrame(normalize(c)) * ggxSampleHalfVector(u, 0.3) +
                    environmentSpecular(c, 1.0, dfg) * multiScatterCompensation(c, dfg),
                cubeTexelSolidAngle(u, u + 0.1) + ggxDistribution(0.9, 0.2) +
                    smithVisibility(0.5, 0.5, 0.2) + prefilterRoughness(2.0, 6.0) +
                    prefilterLevel(0.5, 6.0) + filteredSampleLod(1.0, 64.0, 1e-4));
    vec4 sh[9];
    for (int i = 0; i < 9; ++i) sh[i] = vec4(c, 0.0);
    v[10] = vec4(sh9Irradiance(sh, normalize(c)), sh9Basis(c).c);
    for (int f = kHdrRgbe8; f <= kHdrRgb16; ++f) v[11] += vec4(hdrDecode(f, hdrEncode(f, c, 6.0), 6.0), 1.0);
    v[12] = vec4(nextPreExposure(0.02, 9.0, 1e4, 1.0, 6.0, 1e-3), 0.0, 0.0, 0.0);
    vec2 dvrSpan = dvrBoxInterval(mat4(1.0), vec3(8.0), c, normalize(c));
    v[13] = vec4(dvrSampleRadiance(c, normalize(c), dvrSurfaceWeight(0.5, 1.0), c, c, c) +
                     vec3(dvrStepOpacity(0.1, 2.0) + dvrExtinction(0.5, 1.0)),
                 dvrSpan.x + dvrTransferCoordinate(0.5, 0.0, 1.0, 256.0) + dvrJitter(ivec2(3), 2) +
                     dvrGradientCoordinate(2.0, 0.1, 64.0) +
                     dvrBrickExit(mat4(1.0), c, normalize(c), vec3(1.0), 8.0) + dvrLightCoordinate(dvrLightPoint(c, c, vec3(8.0), vec3(4.0)), vec3(8.0), vec3(4.0)).x +
                     dvrPreintegrated(0.1, 0.2, 0.4, vec4(c, 0.1), vec4(c, 0.3), vec4(c, 1.0), 0.0, 1.0, 0.0, 0.0).w);
    DurandBetween db = durandBetween(7, 0.1, 4);
    DurandCompression dc = durandCompression(-2.0, 6.0, 5.0, 1.0);
    v[14] = vec4(durandIntensity(c.r, c.g, c.b) + float(durandCellOf(9, 0.1, 3) + db.c1 +
                     durandFirstPixel(2, 40, 10.0, 0.1, 4) + durandDepth(-1.0, 3.0, 5.0) + kDurandBins),
                 db.f + dc.cf + dc.s, durandLog2Scale(0.5, 0.2, dc.cf, dc.s, 0.1), 1.0);
    v[13] = vec4(hlgEncodeDisplay(bt709ToBt2020(c) * 100.0, 1000.0) +
                     hlgDecodeDisplay(c, 1000.0),
                 pqEncode(100.0) + pqDecode(0.5));
    v[15] = vec4(diskShadow(c, normalize(c), -normalize(c), 0.1),
                 diskFormFactor(c, normalize(c), -normalize(c), 0.1),
                 diskLightTransfer(c, normalize(c), -normalize(c), 0.1, true), 1.0);
    vec4 l16[16];
    for (int i = 0; i < 16; ++i) l16[i] = vec4(c, 0.0);
    Sh16Basis y16 = sh16Basis(normalize(c));
    v[16] = vec4(prtIrradiance(l16, y16.a, y16.b, y16.c, y16.d), y16.d.w);
    HemicubeTexel ht = hemicubeTexel(70, 8);
    v[17] = vec4(hemicubeTexelWeight(ht.face, ht.i, ht.j, 8), float(hemicubeOpen(2.0, 1.0)),
                 vec2(ht.block)) + vec4(hemicubeTexelDirection(ht.face, ht.i, ht.j, 8), 0.0);
    v[18] = vec4(triangleOcclusion(c, normalize(c), c + 1.0, c.yzx + 2.0, c.zxy + 3.0, -normalize(c), 1e-4, 2.0),
                 triangleFormFactor(c, normalize(c), c + 1.0, c.yzx + 2.0, c.zxy + 3.0),
                 diskParentShare(2.0, 0.5, 0.1, 8.0, 0.1), diskCombine(2, 0.3, 0.6));
    v[19] = vec4(float(pointShadowFace(c - 0.6)), 0.0, 0.0, 0.0);
    v[20] = vec4(cloudLayerSpan(2.0, 0.5, 1500.0, 4000.0, 3e4), cloudAltitude(c) +
                     cloudHeightFraction(2000.0, 1500.0, 4000.0) + cloudHeightGradient(0.7, 0.4),
                 cloudBaseShape(0.8, 0.5, cloudCoverage(0.6, 0.5), 0.7) + cloudErode(0.5, 0.4, 0.3) +
                     cloudSunScattering(0.2, 1.0, 3) * cloudPowder(1.0, 0.2, 0.5) +
                     cloudRemap(0.5, 0.0, 1.0, 0.2, 0.8)) +
            vec4(fogSliceScattering(c, 0.1, 2.0), henyeyGreenstein(0.3, 0.5) +
                     fogExtinction(0.1, 2.0, 0.0, 0.3) + fogSliceBoundary(3, 64, 0.5, 100.0) +
                     fogSliceCoordinate(4.0, 64, 0.5, 100.0));
    v[21] = vec4(surfelRayHit(normalize(c), c, normalize(c), 0.1),
                 surfelWeight(surfelDistance2(0.5, c.xy, c.yz)), surfelHalfSide(0.1, 2.0, 0.5, 0.01));
}
GLSL
} >"$work/shared.comp"
glslangValidator -S comp "$work/shared.comp"
echo "shaders/common compiles as GLSL 450"
