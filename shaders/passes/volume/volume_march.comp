// Direct volume rendering: each pixel of the padded frame marches its view ray through the
// volume's box (common/dvr.glsl; the CPU's copy of this loop: chiaro/volume/dvr_reference.cpp),
// from the eye or the box, to the box's far side or the scene's depth, in steps of
// uVolume.step (the last one shorter, at its own length). Writes (scattered radiance towards
// the eye, cd/m²; transmittance).
#include "common/dvr.glsl"
#include "common/volume_params.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler3D uSamples;   // the volume, R32F, linear, clamped
layout(binding = 1) uniform sampler2D uTransfer;  // the table: rgb albedo, a extinction
layout(binding = 2) uniform sampler2D uViewDepth; // gbuffer.viewDepth: 0 where no geometry
layout(binding = 3) uniform sampler2D uIntegral;  // the table's running integrals: rgb A, a Σ
layout(binding = 4) uniform sampler3D uBricks;    // 1 where a brick can absorb, 0 where empty
layout(binding = 5) uniform sampler3D uLight;     // (T_sun, local AO): volume_light.comp
layout(rgba32f, binding = 0) uniform writeonly image2D uResult;
layout(std140, binding = 0) uniform VolumeBlock { VolumeParams uVolume; };

float sampleAt(vec3 q) { return textureLod(uSamples, (q + 0.5f) / uVolume.size.xyz, 0.0f).r; }
// The table at value v in row coordinate `row` (dvrGradientCoordinate).
vec2 tableAt(float v, float row) {
    return vec2(dvrTransferCoordinate(v, uVolume.transferLo, uVolume.transferScale,
                                      uVolume.transferEntries),
                row);
}
// The index-space gradient at q (central differences of the filtered samples).
vec3 gradientAt(vec3 q) {
    return vec3(sampleAt(q + vec3(1, 0, 0)) - sampleAt(q - vec3(1, 0, 0)),
                sampleAt(q + vec3(0, 1, 0)) - sampleAt(q - vec3(0, 1, 0)),
                sampleAt(q + vec3(0, 0, 1)) - sampleAt(q - vec3(0, 0, 1)));
}

