// Froxel fog, step 1: each froxel's medium and the light it scatters towards the eye, at its
// centre: S = sigma_s (Σ_lights p(cos θ) E_light · visibility + L_ambient), sigma_t. E is a
// light's illuminance at the froxel (lux, perpendicular to its direction), its shadow from
// the shadow atlas (the froxel's mean over 8 points); the ambient is the sky's mean radiance, scattered isotropically (its
// phase integrates to 1). Written as (S rgb, sigma_t) into an RGBA32F 3D texture.
#include "common/lighting.glsl"
#include "common/shadow_params.glsl"
#include "common/fog.glsl"
#include "common/fog_params.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;

layout(binding = 2) uniform sampler2DShadow uAtlas;
layout(binding = 3) uniform sampler2D uViewDepth; // gbuffer.viewDepth: −z of the surface, 0 none
layout(rgba32f, binding = 0) uniform writeonly image3D uMedium;
layout(std430, binding = 0) readonly buffer Views { ShadowViewGpu views[]; };
layout(std430, binding = 1) readonly buffer Lights { ShadowLightGpu lights[]; };
layout(std430, binding = 2) readonly buffer FogLights { FogLightGpu fogLights[]; };
layout(std140, binding = 0) uniform FogBlock { FogParams uFog; };
#include "common/shadow_lookup.glsl"

void main() {
    ivec3 g = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(g, uFog.grid.xyz))) return;
    int n = uFog.grid.z;
    float near = uFog.slicing.x, far = uFog.slicing.y;
    float z0 = fogSliceBoundary(g.z, n, near, far), z1 = fogSliceBoundary(g.z + 1, n, near, far);
    vec2 ndc = (vec2(g.xy) + 0.5f) / vec2(uFog.grid.xy) * 2.0f - 1.0f;
    // The froxel's sample point: in the part of its slice in front of the surface its centre
    // pixel sees (a deep slice's centre can lie behind a wall, where the medium is not what
    // the pixels in front of it look through: height fog there is denser or thinner; the
    // lighting reads only the part up to each pixel's surface). Its middle, or, with a
    // history to blend into, a point shifted through it every frame (uFog.jitter), so that
    // the frames together average it.
    vec2 depthSize = vec2(textureSize(uViewDepth, 0));
    float centreSurface = texelFetch(uViewDepth, clamp(ivec2((ndc * 0.5f + 0.5f) * depthSize),
                                                       ivec2(0), ivec2(depthSize) - 1), 0).r;
    float zEnd = centreSurface > z0 && centreSurface < z1 ? centreSurface : z1;
    float z = mix(z0, zEnd, fract(0.5f + uFog.jitter.z));
    vec2 sampleNdc = ndc + (2.0f * fract(0.5f + uFog.jitter.xy) - 1.0f) / vec2(uFog.grid.xy);
    vec3 posV = vec3(sampleNdc * uFog.ndcToView.xy * z, -z);
    vec3 p = vec3(uFog.viewToWorld * vec4(posV, 1.0f));
    vec3 toEye = normalize(vec3(uFog.viewToWorld[3]) - p);
    float sigma = fogExtinction(uFog.medium.x, p.y, uFog.medium.w, uFog.slicing.z);
    vec3 inscatter = uFog.ambient.rgb;
    for (int i = 0; i < uFog.grid.w; ++i) {
        FogLightGpu L = fogLights[i];
        vec3 travel; // the light's direction of travel at p
        float E;
        if (L.directionType.w > 1.5f) {
            travel = L.directionType.xyz;
            E = L.colorIntensity.w;
        } else {
            vec3 d = p - L.positionRange.xyz;
            // At least the froxel's own size away: one froxel centre beside a lamp would
            // otherwise take up to 1e8 times its neighbours' light.
            float froxel = 2.0f * z * uFog.ndcToView.x / float(uFog.grid.x);
            float r2 = max(dot(d, d), froxel * froxel);
            float r = sqrt(r2);
            travel = d / r;
            E = L.colorIntensity.w / r2 * rangeWindow(r, L.positionRange.w);
            if (L.directionType.w > 0.5f)
                E *= spotFactor(-d, L.directionType.xyz, L.spot.x, L.spot.y);
        }
        if (E <= 0.0f) continue;
        int shadow = int(L.spot.z);
        if (shadow >= 0 && uFog.slicing.w > 0.5f) {
            // The froxel's mean visibility, not its centre's: 8 points spread through it (R2
            // sequence in 3-D), so a shaft's edge crosses froxels as a gradient, not steps.
            // Points behind the surface their pixel sees are left out: a froxel that straddles
            // a wall or a ceiling would otherwise carry the sunlit air beyond it into the room.
            float vis = 0.0f, count = 0.0f;
            for (int j = 0; j < 8; ++j) {
                vec3 r = fract(vec3(0.5f) + float(j) * vec3(0.8191725f, 0.6710436f, 0.5497005f) +
                               uFog.jitter.xyz) - 0.5f;
                float zj = mix(z0, z1, r.z + 0.5f);
                vec2 nj = ndc + 2.0f * r.xy / vec2(uFog.grid.xy);
                ivec2 t = clamp(ivec2((nj * 0.5f + 0.5f) * depthSize), ivec2(0), ivec2(depthSize) - 1);
                float surface = texelFetch(uViewDepth, t, 0).r;
                if (surface > 0.0f && zj > surface) continue;
                vec3 pj = vec3(uFog.viewToWorld * vec4(nj * uFog.ndcToView.xy * zj, -zj, 1.0f));
                vis += volumeShadow(lights[shadow], pj, zj, 1.5f);
                count += 1.0f;
            }
            E *= count > 0.0f ? vis / count : 0.0f;
        }
        inscatter += L.colorIntensity.rgb * (E * henyeyGreenstein(dot(travel, toEye), uFog.medium.z));
    }
    imageStore(uMedium, g, vec4(inscatter * (sigma * uFog.medium.y), sigma));
}
