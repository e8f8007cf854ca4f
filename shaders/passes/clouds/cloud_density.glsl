// The clouds' density at a world point (GLSL only: it samples the noise), shared by the
// cloud march and the cloud-shadow map. Needs, before it is included: the CloudBlock
// uClouds, sampler3D uBase and uDetail (cloud_noise.comp's, wrapping) and sampler2D
// uWeather. p: world position (m); h: its height fraction in the layer (clouds.glsl).
#ifndef CHIARO_CLOUD_DENSITY_GLSL
#define CHIARO_CLOUD_DENSITY_GLSL

// Extinction (1/m) at p: the weather map's coverage and type, the base noise's shape cut to
// the type's height profile, eroded by the detail noise (by `detail` of its strength, 0..1:
// 0 for the light march's far steps, less with distance, where the view ray's steps are too
// long for the detail and would alias it), times the extinction at full density.
float cloudExtinction(vec3 p, float h, float detail) {
    vec2 w = textureLod(uWeather, (p.xz + uClouds.wind.xy) / uClouds.scales.z, 0.0f).rg;
    const vec3 fbm = vec3(0.625f, 0.25f, 0.125f); // cloud_noise.comp's octave weights
    float coverage = cloudCoverage(w.r, uClouds.medium.w);
    float gradient = cloudHeightGradient(w.g, h);
    if (coverage <= 0.0f || gradient <= 0.0f) return 0.0f;
    vec3 q = p + vec3(uClouds.wind.z, 0.0f, uClouds.wind.w);
    vec4 n = textureLod(uBase, q / uClouds.scales.x, 0.0f);
    float worley = dot(n.gba, fbm);
    float shape = cloudBaseShape(n.r, worley, gradient, coverage);
    if (shape <= 0.0f) return 0.0f;
    if (detail > 0.0f && uClouds.scales.w > 0.0f) {
        vec3 d = textureLod(uDetail, q / uClouds.scales.y, 0.0f).rgb;
        shape = mix(shape, cloudErode(shape, dot(d, fbm), h), uClouds.scales.w * detail);
    }
    return shape * uClouds.medium.x;
}

// The point's altitude (m) and height fraction. The planet's centre is R below the world's
// origin at the ground's height (y = uClouds.eye.w), the same for every pass and every
// camera position.
vec2 cloudHeightAt(vec3 p) {
    float altitude = cloudAltitude(p - vec3(0.0f, uClouds.eye.w, 0.0f));
    return vec2(altitude, cloudHeightFraction(altitude, uClouds.layer.x, uClouds.layer.y));
}

// The local vertical at p (away from the planet's centre).
vec3 cloudUp(vec3 p) {
    return normalize(vec3(p.x, p.y - uClouds.eye.w + kCloudPlanetRadius, p.z));
}

#endif