void main() {
    ivec2 g = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uResult);
    if (any(greaterThanEqual(g, size))) return;
    vec2 ndc = (vec2(g) + 0.5f) / vec2(size) * 2.0f - 1.0f;
    vec2 ndcToView = vec2(uVolume.invProjection[0][0], uVolume.invProjection[1][1]);
    vec3 dv = normalize(vec3(ndc * ndcToView, -1.0f));
    vec3 origin = uVolume.viewToWorld[3].xyz;
    vec3 d = normalize(mat3(uVolume.viewToWorld) * dv);
    vec2 span = dvrBoxInterval(uVolume.worldToIndex, uVolume.size.xyz, origin, d);
    float z = texelFetch(uViewDepth, g, 0).r;
    if (z > 0.0f) span.y = min(span.y, z / -dv.z);
    vec3 C = vec3(0.0f);
    float T = 1.0f;
    if (span.x < span.y) {
        int n = int(ceil((span.y - span.x) / uVolume.step));
        float step = uVolume.step;
        if (n > uVolume.maxSteps) {
            n = uVolume.maxSteps;
            step = (span.y - span.x) / float(n);
        }
        bool pre = uVolume.preintegrate != 0;
        // Pre-integrated segments run from sample to sample (no jitter needed); otherwise one
        // sample a step, from a jittered start.
        float j = uVolume.jitter != 0 && !pre ? dvrJitter(g, uVolume.frame) : 0.5f;
        float hi = uVolume.transferLo + 1.0f / uVolume.transferScale;
        float vf = pre ? sampleAt((uVolume.worldToIndex * vec4(origin + span.x * d, 1.0f)).xyz) : 0.0f;
        mat3 gradientToWorld = mat3(uVolume.gradientToWorld);
#ifndef CHIARO_TRANSFER_2D
        // One row: the extinction beyond the table's range is the same for every sample.
        float sigmaLo = textureLod(uTransfer, vec2(0.0f, 0.5f), 0.0f).a;
        float sigmaHi = textureLod(uTransfer, vec2(1.0f, 0.5f), 0.0f).a;
#endif
        for (int i = 0; i < n && T >= uVolume.terminate; ++i) {
            float a = span.x + float(i) * step, b = min(span.x + float(i + 1) * step, span.y);
            float len = b - a;
            if (len <= 0.0f) break; // rounding: a last step past the end
            if (uVolume.bricks.w > 0) {
                // Empty-space skipping: in an empty brick, on to the step where the ray
                // leaves it (what lies between absorbs nothing).
                vec3 qa = (uVolume.worldToIndex * vec4(origin + a * d, 1.0f)).xyz;
                ivec3 bc = clamp(ivec3(floor(qa / float(uVolume.bricks.w))), ivec3(0),
                                 uVolume.bricks.xyz - 1);
                if (texelFetch(uBricks, bc, 0).r == 0.0f) {
                    float tExit = dvrBrickExit(uVolume.worldToIndex, origin, d, vec3(bc), float(uVolume.bricks.w));
                    int next = int(floor((tExit - span.x) / step));
                    if (next > i) {
                        i = next - 1;
                        if (pre && next < n)
                            vf = sampleAt((uVolume.worldToIndex *
                                           vec4(origin + (span.x + float(next) * step) * d, 1.0f)).xyz);
                        continue;
                    }
                }
            }
            vec3 q = (uVolume.worldToIndex * vec4(origin + (pre ? b : a + j * len) * d, 1.0f)).xyz;
            float value = sampleAt(q);
            // The gradient: a two-dimensional transfer function's row needs it first; the
            // shading only where something absorbs. (Compiled apart, CHIARO_TRANSFER_2D: a
            // run-time branch costs llvmpipe both sides.)
            vec3 gi = vec3(0.0f), gw = vec3(0.0f);
            float m = 0.0f;
#ifdef CHIARO_TRANSFER_2D
            gi = gradientAt(q);
            gw = gradientToWorld * (0.5f * gi);
            m = length(gw);
            float row = dvrGradientCoordinate(m, uVolume.gradientScale, uVolume.transferRows);
#else
            float row = 0.5f;
#endif
            vec4 tf;
            if (pre) {
                vec4 mid = textureLod(uTransfer, tableAt(0.5f * (vf + value), row), 0.0f);
#ifdef CHIARO_TRANSFER_2D
                // The row's extinction beyond the table's range.
                float sigmaLo = textureLod(uTransfer, vec2(0.0f, row), 0.0f).a;
                float sigmaHi = textureLod(uTransfer, vec2(1.0f, row), 0.0f).a;
#endif
                vec4 r = dvrPreintegrated(len, vf, value, textureLod(uIntegral, tableAt(vf, row), 0.0f),
                                          textureLod(uIntegral, tableAt(value, row), 0.0f), mid,
                                          uVolume.transferLo, hi, sigmaLo, sigmaHi);
                tf = vec4(r.rgb, r.a / len); // len > 0: the optical depth per unit length
                vf = value;
            } else {
                tf = textureLod(uTransfer, tableAt(value, row), 0.0f);
            }
            if (tf.a <= 0.0f) continue;
            float alpha = dvrStepOpacity(tf.a, len);
            vec3 L = tf.rgb * uVolume.ambient.rgb;
            if (uVolume.shading != 0) {
#ifndef CHIARO_TRANSFER_2D
                gi = gradientAt(q);
                gw = gradientToWorld * (0.5f * gi);
                m = length(gw);
#endif
                vec3 normal = m > 0.0f ? -gw / m : vec3(0.0f);
                vec2 light = vec2(1.0f);
                if (uVolume.lightVolume != 0)
                    light = textureLod(uLight, dvrLightCoordinate(dvrLightPoint(q, gi, uVolume.size.xyz, uVolume.lightSize.xyz),
                                                                  uVolume.size.xyz, uVolume.lightSize.xyz),
                                       0.0f).rg;
                L = dvrSampleRadiance(tf.rgb, normal, dvrSurfaceWeight(m, uVolume.surfaceGradient),
                                      uVolume.toSun.xyz,
                                      uVolume.sunIlluminance.rgb * (uVolume.toSun.w * light.r),
                                      uVolume.ambient.rgb * light.g);
            }
            C += T * alpha * L;
            T *= 1.0f - alpha;
        }
    }
    imageStore(uResult, g, vec4(C, T));
}
