// Froxel fog, between steps 1 and 2: temporal reprojection (Wronski 2014; Hillaire 2015).
// Each froxel's medium and in-scattering from this frame, whose sample points were shifted
// through the froxel (uFog.jitter), is blended into the history at the same world point: its
// centre, projected with the previous frame's camera and slicing. Over the frames a froxel
// so averages its whole volume (a light shaft's edge becomes a gradient, not the froxels'
// steps). Where the point was outside the previous frame's grid, or without a history (the
// first frame, a cut), this frame's value alone.
#include "common/fog.glsl"
#include "common/fog_params.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;

layout(binding = 0) uniform sampler3D uCurrent;
layout(binding = 1) uniform sampler3D uHistory;
layout(rgba32f, binding = 0) uniform writeonly image3D uOut;
layout(std140, binding = 0) uniform FogBlock { FogParams uFog; };

void main() {
    ivec3 g = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(g, uFog.grid.xyz))) return;
    vec4 current = texelFetch(uCurrent, g, 0);
    if (uFog.temporal.x < 0.5f) {
        imageStore(uOut, g, current);
        return;
    }
    // The froxel's centre as the texture sees it: slice coordinate s + 1/2 (not the mean of
    // its boundaries' depths), so that a still camera finds each froxel's own texel and the
    // history is not blurred in depth frame after frame.
    int n = uFog.grid.z;
    float near = uFog.slicing.x, far = uFog.slicing.y, u = float(g.z) + 0.5f;
    float z = u < 1.0f ? u * near : near * pow(far / near, (u - 1.0f) / float(n - 1));
    vec2 ndc = (vec2(g.xy) + 0.5f) / vec2(uFog.grid.xy) * 2.0f - 1.0f;
    vec3 p = vec3(uFog.viewToWorld * vec4(ndc * uFog.ndcToView.xy * z, -z, 1.0f));
    vec4 clip = uFog.previousWorldToClip * vec4(p, 1.0f);
    if (clip.w <= 0.0f) {
        imageStore(uOut, g, current);
        return;
    }
    // A perspective projection's clip w is the view depth.
    vec3 uvw = vec3(clip.xy / clip.w * 0.5f + 0.5f,
                    fogSliceCoordinate(clip.w, n, uFog.temporal.z, uFog.temporal.w) / float(n));
    if (any(lessThan(uvw, vec3(0.0f))) || any(greaterThan(uvw, vec3(1.0f)))) {
        imageStore(uOut, g, current);
        return;
    }
    vec4 history = textureLod(uHistory, uvw, 0.0f);
    imageStore(uOut, g, mix(history, current, uFog.temporal.y));
}
