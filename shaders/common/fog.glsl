// Volumetric fog in a froxel grid (Wronski 2014, "Volumetric fog", SIGGRAPH; Hillaire 2015,
// "Physically based and unified volumetric rendering in Frostbite"): the formulas of the fog
// passes (shaders/passes/fog/) and of the lighting pass that applies the fog, written as the
// shared headers are (CHIARO_FN) so a CPU reference can include them; the tests check the
// rendered frame against closed forms of their own (render/passes/fog/fog_pass_test.cpp). Units: extinction and scattering in 1/m, phase in 1/sr,
// illuminance in lux, radiance in cd/m².
#ifndef CHIARO_FOG_GLSL
#define CHIARO_FOG_GLSL

// Henyey–Greenstein's phase function, 1/sr, integrating to 1 over the sphere:
//     p(cos θ) = (1 − g²) / (4π (1 + g² − 2 g cos θ)^(3/2)),
// θ between the light's direction of travel and the scattered light's (towards the eye):
// g > 0 scatters forwards (a halo around the sun seen through fog), 0 is isotropic.
CHIARO_FN float henyeyGreenstein(float cosTheta, float g) {
    float d = 1.0f + g * g - 2.0f * g * cosTheta;
    return (1.0f - g * g) / (4.0f * 3.14159265f * d * sqrt(d));
}

// Extinction (1/m) at height y: sigma below y0, falling off as exp(−k (y − y0)) above it
// (height fog); k = 0 is homogeneous fog.
CHIARO_FN float fogExtinction(float sigma, float y, float y0, float k) {
    return sigma * exp(-k * max(y - y0, 0.0f));
}

// The n slices' boundaries along view depth: boundary 0 at the eye, boundary s >= 1 at
// near (far / near)^((s − 1) / (n − 1)): exponential slices, as thin near the eye as the
// froxels are narrow there, the last boundary at `far`.
CHIARO_FN float fogSliceBoundary(int s, int n, float near, float far) {
    if (s <= 0) return 0.0f;
    return near * pow(far / near, float(s - 1) / float(n - 1));
}

// The inverse: view depth z as a continuous boundary coordinate in [0, n] (0..1 between the
// eye and `near`, linearly).
CHIARO_FN float fogSliceCoordinate(float z, int n, float near, float far) {
    if (z <= near) return max(z, 0.0f) / near;
    float u = 1.0f + log(z / near) / log(far / near) * float(n - 1);
    return min(u, float(n));
}

// The light a slice of length `len` (m) scatters towards its near side, with extinction
// sigma and in-scattering S = sigma_s L_in (cd/m² per m) constant through it: the integral
// of S e^(−sigma t) over the slice, S (1 − e^(−sigma len)) / sigma (Hillaire 2015: energy
// conserving at any slice thickness, where S·len would not be); S·len as sigma → 0.
CHIARO_FN vec3 fogSliceScattering(vec3 S, float sigma, float len) {
    if (sigma * len < 1e-4f) return S * len;
    return S * ((1.0f - exp(-sigma * len)) / sigma);
}

#endif
