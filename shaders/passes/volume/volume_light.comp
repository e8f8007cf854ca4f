// The volume's light (Hernell, Ljung & Ynnerman 2010, "Local ambient occlusion in direct
// volume rendering"): at every point of a coarse grid over the volume's box, the sun's
// transmittance exp(−∫σ) marched towards the sun out of the box (volumetric shadows), and
// the local ambient occlusion: the mean transmittance over 14 directions (the 6 axes and the
// 8 diagonals) out to uVolume.aoRadius. Extinction from the transfer function's table, as
// the march reads it (a two-dimensional one at the point's gradient). Written as (T_sun, LAO); the march multiplies the sun by the first and
// the sky by the second.
#include "common/dvr.glsl"
#include "common/volume_params.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;

layout(binding = 0) uniform sampler3D uSamples;
layout(binding = 1) uniform sampler2D uTransfer;
layout(rg32f, binding = 0) uniform writeonly image3D uLight;
layout(std140, binding = 0) uniform VolumeBlock { VolumeParams uVolume; };

float sampleAt(vec3 q) { return textureLod(uSamples, (q + 0.5f) / uVolume.size.xyz, 0.0f).r; }

float sigmaAt(vec3 world) {
    vec3 q = (uVolume.worldToIndex * vec4(world, 1.0f)).xyz;
    // Outside the box the march reads (sample centres [0, size − 1]) nothing absorbs.
    if (any(lessThan(q, vec3(0.0f))) || any(greaterThan(q, uVolume.size.xyz - 1.0f))) return 0.0f;
    float v = sampleAt(q);
    float u = dvrTransferCoordinate(v, uVolume.transferLo, uVolume.transferScale, uVolume.transferEntries);
#ifdef CHIARO_TRANSFER_2D
    // A two-dimensional function's row: |∇v| in world units, as the march finds it.
    vec3 gi = vec3(sampleAt(q + vec3(1, 0, 0)) - sampleAt(q - vec3(1, 0, 0)),
                   sampleAt(q + vec3(0, 1, 0)) - sampleAt(q - vec3(0, 1, 0)),
                   sampleAt(q + vec3(0, 0, 1)) - sampleAt(q - vec3(0, 0, 1)));
    float m = length(mat3(uVolume.gradientToWorld) * (0.5f * gi));
    float row = dvrGradientCoordinate(m, uVolume.gradientScale, uVolume.transferRows);
#else
    float row = 0.5f;
#endif
    return textureLod(uTransfer, vec2(u, row), 0.0f).a;
}

// The optical depth from p along unit direction d over [0, length], in n midpoint steps.
float opticalDepth(vec3 p, vec3 d, float len, int n) {
    float h = len / float(n), tau = 0.0f;
    for (int i = 0; i < n; ++i) tau += sigmaAt(p + (float(i) + 0.5f) * h * d) * h;
    return tau;
}

void main() {
    ivec3 g = ivec3(gl_GlobalInvocationID);
    ivec3 size = imageSize(uLight);
    if (any(greaterThanEqual(g, size))) return;
    // The grid's samples span the volume's box of sample centres, [0, size − 1].
    vec3 q = vec3(g) / vec3(max(size - 1, ivec3(1))) * (uVolume.size.xyz - 1.0f);
    vec3 p = (uVolume.indexToWorld * vec4(q, 1.0f)).xyz;
    float sun = 1.0f;
    if (uVolume.toSun.w > 0.0f) {
        vec2 span = dvrBoxInterval(uVolume.worldToIndex, uVolume.size.xyz, p, uVolume.toSun.xyz);
        float len = max(span.y, 0.0f);
        int n = int(ceil(len / uVolume.shadowStep));
        if (n > 0) sun = exp(-opticalDepth(p, uVolume.toSun.xyz, len, min(n, 1024)));
    }
    float ao = 1.0f;
    if (uVolume.aoSteps > 0) {
        ao = 0.0f;
        for (int k = 0; k < 14; ++k) {
            vec3 d = k < 6 ? vec3(k == 0 ? 1 : k == 1 ? -1 : 0, k == 2 ? 1 : k == 3 ? -1 : 0,
                                  k == 4 ? 1 : k == 5 ? -1 : 0)
                           : normalize(vec3((k & 1) != 0 ? 1.0f : -1.0f, (k & 2) != 0 ? 1.0f : -1.0f,
                                            (k & 4) != 0 ? 1.0f : -1.0f));
            ao += exp(-opticalDepth(p, d, uVolume.aoRadius, uVolume.aoSteps));
        }
        ao /= 14.0f;
    }
    imageStore(uLight, g, vec4(sun, ao, 0.0f, 0.0f));
}
