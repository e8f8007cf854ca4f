// One level of the GGX-prefiltered environment (split sum, n = v = r): the source cube
// integrated against the lobe of this level's roughness with Sobol-sampled half vectors,
// each sample read at the MIP level filtered importance sampling gives it. The CPU
// reference is chiaro::env::prefilterGgx; both share common/ibl.glsl.
#include "common/lighting.glsl"
#include "common/ibl.glsl"
#include "common/sampling.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 0) uniform samplerCube uSource; // with its full MIP chain
layout(binding = 0, rgba32f) uniform writeonly imageCube uOut;
uniform float uRoughness;
uniform int uSamples;
uniform float uTexel0; // solid angle of a source level-0 texel, sr

void main() {
    int n = imageSize(uOut).x;
    ivec3 p = ivec3(gl_GlobalInvocationID);
    if (p.x >= n || p.y >= n) return;
    vec2 st = 2.0f * (vec2(p.xy) + 0.5f) / float(n) - 1.0f;
    vec3 N = normalize(cubeDirection(p.z, st));
    if (uRoughness <= 0.0f) {
        imageStore(uOut, p, vec4(textureLod(uSource, N, 0.0f).rgb, 1.0f));
        return;
    }
    float alpha = uRoughness * uRoughness;
    mat3 frame = tangentFrame(N);
    vec3 sum = vec3(0.0f);
    float weight = 0.0f;
    for (int i = 0; i < uSamples; ++i) {
        vec2 u = vec2(float(sobolDim0(uint(i))), float(sobolDim1(uint(i)))) * 2.3283064e-10f;
        vec3 h = frame * ggxSampleHalfVector(u, alpha);
        float nh = dot(N, h);
        vec3 l = 2.0f * nh * h - N;
        float nl = dot(N, l);
        if (nl <= 0.0f) continue;
        float pdf = ggxDistribution(nh, alpha) * 0.25f;
        float lod = filteredSampleLod(pdf, float(uSamples), uTexel0);
        sum += textureLod(uSource, l, lod).rgb * nl;
        weight += nl;
    }
    imageStore(uOut, p, vec4(weight > 0.0f ? sum / weight : textureLod(uSource, N, 0.0f).rgb, 1.0f));
}
