// Volumetric clouds, step 1 of 3: the clouds' shadow on the ground. A map over the scene's
// footprint (world x, z; uClouds.shadowMap), each texel the transmittance of the sunlight
// through the cloud layer down to the point at the receivers' height: exp(−∫ σ dt) along
// the ray towards the sun, in 32 steps. The lighting multiplies the sun's illuminance by it,
// so the shadows move as the sun and the wind do.
#include "common/clouds.glsl"
#include "common/cloud_params.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler3D uBase;
layout(binding = 1) uniform sampler3D uDetail;
layout(binding = 2) uniform sampler2D uWeather;
layout(r32f, binding = 0) uniform writeonly image2D uShadow;
layout(std140, binding = 0) uniform CloudBlock { CloudParams uClouds; };
#include "passes/clouds/cloud_density.glsl"

void main() {
    ivec2 g = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uShadow);
    if (any(greaterThanEqual(g, size))) return;
    vec2 xz = uClouds.shadowMap.xy + (vec2(g) + 0.5f) / vec2(size) * uClouds.shadowMap.z;
    vec3 p0 = vec3(xz.x, uClouds.shadowMap.w, xz.y);
    vec3 toSun = -uClouds.sunDirection.xyz;
    float T = 1.0f;
    if (uClouds.sunDirection.w > 0.5f && toSun.y > 0.0f) {
        vec2 span = cloudLayerSpan(cloudHeightAt(p0).x, dot(toSun, cloudUp(p0)), uClouds.layer.x,
                                   uClouds.layer.y, uClouds.layer.z);
        const int n = 32;
        float dt = (span.y - span.x) / float(n), tau = 0.0f;
        for (int i = 0; i < n; ++i) {
            vec3 p = p0 + toSun * (span.x + (float(i) + 0.5f) * dt);
            tau += cloudExtinction(p, cloudHeightAt(p).y, 1.0f) * dt;
        }
        T = exp(-tau);
    }
    imageStore(uShadow, g, vec4(T));
}
