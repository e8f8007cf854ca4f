// Volumetric clouds, step 2 of 3: the cloud layer ray-marched at reduced resolution
// (Schneider 2015; Hillaire 2016). Per texel, the view ray's stretch through the layer is
// marched in steps of 60 m, at most uClouds.steps.x of them, from a jittered start (the jitter changes every frame;
// the resolve step averages the frames). At each step: extinction σ from the noise, and
// in-scattering S = σ_s (L_ambient(h) + E_sun Σ_i a^i p_i e^(−b^i τ_sun) · powder), τ_sun
// from a short march towards the sun; integrated front to back with the energy-conserving
// step. Written as (the scattered light towards the eye, cd/m²; the transmittance).
// Texels whose whole bilinear footprint in the frame is geometry are skipped and marked with
// a transmittance of 2 (the resolve leaves them out; the lighting never reads them, and
// would read them as a clear sky).
#include "common/clouds.glsl"
#include "common/cloud_params.glsl"
#include "common/ssao_noise.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler3D uBase;
layout(binding = 1) uniform sampler3D uDetail;
layout(binding = 2) uniform sampler2D uWeather;
layout(binding = 3) uniform sampler2D uViewDepth; // gbuffer.viewDepth: 0 where no geometry
layout(rgba32f, binding = 0) uniform writeonly image2D uCurrent;
layout(std140, binding = 0) uniform CloudBlock { CloudParams uClouds; };
#include "passes/clouds/cloud_density.glsl"

// The optical depth from p towards the sun, to the layer's top (at most 6 km: past that a
// low sun's path is opaque anyway): uClouds.steps.y steps growing as 1, 2, 3, ... (fine
// near p, where the shading is decided), the detail noise on the first two.
float sunOpticalDepth(vec3 p, float altitude, vec3 toSun) {
    vec2 span = cloudLayerSpan(altitude, dot(toSun, cloudUp(p)), uClouds.layer.x,
                               uClouds.layer.y, 6000.0f);
    float D = span.y - span.x;
    int n = uClouds.steps.y;
    if (D <= 0.0f || n <= 0) return 0.0f;
    float unit = D / float(n * (n + 1) / 2), s = span.x, tau = 0.0f;
    for (int i = 0; i < n; ++i) {
        float len = unit * float(i + 1);
        vec3 q = p + toSun * (s + 0.5f * len);
        vec2 h = cloudHeightAt(q);
        tau += cloudExtinction(q, h.y, i < 2 ? 1.0f : 0.0f) * len;
        s += len;
    }
    return tau;
}

void main() {
    ivec2 g = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = uClouds.frame.zw;
    if (any(greaterThanEqual(g, size))) return;
    // The lighting samples this texture bilinearly at the frame's pixel centres: pixel q
    // reads texels floor((q + 1/2) / k − 1/2) and the next, k = pixels per texel, so texel g
    // serves the pixels from (g − 1/2) k − 1/2 up to, not including, (g + 3/2) k − 1/2
    // (2g − 1 .. 2g + 2 at half resolution). Where all of them are geometry, nothing shows it.
    ivec2 full = textureSize(uViewDepth, 0);
    vec2 perTexel = vec2(full) / vec2(size);
    ivec2 q0 = max(ivec2(ceil((vec2(g) - 0.5f) * perTexel - 0.5f)), ivec2(0));
    ivec2 q1 = min(ivec2(ceil((vec2(g) + 1.5f) * perTexel - 0.5f)) - 1, full - 1);
    bool sky = false;
    for (int y = q0.y; y <= q1.y && !sky; ++y)
        for (int x = q0.x; x <= q1.x && !sky; ++x)
            sky = texelFetch(uViewDepth, ivec2(x, y), 0).r <= 0.0f;
    if (!sky) {
        imageStore(uCurrent, g, vec4(0.0f, 0.0f, 0.0f, 2.0f));
        return;
    }
    vec3 dir = cloudTexelDirection(g, size, uClouds.invViewProjection);
    vec3 eye = uClouds.eye.xyz;
    vec2 span = cloudLayerSpan(cloudHeightAt(eye).x, dot(dir, cloudUp(eye)), uClouds.layer.x,
                               uClouds.layer.y, uClouds.layer.z);
    if (span.y <= span.x) {
        imageStore(uCurrent, g, vec4(0.0f, 0.0f, 0.0f, 1.0f));
        return;
    }
    vec3 toSun = -uClouds.sunDirection.xyz;
    bool sun = uClouds.sunDirection.w > 0.5f;
    // θ between the sunlight's travel and the light scattered towards the eye (−dir).
    float cosTheta = dot(uClouds.sunDirection.xyz, -dir);
    float albedo = uClouds.medium.y;
    // Steps of 60 m where the stretch is short (looking up: about 40 through the layer), as
    // many as allowed where it is long (towards the horizon).
    float len = span.y - span.x;
    int n = clamp(int(ceil(len / 60.0f)), 8, uClouds.steps.x), marches = max(uClouds.steps.w, 1);
    float dt = len / float(n);
    vec3 sumL = vec3(0.0f);
    float sumT = 0.0f;
    for (int m = 0; m < marches; ++m) {
        float jitter = fract(interleavedGradientNoise(vec2(g)) + uClouds.jitter.x +
                             0.61803399f * float(m));
        vec3 L = vec3(0.0f);
        float T = 1.0f;
        for (int i = 0; i < n && T > 0.005f; ++i) {
            float t = span.x + (float(i) + jitter) * dt;
            vec3 p = eye + dir * t;
            vec2 h = cloudHeightAt(p);
            // The detail fades out as the steps grow past a quarter of its tile.
            float sigma = cloudExtinction(p, h.y, clamp(2.0f - 8.0f * dt / uClouds.scales.y, 0.0f, 1.0f));
            // Far clouds fade into the sky (no aerial perspective here): their extinction, and
            // with it what they scatter, thins as exp(−t / fade), so the layer has no edge at
            // the march's far end and a white furnace stays white.
            sigma *= exp(-t / uClouds.layer.w);
            if (sigma <= 0.0f) continue;
            vec3 inLight = mix(uClouds.ambientBottom.rgb, uClouds.ambientTop.rgb, h.y);
            if (sun) {
                float tau = sunOpticalDepth(p, h.x, toSun);
                inLight += uClouds.sunIlluminance.rgb *
                           (cloudSunScattering(cosTheta, tau, uClouds.steps.z) *
                            cloudPowder(tau, cosTheta, uClouds.medium.z));
            }
            L += T * fogSliceScattering(albedo * sigma * inLight, sigma, dt);
            T *= exp(-sigma * dt);
        }
        // Stopped short at T = 0.005: what lies behind is taken to shine as what came before
        // (L / (1 − T) in all, a white furnace stays white), and nothing shows through, so
        // the sun's disc (1.6e9 cd/m²) does not glare through a cloud.
        if (T <= 0.005f) {
            L /= 1.0f - T;
            T = 0.0f;
        }
        sumL += L;
        sumT += T;
    }
    imageStore(uCurrent, g, vec4(sumL / float(marches), sumT / float(marches)));
}
