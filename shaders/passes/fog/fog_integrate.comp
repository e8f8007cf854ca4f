// Froxel fog, step 2: each froxel column front to back, the light scattered towards the eye
// and the optical depth from the eye to each slice's far boundary (Hillaire 2015's energy-
// conserving step, common/fog.glsl), into an RGBA32F 3D texture: (scattered rgb cd/m², the
// optical depth per unit of ray length per unit depth, τ / (ray length per depth)). A slice's
// length is its depth range times the column's ray length per unit depth; stored per unit of
// that, the optical depth is the same for every column of homogeneous fog, so the lighting
// interpolates it across columns and multiplies by each pixel's own ray length.
#include "common/fog.glsl"
#include "common/fog_params.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler3D uMedium;
layout(rgba32f, binding = 0) uniform writeonly image3D uIntegrated;
layout(std140, binding = 0) uniform FogBlock { FogParams uFog; };

void main() {
    ivec2 g = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(g, uFog.grid.xy))) return;
    int n = uFog.grid.z;
    float near = uFog.slicing.x, far = uFog.slicing.y;
    vec2 ndc = (vec2(g) + 0.5f) / vec2(uFog.grid.xy) * 2.0f - 1.0f;
    float perDepth = length(vec3(ndc * uFog.ndcToView.xy, 1.0f));
    vec3 scattered = vec3(0.0f);
    float T = 1.0f, tau = 0.0f;
    for (int s = 0; s < n; ++s) {
        vec4 m = texelFetch(uMedium, ivec3(g, s), 0);
        float len = (fogSliceBoundary(s + 1, n, near, far) - fogSliceBoundary(s, n, near, far)) *
                    perDepth;
        scattered += T * fogSliceScattering(m.rgb, m.a, len);
        T *= exp(-m.a * len);
        tau += m.a * len;
        imageStore(uIntegrated, ivec3(g, s), vec4(scattered, tau / perDepth));
    }
}
